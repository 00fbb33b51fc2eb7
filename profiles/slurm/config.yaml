# SLURM profile: `snakemake --profile profiles/slurm` (needs the plugin:
# `pip install -e ".[slurm]"`). Put the site's partition and account in
# default-resources (slurm_partition, slurm_account) or pass them with
# --default-resources. Science stays in config/.
executor: slurm
jobs: 100                   # jobs queued at once
latency-wait: 60            # shared file systems show outputs late
rerun-incomplete: true
retries: 1                  # a job that hit its memory or time limit is retried once...
printshellcmds: true

# Memory (MB) from the peak RSS summed over each job's processes on the default config
# (Snakemake's benchmark files, README "Interrupted runs, clusters and installs"), with a
# margin; `attempt` doubles memory and time on the retry. Time (min) is generous.
# The rules' own `resources` are 2-8 GB guesses for a workstation; every rule is set here.
default-resources:
  mem_mb: 1000 * attempt
  runtime: 15 * attempt

set-threads:
  simulate: 8               # Dask workers per batch job
  speed_sweep: 8
  random_sweep_speed: 8
  efficiency_pdem: 8

set-resources:
  points: {mem_mb: 500 * attempt}               # 160 MB measured
  mcm_points: {mem_mb: 500 * attempt}           # 179 MB
  irregularities: {mem_mb: 500 * attempt}       # 208 MB
  mcm_irregularities: {mem_mb: 600 * attempt}   # 328 MB (2000 samples)
  compare: {mem_mb: 500 * attempt}              # 194 MB
  figures: {mem_mb: 1000 * attempt}             # not measured
  contact_figures: {mem_mb: 1000 * attempt}     # not measured
  simulate:
    # a default batch of 1000 samples on 2 workers: 1.43-1.65 GB (the results gathered in
    # the job's main process, about 1 GB, and about 300 MB per worker)
    mem_mb: (1500 + 300 * threads) * attempt
    runtime: 60 * attempt
  speed_sweep:              # not measured: a few results and one model per worker
    mem_mb: (600 + 300 * threads) * attempt
    runtime: 30 * attempt
  deterministic:            # not measured: one sample
    mem_mb: 1000 * attempt
  contact_table:            # not measured
    mem_mb: 1000 * attempt
  pdem:
    # every batch of the sample set in memory: 385-425 MB for 82 MB of pdem batches
    mem_mb: (400 + 3 * input.size_mb) * attempt
    runtime: 30 * attempt
  mcm:
    # 1.25-1.33 GB for 410 MB of MCM batches (2000 samples)
    mem_mb: (400 + 3.5 * input.size_mb) * attempt
    runtime: 30 * attempt
  response_figures:         # not measured: reads the MCM batches as mcm does
    mem_mb: (600 + 3.5 * input.size_mb) * attempt
  reliability:              # 654 MB for the spatial default at 101 + 400 samples; reads both sets
    mem_mb: (700 + 3.5 * input.size_mb) * attempt
  contact_position_figure:  # 497 MB for the spatial default at 400 samples; reads the MCM batches
    mem_mb: (600 + 3.5 * input.size_mb) * attempt
  summary: {mem_mb: 500 * attempt}              # 209 MB measured (the default)
  efficiency_pdem:
    # 1.16-1.84 GB for 101-809 points of the spatial default on 2 workers (config/efficiency.yaml)
    mem_mb: (1500 + 300 * threads) * attempt
    runtime: 120 * attempt
  random_sweep_speed:
    # 0.91-0.92 GB for the 400 points of config/speed-sweep.yaml on 2 workers (only the
    # peaks are kept); 60-190 s a speed there
    mem_mb: (600 + 300 * threads) * attempt
    runtime: 60 * attempt
  random_sweep: {mem_mb: 500 * attempt}         # 337 MB measured (the tiny test config)
  efficiency:               # 3.07 GB for 991 MB of MCM batches (3200 samples)
    mem_mb: (400 + 3.5 * input.size_mb) * attempt
    runtime: 30 * attempt
