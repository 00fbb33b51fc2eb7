# The planar (vertical) model's default: the paper's case (Yu & Mao 2017) on 10-DOF vehicles
# riding one lumped rail on discrete supports over the vertical girders (no lateral dynamics,
# no wheel/rail contact geometry), shortened to a few minutes on 2 cores: a 4-car train (the
# paper runs 8, config/paper-planar.yaml) starting 50 m before the three 32 m spans, 401
# points against 2000 MCM samples. Until issue 20 this was the embedded default. Over it:
#   snakemake --cores 2 --configfile config/planar.yaml
# (Snakemake reads config/config.yaml first; ttbpdem validate config/planar.yaml the same.)
# The planar studies (config/ci.yaml, paper-planar.yaml, planar-mcm-reference.yaml,
# examples/) go over this file: their extends: lines name it, so each is given alone.
extends: config.yaml    # read first (relative to this folder): the file this one goes over
study:
  name: planar
  results: results/planar

points:
  n_points: 401                 # against a 10,000-sample MCM the car-body std is within 1.4 % with
                                # 401 points, 3.4 % with 199 (Korobov H = 110 wins among the candidates)
  mcm:
    n_samples: 2000

irregularity:
  spectrum: german_low_interference
  components: [vertical_profile]   # the planar model rides on the mean profile (Eq. 33)
  n_harmonics: 8                # 16 dimensions

train:
  composition: [tractor, trailer, trailer, tractor]

bridge:
  spatial: {enabled: false}     # the planar model has the vertical girders only

simulation:
  model: planar
  solver: exact                 # the reference (fast: about half the time, docs/performance.md)
  start_before_bridge: 50.0
  contact_tolerance: 1.0e-8     # of the axle load

speed_sweep:
  speeds_kmh: [100, 125, 150, 175, 200, 225, 250, 275, 300, 325, 350, 375, 400,
               425, 450, 475, 500, 525, 550, 575, 600]

summary:
  enabled: false                # the paper's numbers are the spatial model's (config/config.yaml)

responses:                      # the default's lateral and contact responses removed (null)
  carbody2_displacement: null
  carbody2_acceleration: null
  carbody2_lateral_acceleration: null
  wheel1_left_lateral_force: null
  wheel1_left_contact_position: null
  wheel1_left_derailment: null
  wheel1_left_unloading: null
  wheelset1_lateral: null
  carbody3_displacement: {variable: carbody_vertical_displacement, vehicle: 3}
  carbody4_acceleration:
    variable: carbody_vertical_acceleration
    vehicle: 4
    limits:
      comfort_very_good: {value: 1.0, kind: abs, description: "EN 1990 A2.4.4.3.2, Table A2.9: vertical car-body acceleration b_v, very good comfort"}
      comfort_good: {value: 1.3, kind: abs, description: "EN 1990 A2.4.4.3.2, Table A2.9: b_v, good comfort"}
      comfort_acceptable: {value: 2.0, kind: abs, description: "EN 1990 A2.4.4.3.2, Table A2.9: b_v, acceptable comfort"}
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

dask:
  batch_size: 1000              # few large batches: each Dask start-up and model build costs seconds
