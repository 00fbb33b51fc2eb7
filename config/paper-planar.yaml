# The paper's sample counts on the planar model: 400 NTM points against 9999 Monte Carlo
# samples (Yu & Mao 2017, section 4), 8-car train starting 100 m before the bridge.
# Over the planar default (its extends: line), after the Chinese spectrum's densities:
#   snakemake --cores 2 --configfile config/paper-planar-chinese.yaml --until pdem
#   snakemake --cores 2 --configfile config/paper-planar.yaml
# (make paper-planar: both).
# Batches are independent Snakemake jobs: run it in parts (e.g. --until pdem, or a subset
# of batch files as targets) or on a cluster executor.
extends: planar.yaml    # read first (relative to this folder): the file this one goes over
study:
  name: paper-planar
  results: results/paper-planar
points:
  n_points: 400                 # the paper's count. lambda(400) = 20: Korobov sets fit 20 dims only with
                                # order-20 generators, and the CD-best one aliases with the SHF phases late
                                # in the run (SHF quadrature error 0.53); the adapted lattice (default) 0.18.
  n_candidates: 256             # n = 400 admits only weak Korobov sets in 20 dims: random candidates win
  mcm:
    n_samples: 9999
irregularity:
  components: [vertical_profile]
  n_harmonics: 10               # 20 dims: the most n = 400 admits
train:
  composition: [tractor, trailer, trailer, trailer, trailer, trailer, trailer, tractor]
simulation:
  start_before_bridge: 100.0
dask:
  batch_size: 200
summary:                        # results/paper-planar/summary.csv: the paper's numbers beside ours
  enabled: true
  vehicle_displacement: carbody3_displacement     # the paper's Fig. 12: car body 3
  vertical_acceleration: carbody4_acceleration    # Fig. 17: car body 4
  lateral_acceleration: null                      # Fig. 18: no lateral dynamics on this model
  against:                      # Figs. 16-17's other spectrum: config/paper-planar-chinese.yaml, run first
    spectrum: chinese_high_speed
    results: results/paper-planar-chinese
