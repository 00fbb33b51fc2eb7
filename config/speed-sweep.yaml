# Yu & Mao 2017, Fig. 19 by PDEM: the dynamic coefficient of the mid-span deflection (Eq. 49)
# on the random track against the train speed, 100-600 km/h, beside the smooth-track curve
# and the resonance speeds f1 d / i. The paper's planar counterpart (config/paper-planar.yaml:
# 8 cars, 3 x 32 m, its 400 points) on the paper's spectrum for Fig. 19, the Chinese
# high-speed one. One command, which runs only what the figure needs (points,
# irregularities, the smooth sweep, one job a speed, no Monte Carlo):
#   snakemake --cores 2 --configfile config/speed-sweep.yaml -- random_sweep
# (make speed-sweep). Choices:
# - the planar model: Fig. 19 is the girder's vertical deflection, which the planar model
#   computes as the spatial one does on the vertical girders (docs/verification.md), at a
#   tenth of the cost (26 speeds x 400 points = 10,400 runs);
# - the fast solver (within 0.3 % of the exact one's peaks, docs/performance.md);
# - the speeds every 20 km/h: the third-order resonance f1 d / 3 = 147 km/h and the first
#   441 km/h each fall between two of them; the paper's 0 km/h end is the static value
#   (coefficient 1), below 100 km/h a run takes many more steps for nothing to see.
extends: paper-planar.yaml    # read first (relative to this folder): the file this one goes over
study:
  name: speed-sweep
  results: results/speed-sweep
irregularity:
  spectrum: chinese_high_speed
simulation:
  solver: fast
speed_sweep:
  speeds_kmh: [100, 120, 140, 160, 180, 200, 220, 240, 260, 280, 300, 320, 340, 360, 380,
               400, 420, 440, 460, 480, 500, 520, 540, 560, 580, 600]
random_sweep:
  enabled: true
  quantile: 0.99
summary:
  enabled: false                # config/paper-planar.yaml's summary is that run's
