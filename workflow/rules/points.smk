rule points:
    output:
        points=results("points.nc"),
    params:
        points={k: v for k, v in config["points"].items() if k != "mcm"},
        seed=config["study"]["seed"],
        # the adapted lattice is scored on the run's irregularity
        irregularity=config["irregularity"],
        train=config["train"],
        bridge=config["bridge"],
        simulation=config["simulation"],
        margin=config["track"]["margin"],
        code=source_hash("points", "irregularity", "spectra", "layout", "stages"),
    log:
        results("logs/points.log"),
    benchmark:
        results("benchmarks/points.tsv")
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    conda:
        "../envs/ttbpdem.yaml"
    script:
        "../scripts/stage.py"


# The MCM points are their own job: changing the PDEM point set leaves MCM untouched.
# (Not `use rule points`: that would merge the PDEM rule's params into this one.)
rule mcm_points:
    output:
        points=results("mcm_points.nc"),
    params:
        mcm=config["points"]["mcm"],
        seed=config["study"]["seed"],
        n_harmonics=config["irregularity"]["n_harmonics"],
        components=config["irregularity"]["components"],
        code=source_hash("points", "stages"),
    log:
        results("logs/mcm_points.log"),
    benchmark:
        results("benchmarks/mcm_points.tsv")
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    conda:
        "../envs/ttbpdem.yaml"
    script:
        "../scripts/stage.py"
