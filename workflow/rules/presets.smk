# Presets side by side (docs/analysis.md, "Presets side by side"): Figures 6 and 7 and the
# maximum density of every study or preset whose pooled tables exist so far, one row per
# preset and aggregate definition.  Like reproduction_presets, not part of `all`:
# snakemake --cores 2 results/reproduction/presets_figures.png


localrules:
    presets_figure,


rule presets_figure:
    input:
        aggregates=[s[1] for s in PRESET_TABLE_SETS],
        timeseries=[s[2] for s in PRESET_TABLE_SETS],
    output:
        report(
            "results/reproduction/presets_figures.png",
            caption="../report/presets_figure.rst",
            category="Reproduction",
            labels={"item": "Figures 6, 7 and max density of every preset"},
        ),
    log:
        "results/logs/presets_figure.log",
    conda:
        "../envs/claysed.yaml"
    params:
        names=[s[0] for s in PRESET_TABLE_SETS],
        dpi=FIGURES["dpi"],
    script:
        "../scripts/presets_figure.py"
