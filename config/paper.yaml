# The paper's spatial case (Yu & Mao 2017, Sec. 4): 8 cars at 250 km/h starting 100 m
# before the three 32 m spans of the 3D bridge (girders with vertical and lateral bending
# and torsion, bearings, piers; the track at e = 2.5 m), all four irregularity components,
# 401 PDEM points (the paper's 400 and one: a prime, see points) and 9999 MCM samples:
# about 6 s a sample on one core (10,400 samples: 18 h on one core), so run it in parts or on
# a cluster (profiles/slurm).
# Use on top of the default:
#   snakemake --cores 2 --configfile config/config.yaml config/paper.yaml
# make bench CONFIG="config/config.yaml config/paper.yaml" times one sample.
study:
  name: paper
  results: results/paper
points:
  n_points: 401                 # prime: every Korobov vector is a candidate (none of n = 400 has 40
  lattice: adapted              # distinct columns); the one that integrates the run's irregularity
                                # best kept the lateral responses' std within 1.2 x MCM's own bound in 40
                                # and 80 dimensions; CBC 400 1.9 x, Korobov 3.7 x (README, spatial)
  mcm:
    n_samples: 9999
irregularity:
  spectrum: chinese_high_speed  # German low interference at 250 km/h throws some samples onto
                                # the flange, which needs a shorter dt (see README, spatial)
  components: [vertical_profile, cross_level, alignment, gauge]
  n_harmonics: 5                # 40 dimensions
train:
  composition: [tractor, trailer, trailer, trailer, trailer, trailer, trailer, tractor]
bridge:
  spatial: {enabled: true}
simulation:
  model: spatial
  contact_tolerance: 1.0e-6     # 0.16 N on a 157 kN axle: two contact iterations a step, not three
  start_before_bridge: 100.0
dask:
  batch_size: 200
responses:
  carbody4_lateral_acceleration: {variable: carbody_lateral_acceleration, vehicle: 4}
  wheel1_left_contact_position: {variable: contact_position_on_rail, vehicle: 1, wheelset: 1, side: left}
  wheel1_left_lateral_force: {variable: wheel_rail_lateral_force, vehicle: 1, wheelset: 1, side: left}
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
