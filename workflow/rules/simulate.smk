# One simulation per grid point and replicate seed (the only heavy jobs of the study).


rule simulate:
    output:
        f"{RUN}/trajectory.nc",
    log:
        f"{RESULTS}/logs/simulate/{POINT}/seed={{seed}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/simulate/{POINT}/seed={{seed}}.tsv"
    conda:
        "../envs/claysed.yaml"
    # Threads of the pair-force loop (used from 2,000 particles on; the trajectory does not
    # depend on them), memory [MB] and runtime [min]: the config's resources.simulate
    # (config/config.yaml; config/presets/large.yaml asks for more).  Raise threads only
    # on otherwise idle cores.
    threads: SIMULATE_JOB["threads"]
    resources:
        mem_mb=SIMULATE_JOB["mem_mb"],
        runtime=SIMULATE_JOB["runtime"],
    params:
        run=run_config,
    script:
        "../scripts/simulate.py"
