# The paper's case (Yu Z., Mao J. (2017), Probability analysis of train-track-bridge
# interactions using a random wheel/rail contact model, Eng. Struct. 144, 120-138,
# section 4): 8 cars (2 tractors, 6 trailers) at 250 km/h over three 32 m simply supported
# box girders on the slab track of config/config.yaml, on the planar model. The planar default
# (config/planar.yaml) is this case shortened to 4 cars; config/paper-planar.yaml adds the
# paper's sample counts; config/paper.yaml is the spatial model's case.
# Over the planar default (its extends: line):
#   snakemake --cores 2 --configfile config/examples/yu-mao-2017.yaml --until deterministic
#
# What it should give (tests/test_examples.py checks them within 1 %):
#   * static wheel loads 78.48 kN (tractor: (48000 + 2 x 3200 + 4 x 2400) kg / 8 x g) and
#     71.61 kN (trailer); 78.5 kN is the paper's;
#   * largest static mid-span deflection of a span 0.997 mm (hand calculation: the
#     32 m girder's influence line under the train's axles);
#   * first frequency 4.95 Hz, the paper's (the deck's 36287 kg/m and EI = 3.778e11
#     N m2: 4.949 Hz in closed form; the three spans' first bending modes lie together).
extends: ../planar.yaml    # read first (relative to this folder): the file this one goes over
study:
  name: yu-mao-2017
  results: results/yu-mao-2017

train:
  composition: [tractor, trailer, trailer, trailer, trailer, trailer, trailer, tractor]

simulation:
  start_before_bridge: 100.0
