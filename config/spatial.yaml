# The spatial model through every stage in a few minutes on 2 cores: a tractor and a
# trailer at 250 km/h over the three 32 m spans of the 3D bridge (bearings, piers, the
# track at e = 2.5 m), all four irregularity components with 2 harmonics each
# (16 dimensions), 101 PDEM points against 400 MCM samples: too few for the lateral forces
# (README, spatial; config/paper.yaml has the paper's count). Use on top of the default:
#   snakemake --cores 2 --configfile config/config.yaml config/spatial.yaml
study:
  name: spatial
  results: results/spatial
points:
  n_points: 101                 # prime: every Korobov vector is a candidate
  lattice: adapted              # in 16 dimensions the lateral force's std came 11 % off MCM's with 101
                                # points (CBC 52 %, Korobov 40 %, random 14 %; README, spatial)
  mcm:
    n_samples: 400
irregularity:
  spectrum: chinese_high_speed  # German low interference at 250 km/h throws some samples onto
                                # the flange, which needs a shorter dt (see README, spatial)
  components: [vertical_profile, cross_level, alignment, gauge]
  n_harmonics: 2
train:
  composition: [tractor, trailer]
bridge:
  spatial: {enabled: true}
simulation:
  model: spatial
  contact_tolerance: 1.0e-6     # 0.16 N on a 157 kN axle: two contact iterations a step, not three
  start_before_bridge: 30.0
dask:
  batch_size: 101
speed_sweep:
  speeds_kmh: [200, 250, 300]
responses:
  carbody3_displacement: null
  carbody4_acceleration: null
  carbody2_lateral_acceleration: {variable: carbody_lateral_acceleration, vehicle: 2}
  wheel1_left_lateral_force: {variable: wheel_rail_lateral_force, vehicle: 1, wheelset: 1, side: left}
  wheel1_left_contact_position: {variable: contact_position_on_rail, vehicle: 1, wheelset: 1, side: left}
  wheel1_left_derailment:
    variable: derailment_coefficient
    vehicle: 1
    wheelset: 1
    side: left
    limits:
      derailment_0.8: {value: 0.8, kind: max, description: "derailment coefficient Q/P <= 0.8 (EN 14363 (Y/Q) limit; GB 5599 / TB 10621 high-speed limit)"}
  wheel1_left_unloading:
    variable: wheel_unloading_ratio
    vehicle: 1
    wheelset: 1
    side: left
    limits:
      unloading_0.6: {value: 0.6, kind: max, description: "wheel unloading dQ/Q0 <= 0.6 (EN 14363; GB 5599 allowable limit)"}
  wheelset1_lateral: {variable: wheelset_lateral_displacement, vehicle: 1, wheelset: 1}
