# The dynamic coefficient on the random track against speed (config random_sweep: section;
# ttbpdem.sweep; Yu & Mao 2017, Fig. 19): the PDEM points at each speed of
# speed_sweep.speeds_kmh, one job a speed, then their densities beside the smooth curve.
rule random_sweep_speed:
    input:
        irregularities=results(IRREGULARITY_FILE["pdem"]),
        contact=contact_input,
    output:
        peaks=results("random_sweep/speed-{speed}.nc"),
    wildcard_constraints:
        speed=r"\d+(\.\d+)?",
    params:
        config=reads("random_sweep_speed"),
        code=stage_code("random_sweep_speed"),
    log:
        results("logs/random_sweep/speed-{speed}.log"),
    benchmark:
        results("benchmarks/random_sweep/speed-{speed}.tsv")
    threads: workflow.cores
    resources:
        mem_mb=4000,
        runtime=120,
    conda:
        "../envs/ttbpdem.yaml"
    script:
        "../scripts/stage.py"


rule random_sweep:
    input:
        peaks=expand(results("random_sweep/speed-{speed}.nc"), speed=SWEEP_SPEEDS),
        sweep=rules.speed_sweep.output.sweep,
    output:
        sweep=results("random_sweep.nc"),
        figure=report(results("figures/random_sweep.png"), caption="../report/random_sweep.rst", category="Paper"),
    params:
        config=reads("random_sweep"),
        code=stage_code("random_sweep"),
    log:
        results("logs/random_sweep.log"),
    benchmark:
        results("benchmarks/random_sweep.tsv")
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    conda:
        "../envs/ttbpdem.yaml"
    script:
        "../scripts/stage.py"
