# Aggregates under more than one definition (docs/analysis.md): the per-frame contacts of
# every run (primary, secondary, bound pairs, clustered fraction under the gap rule, the
# well rule and the engine's clusters), one time-series figure per condition, and the
# tables and Figures 6, 7 and max density of each of analysis.extra_sources.
# Extra outputs of `all`: DEFINITION_OUTPUTS.


wildcard_constraints:
    source="gap|engine|energy",
    figure="|".join(DENSITY_FIGURES),


localrules:
    contacts,
    combine_contacts,
    timeseries_figure,
    analyse_source,
    combine_source,
    density_figure_source,


rule contacts:
    input:
        f"{RUN}/trajectory.nc",
    output:
        f"{RUN}/contacts.csv",
    log:
        f"{RESULTS}/logs/contacts/{POINT}/seed={{seed}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/contacts/{POINT}/seed={{seed}}.tsv"
    conda:
        "../envs/claysed.yaml"
    params:
        run=lambda wildcards: f"{point_of(wildcards)}/seed={wildcards.seed}",
        gap_threshold=ANALYSIS["gap_threshold"],
        well_depth_kT=ANALYSIS["well_depth_kT"],
        min_particles=ANALYSIS["min_particles"],
    script:
        "../scripts/contacts.py"


rule combine_contacts:
    input:
        expand("{run}/contacts.csv", run=RUNS),
    output:
        report(
            f"{RESULTS}/tables/contacts.csv",
            caption="../report/contacts.rst",
            category="Tables",
        ),
    log:
        f"{RESULTS}/logs/combine_contacts.log",
    conda:
        "../envs/claysed.yaml"
    script:
        "../scripts/concat_tables.py"


rule timeseries_figure:
    input:
        f"{RESULTS}/tables/contacts.csv",
    output:
        report(
            f"{RESULTS}/figures/timeseries/{POINT}.png",
            caption="../report/timeseries_figure.rst",
            category="Time series",
        ),
    log:
        f"{RESULTS}/logs/figures/timeseries/{POINT}.log",
    conda:
        "../envs/claysed.yaml"
    params:
        ionic_strength=lambda wildcards: POINT_VALUES[point_of(wildcards)][
            "ionic_strength"
        ],
        surface_potential=lambda wildcards: POINT_VALUES[point_of(wildcards)][
            "surface_potential"
        ],
        dpi=FIGURES["dpi"],
    script:
        "../scripts/timeseries_figure.py"


rule analyse_source:
    input:
        f"{RUN}/trajectory.nc",
    output:
        aggregates=f"{RUN}/{{source}}/aggregates.csv",
        timeseries=f"{RUN}/{{source}}/timeseries.csv",
        sidecar=f"{RUN}/{{source}}/aggregates.json",
    log:
        f"{RESULTS}/logs/analyse/{POINT}/seed={{seed}}.{{source}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/analyse/{POINT}/seed={{seed}}.{{source}}.tsv"
    conda:
        "../envs/claysed.yaml"
    params:
        run=lambda wildcards: f"{point_of(wildcards)}/seed={wildcards.seed}",
        gap_threshold=ANALYSIS["gap_threshold"],
        min_particles=ANALYSIS["min_particles"],
        density_definition=ANALYSIS["density_definition"],
        aggregate_source=lambda wildcards: wildcards.source,
        well_depth_kT=ANALYSIS["well_depth_kT"],
    script:
        "../scripts/analyse.py"


rule combine_source:
    input:
        aggregates=expand("{run}/{{source}}/aggregates.csv", run=RUNS),
        timeseries=expand("{run}/{{source}}/timeseries.csv", run=RUNS),
        experimental=EXPERIMENTAL_FILES,
    output:
        aggregates=f"{RESULTS}/tables/{{source}}/aggregates.csv",
        timeseries=f"{RESULTS}/tables/{{source}}/timeseries.csv",
        final=f"{RESULTS}/tables/{{source}}/aggregates_final.csv",
        summary=f"{RESULTS}/tables/{{source}}/summary.csv",
        comparison=f"{RESULTS}/tables/{{source}}/comparison.csv",
        max_density=f"{RESULTS}/tables/{{source}}/max_density.csv",
    log:
        f"{RESULTS}/logs/combine.{{source}}.log",
    conda:
        "../envs/claysed.yaml"
    params:
        frame=ANALYSIS["frame"],
        experimental_directory=experimental_directory,
    script:
        "../scripts/combine.py"


rule density_figure_source:
    input:
        aggregates=f"{RESULTS}/tables/{{source}}/aggregates.csv",
        timeseries=f"{RESULTS}/tables/{{source}}/timeseries.csv",
        contacts=f"{RESULTS}/tables/contacts.csv",
        experimental=EXPERIMENTAL_FILES,
    output:
        report(
            f"{RESULTS}/figures/{{source}}/{{figure}}.png",
            caption="../report/density_figure_source.rst",
            category="Aggregation, other definitions",
        ),
    log:
        f"{RESULTS}/logs/figures/{{source}}/{{figure}}.log",
    conda:
        "../envs/claysed.yaml"
    params:
        figure=lambda wildcards: wildcards.figure,
        conditions=lambda wildcards: DENSITY_FIGURE_CONDITIONS[wildcards.figure],
        frame=ANALYSIS["frame"],
        experimental_directory=experimental_directory,
        experimental_overlay=FIGURES["experimental_overlay"],
        dpi=FIGURES["dpi"],
    script:
        "../scripts/density_figure.py"
