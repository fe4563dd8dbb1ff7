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
        timeseries=f"{RESULTS}/tables/timeseries.csv",
        final=f"{RESULTS}/tables/aggregates_final.csv",
        summary=f"{RESULTS}/tables/summary.csv",
        comparison=f"{RESULTS}/tables/comparison.csv",
        max_density=f"{RESULTS}/tables/max_density.csv",
        timeseries_page=report(
            f"{RESULTS}/tables/timeseries.html",
            caption="../report/timeseries.rst",
            category="Tables",
            labels={"item": "Aggregates per run and frame"},
        ),
        final_page=report(
            f"{RESULTS}/tables/aggregates_final.html",
            caption="../report/aggregates_final.rst",
            category="Tables",
            labels={"item": "Aggregates of the last frame"},
        ),
        summary_page=report(
            f"{RESULTS}/tables/summary.html",
            caption="../report/summary.rst",
            category="Tables",
            labels={"item": "Summary per condition"},
        ),
        comparison_page=report(
            f"{RESULTS}/tables/comparison.html",
            caption="../report/comparison.rst",
            category="Tables",
            labels={"item": "Comparison with sourced values"},
        ),
        max_density_page=report(
            f"{RESULTS}/tables/max_density.html",
            caption="../report/max_density_table.rst",
            category="Tables",
            labels={"item": "Maximum density per run"},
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
