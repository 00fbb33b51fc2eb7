# A 10,000-sample Monte Carlo reference for the planar default (config/planar.yaml), to tell
# PDEM's error from that MCM's own sampling error (its 2000 samples resolve std only to ~3.6 %).
# The first 2000 samples are the planar run's (MCM points are seeded per sample).
# Over the planar default (its extends: line):
#   snakemake --cores 2 --until mcm --configfile config/planar-mcm-reference.yaml
# (~25 min on 2 cores).
extends: planar.yaml    # read first (relative to this folder): the file this one goes over
study:
  name: planar-mcm-reference
  results: results/default-ref
points:
  mcm:
    n_samples: 10000
dask:
  batch_size: 250
