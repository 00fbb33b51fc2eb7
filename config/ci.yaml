# 2-core smoke run for CI: every stage on a short train and a single span, in seconds.
# The planar model: over config/planar.yaml (its extends: line; the Snakefile and ttbpdem
# validate read it first):  snakemake --cores 2 --configfile config/ci.yaml
extends: planar.yaml    # read first (relative to this folder): the file this one goes over
study:
  name: ci-smoke
  results: results/ci
points:
  n_points: 31
  voronoi_samples: 20000
  mcm:
    n_samples: 40
irregularity:
  n_harmonics: 2
train:
  composition: [tractor, trailer, trailer, tractor]
bridge:
  n_spans: 1
simulation:
  start_before_bridge: 30.0
dask:
  batch_size: 20
speed_sweep:
  speeds_kmh: [200, 300, 400]
responses:
  carbody4_acceleration:
    limits:                     # besides config.yaml's comfort limits, which this short run never reaches
      ci_check: {value: 0.2, kind: abs, description: "not a code limit: a value inside this short run's distribution, so that the smoke run compares nonzero PDEM and MCM probabilities"}
