# A 10,000-sample Monte Carlo reference for the default case, to tell PDEM's error from
# the default MCM's own sampling error (its 2000 samples resolve std only to ~3.6 %).
# The first 2000 samples are the default run's (MCM points are seeded per sample).
# Use on top of the default:
#   snakemake --cores 2 --until mcm --configfile config/config.yaml config/default-mcm-reference.yaml
# (~25 min on 2 cores).
study:
  name: default-mcm-reference
  results: results/default-ref
points:
  mcm:
    n_samples: 10000
dask:
  batch_size: 250
