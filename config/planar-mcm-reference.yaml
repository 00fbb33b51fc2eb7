# A 10,000-sample Monte Carlo reference for the planar default (config/planar.yaml), to tell
# PDEM's error from that MCM's own sampling error (its 2000 samples resolve std only to ~3.6 %).
# The first 2000 samples are the planar run's (MCM points are seeded per sample).
# Use on top of the planar default:
#   snakemake --cores 2 --until mcm --configfile config/planar.yaml config/planar-mcm-reference.yaml
# (~25 min on 2 cores).
study:
  name: planar-mcm-reference
  results: results/default-ref
points:
  mcm:
    n_samples: 10000
dask:
  batch_size: 250
