# One movie per condition: the run of the first seed, every frame drawn to scale
# (claysed.movie; docs/export.md).


rule movie:
    input:
        f"{RESULTS}/runs/{POINT}/seed={SEEDS[0]}/trajectory.nc",
    output:
        report(
            f"{RESULTS}/movies/{POINT}/movie.mp4",
            caption="../report/movie.rst",
            category="Movies",
            labels={"item": "Movie at {ionic_strength} mol/L, {surface_potential} V"},
        ),
    log:
        f"{RESULTS}/logs/movie/{POINT}.log",
    benchmark:
        f"{RESULTS}/benchmarks/movie/{POINT}.tsv"
    conda:
        "../envs/claysed.yaml"
    # Measured: ~10 s and < 300 MB for 700 particles and 71 frames
    # (benchmarks/movie_benchmark.py).
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        seed=SEEDS[0],
    script:
        "../scripts/movie.py"
