# The paper's spatial case (Yu & Mao 2017, Sec. 4): the default (config/config.yaml) with the
# paper's 8 cars at 250 km/h starting 100 m before the three 32 m spans of the 3D bridge,
# all four irregularity components with 5 harmonics each (40 dimensions), 401 PDEM points
# (the paper's 400 and one: a prime, see points) and 9999 MCM samples: about 5 s a sample
# on one core with the default's fast solver (10,400 samples: 14 h on one core), so run it
# in parts or on a cluster (profiles/slurm).
# Over the default:
#   snakemake --cores 2 --configfile config/paper-german.yaml --until pdem
#   snakemake --cores 2 --configfile config/paper.yaml
# (make paper: both; the summary's German rows read the first run's densities).
# make bench times its samples.
extends: config.yaml    # read first (relative to this folder): the file this one goes over
study:
  name: paper
  results: results/paper
points:
  n_points: 401                 # prime: every Korobov vector is a candidate (none of n = 400 has 40
                                # distinct columns); the one that integrates the run's irregularity
                                # best kept the lateral responses' std within 1.2 x MCM's own bound in 40
                                # and 80 dimensions; CBC 400 1.9 x, Korobov 3.7 x (README, spatial)
  mcm:
    n_samples: 9999
irregularity:
  n_harmonics: 5                # 40 dimensions; the default's Chinese spectrum (German low
                                # interference at 250 km/h throws some samples onto the flange)
train:
  composition: [tractor, trailer, trailer, trailer, trailer, trailer, trailer, tractor]
simulation:
  start_before_bridge: 100.0
dask:
  batch_size: 200
speed_sweep:                    # smooth track, dynamic coefficient against speed (Fig. 19), to 500 km/h:
  speeds_kmh: [100, 125, 150, 175, 200, 225, 250, 275, 300, 325, 350, 375, 400,
               425, 450, 475, 500]  # at 550 and 600 km/h the leading vehicle hunts and a wheel
                                    # climbs its flange on the smooth track (measured: wheelset 3,
                                    # 21-30 degrees, at 2.0-2.4 s); config/speed-sweep.yaml runs
                                    # Fig. 19 to 600 km/h on the planar model
summary:                        # results/paper/summary.csv: the paper's numbers beside ours
  enabled: true
  vehicle_displacement: carbody3_displacement     # the paper's Fig. 12: car body 3
  vertical_acceleration: carbody4_acceleration    # Figs. 17-18: car body 4
  lateral_acceleration: carbody4_lateral_acceleration
  against:                      # Figs. 16-18's other spectrum: config/paper-german.yaml, run first
    spectrum: german_low_interference
    results: results/paper-german
responses:                      # the default's, and the middle cars'
  carbody3_displacement: {variable: carbody_vertical_displacement, vehicle: 3}
  carbody4_acceleration: {variable: carbody_vertical_acceleration, vehicle: 4}
  carbody4_lateral_acceleration: {variable: carbody_lateral_acceleration, vehicle: 4}
