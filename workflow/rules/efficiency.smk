# How many samples PDEM and MCM need for the same accuracy (config efficiency: section;
# ttbpdem.efficiency): PDEM at each point count, one job each, then both methods' error
# against the run's MCM samples (the reference).
rule efficiency_pdem:
    input:
        contact=contact_input,
    output:
        density=results("efficiency/pdem-{n}.nc"),
    wildcard_constraints:
        n=r"\d+",
    params:
        config=reads("efficiency_pdem"),
        code=stage_code("efficiency_pdem"),
    log:
        results("logs/efficiency/pdem-{n}.log"),
    benchmark:
        results("benchmarks/efficiency/pdem-{n}.tsv")
    threads: workflow.cores
    resources:
        mem_mb=8000,
        runtime=240,
    conda:
        "../envs/ttbpdem.yaml"
    script:
        "../scripts/stage.py"


rule efficiency:
    input:
        pdem=expand(results("efficiency/pdem-{n}.nc"), n=EFFICIENCY["n_points"]),
        mcm=sample_files("mcm"),
    output:
        netcdf=results("efficiency.nc"),
        csv=report(results("efficiency.csv"), caption="../report/efficiency.rst", category="Efficiency"),
        figure=report(results("figures/efficiency.png"), caption="../report/efficiency.rst", category="Efficiency"),
    params:
        config=reads("efficiency"),
        code=stage_code("efficiency"),
    log:
        results("logs/efficiency.log"),
    benchmark:
        results("benchmarks/efficiency.tsv")
    threads: 1
    resources:
        mem_mb=8000,
        runtime=30,
    conda:
        "../envs/ttbpdem.yaml"
    script:
        "../scripts/stage.py"
