# Aggregates under more than one definition (docs/analysis.md): the per-frame contacts of
# every run (primary, secondary, bound pairs, clustered fraction under the gap rule, the
# well rule and the engine's clusters), one time-series figure per condition, and the
# tables and Figures 6, 7 and max density of each of analysis.extra_sources.
# Extra outputs of `all`: DEFINITION_OUTPUTS.


wildcard_constraints:
    source="gap|engine|energy",
    figure="|".join(DENSITY_FIGURES),


localrules:
    analyse_definitions,
    combine_contacts,
    timeseries_figure,
    combine_source,
    density_figure_source,


rule analyse_definitions:
    input:
        f"{RUN}/trajectory.nc",
    output:
        contacts=f"{RUN}/contacts.csv",
        tables=[
            f"{RUN}/{source}/{name}" for source in EXTRA_SOURCES for name in RUN_TABLES
        ],
    log:
        f"{RESULTS}/logs/analyse_definitions/{POINT}/seed={{seed}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/analyse_definitions/{POINT}/seed={{seed}}.tsv"
    conda:
        "../envs/claysed.yaml"
    params:
        run=lambda wildcards: f"{point_of(wildcards)}/seed={wildcards.seed}",
        sources=EXTRA_SOURCES,
        gap_threshold=ANALYSIS["gap_threshold"],
        min_particles=ANALYSIS["min_particles"],
        density_definition=ANALYSIS["density_definition"],
        well_depth_kT=ANALYSIS["well_depth_kT"],
    script:
        "../scripts/analyse_definitions.py"


rule combine_contacts:
    input:
        expand("{run}/contacts.csv", run=RUNS),
    output:
        table=f"{RESULTS}/tables/contacts.csv",
        page=report(
            f"{RESULTS}/tables/contacts.html",
            caption="../report/contacts.rst",
            category="Tables",
            labels={"item": "Contacts per run and frame"},
        ),
    log:
        f"{RESULTS}/logs/combine_contacts.log",
    conda:
        "../envs/claysed.yaml"
    params:
        title="Contacts and clustered fractions per run and stored frame",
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
            labels={"item": "Series {ionic_strength} mol/L, {surface_potential} V"},
        ),
    log:
        f"{RESULTS}/logs/figures/timeseries/{POINT}.log",
    conda:
        "../envs/claysed.yaml"
    params:
        condition=lambda wildcards: [
            POINT_VALUES[point_of(wildcards)][c] for c in CONDITIONS
        ],
        dpi=FIGURES["dpi"],
    script:
        "../scripts/timeseries_figure.py"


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
            labels={"item": "{figure} under the {source} definition"},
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
