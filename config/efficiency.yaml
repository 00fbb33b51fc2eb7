# How many samples PDEM and MCM need for the same accuracy, on the default's spatial case
# (issue 21, item 5; beyond the paper, whose claim is 400 points for 9999 samples): PDEM
# at 101, 211, 401 and 809 points (primes), MCM subsets of 50 to 1600 samples, both against
# the run's 3200 MCM samples as the reference (the first 400 are the default run's: MCM
# points are seeded per sample). About 30 min on 2 cores (4700 samples):
#   snakemake --cores 2 --configfile config/efficiency.yaml -- efficiency
extends: config.yaml    # read first (relative to this folder): the file this one goes over
study:
  name: efficiency
  results: results/efficiency
points:
  mcm:
    n_samples: 3200
dask:
  batch_size: 800
summary:
  enabled: false                # the default run's
efficiency:
  enabled: true
  n_points: [101, 211, 401, 809]
  mcm_counts: [50, 100, 200, 400, 800, 1600]
