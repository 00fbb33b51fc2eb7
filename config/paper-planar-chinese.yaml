# The planar paper case (config/paper-planar.yaml: German low interference) on the Chinese
# high-speed spectrum, for Figs. 16-17 (Yu & Mao 2017, Sec. 4.4): the same points, train,
# track and bridge, its own results folder. config/paper-planar.yaml's summary reads this
# run's PDEM densities (its summary.against), so run it first:
#   snakemake --cores 2 --configfile config/paper-planar-chinese.yaml --until pdem
#   snakemake --cores 2 --configfile config/paper-planar.yaml
# (make paper-planar: both). The planar model has no lateral dynamics: Fig. 18's rows say so.
extends: paper-planar.yaml    # read first (relative to this folder): the file this one goes over
study:
  name: paper-planar-chinese
  results: results/paper-planar-chinese
irregularity:
  spectrum: chinese_high_speed
summary:
  enabled: false                # config/paper-planar.yaml's summary sets the two side by side
