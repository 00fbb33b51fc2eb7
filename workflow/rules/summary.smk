# The paper's Section 4 numbers beside the run's (config summary: section; ttbpdem.summary).
rule summary:
    input:
        comparison=rules.compare.output.netcdf,
        pdem=expand(results("pdem/{response}.nc"), response=SUMMARY_RESPONSES),
        against=against_densities,
        sweep=rules.speed_sweep.output.sweep,
        deterministic=rules.deterministic.output.response,
    output:
        csv=report(results("summary.csv"), caption="../report/summary.rst", category="Paper"),
    params:
        config=reads("summary"),
        code=stage_code("summary"),
    log:
        results("logs/summary.log"),
    benchmark:
        results("benchmarks/summary.tsv")
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    conda:
        "../envs/ttbpdem.yaml"
    script:
        "../scripts/stage.py"
