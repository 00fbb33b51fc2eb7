# A ballasted track instead of the slab track: rail pads, half-sleeper and ballast masses,
# subgrade springs, after the model of Zhai, Wang & Lin (2004), J. Sound Vib. 270, 673-683.
# The values are typical of that model as quoted in the secondary literature and are NOT
# checked against the paper's table; the shear coupling between neighbouring ballast
# masses of that model is not represented. All values per rail and support.
# Use over either model:  snakemake --cores 2 --configfile config/ballasted-track.yaml
#   (the spatial default), or --configfile config/planar.yaml config/ballasted-track.yaml
extends: config.yaml    # read first (relative to this folder): the file this one goes over
study:
  name: ballasted-track
  results: results/ballasted-track
track:
  support_spacing: 0.6
  fastener: {stiffness: 7.8e+7, damping: 5.0e+4}            # rail pad
  layers:
    - {name: sleeper, mass: 125.5, stiffness: 1.8e+8, damping: 5.88e+4}   # spring: ballast
    - {name: ballast, mass: 405.7, stiffness: 6.5e+7, damping: 3.1e+4}    # spring: subgrade
responses:
  span1_acceleration:           # EN 1990's deck limit of a ballasted track, not the slab's 5.0
    limits:
      en1990_ballastless: null
      en1990_ballasted: {value: 3.5, kind: abs, description: "EN 1990:2002/A1:2005 Annex A2, A2.4.4.2.1(4): peak deck acceleration, ballasted track, 3.5 m s-2"}
