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
    # depend on them).  Raise with --set-threads simulate=N only on otherwise idle cores.
    threads: 1
    # Measured on the default config: <= 12 s and ~250 MB per run; generous margins for a
    # cluster (runtime in minutes).  Override per cluster in the profile (set-resources).
    resources:
        mem_mb=1000,
        runtime=60,
    params:
        run=run_config,
    script:
        "../scripts/simulate.py"
