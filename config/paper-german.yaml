# The paper's case on its own spectrum, German low interference (Yu & Mao 2017, Sec. 4.2:
# 0.04-3.14 rad/m, the default's modulation 0.7 on the bridge), beside config/paper.yaml's
# Chinese high-speed spectrum for Figs. 16-18: the same points, train, track and bridge, its
# own results folder, so the two runs share nothing but their inputs' code. The summary of
# config/paper.yaml reads this run's PDEM densities (its summary.against):
#   snakemake --cores 2 --configfile config/paper-german.yaml --until pdem
# On the spatial model at 250 km/h 5 of its first 9 points run a wheel onto its flange (a
# lateral oscillation at the kinematic wavelength, 28 m, grows past 6 mm, where the LMA's
# hunting speed falls below 250 km/h) and climb it, at dt 2.5e-4 s too; each is reported by
# name (docs/models.md, "Flange impacts"): the reason config/paper.yaml runs the Chinese
# spectrum, and this run does not finish until that is resolved.
extends: paper.yaml    # read first (relative to this folder): the file this one goes over
study:
  name: paper-german
  results: results/paper-german
irregularity:
  spectrum: german_low_interference
summary:
  enabled: false                # config/paper.yaml's summary sets the two side by side
