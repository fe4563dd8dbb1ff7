# Aggregate tables per run, then pooled over every run (docs/analysis.md).


localrules:
    analyse,
    combine,


rule analyse:
    input:
        f"{RUN}/trajectory.nc",
    output:
        aggregates=f"{RUN}/aggregates.csv",
        timeseries=f"{RUN}/timeseries.csv",
        sidecar=f"{RUN}/aggregates.json",
    log:
        f"{RESULTS}/logs/analyse/{POINT}/seed={{seed}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/analyse/{POINT}/seed={{seed}}.tsv"
    conda:
        "../envs/claysed.yaml"
    params:
        run=lambda wildcards: f"{point_of(wildcards)}/seed={wildcards.seed}",
        gap_threshold=ANALYSIS["gap_threshold"],
        min_particles=ANALYSIS["min_particles"],
        density_definition=ANALYSIS["density_definition"],
        aggregate_source=ANALYSIS["aggregate_source"],
        well_depth_kT=ANALYSIS["well_depth_kT"],
    script:
        "../scripts/analyse.py"


rule combine:
    input:
        aggregates=expand("{run}/aggregates.csv", run=RUNS),
        timeseries=expand("{run}/timeseries.csv", run=RUNS),
        experimental=EXPERIMENTAL_FILES,
    output:
        aggregates=f"{RESULTS}/tables/aggregates.csv",
        timeseries=report(
            f"{RESULTS}/tables/timeseries.csv",
            caption="../report/timeseries.rst",
            category="Tables",
        ),
        final=report(
            f"{RESULTS}/tables/aggregates_final.csv",
            caption="../report/aggregates_final.rst",
            category="Tables",
        ),
        summary=report(
            f"{RESULTS}/tables/summary.csv",
            caption="../report/summary.rst",
            category="Tables",
        ),
        comparison=report(
            f"{RESULTS}/tables/comparison.csv",
            caption="../report/comparison.rst",
            category="Tables",
        ),
        max_density=report(
            f"{RESULTS}/tables/max_density.csv",
            caption="../report/max_density_table.rst",
            category="Tables",
        ),
    log:
        f"{RESULTS}/logs/combine.log",
    benchmark:
        f"{RESULTS}/benchmarks/combine.tsv"
    conda:
        "../envs/claysed.yaml"
    params:
        frame=ANALYSIS["frame"],
        experimental_directory=experimental_directory,
    script:
        "../scripts/combine.py"
