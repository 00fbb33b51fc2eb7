# 2-core smoke run of the spatial model for CI: every stage, a short train on one span of
# the vertical girders, the exact solver (the reference; the default run takes the fast one
# on the 3D bridge). Overrides config/config.yaml (Snakemake merges --configfile files in order):
#   snakemake --cores 2 --configfile config/spatial-ci.yaml
extends: config.yaml    # read first (relative to this folder): the file this one goes over
study:
  name: ci-spatial
  results: results/ci-spatial
points:
  n_points: 31
  voronoi_samples: 20000
  mcm:
    n_samples: 40
irregularity:
  n_harmonics: 1                # 8 dimensions
bridge:
  n_spans: 1
  spatial: {enabled: false}     # the vertical girders (the 3D bridge: the default run)
simulation:
  solver: exact
dask:
  batch_size: 20
speed_sweep:
  speeds_kmh: [200, 300]
summary:
  enabled: false                # its responses are the contact's; the default run makes the summary

responses:
  carbody2_displacement: null
  carbody2_acceleration: null
  wheel1_left_force:
    variable: wheel_rail_normal_force
    vehicle: 1
    wheelset: 1
    side: left
    peak: min
    limits:
      unloading_ratio_0.6:      # N: 40 % of the static wheel load 78.48 kN
        value: 3.139e+4
        kind: min
        description: "wheel unloading dQ/Q0 <= 0.6 (EN 14363; GB 5599 allowable limit): Q >= 0.4 Q0"
