# Presets side by side (docs/analysis.md, "Presets side by side"): Figures 6 and 7 and the
# maximum density of every study or preset whose pooled tables exist so far, one row per
# preset and aggregate definition.  Like reproduction_presets, not part of `all`:
# snakemake --cores 2 results/reproduction/presets_figures.png


def _preset_table_sets():
    """[(name, aggregates.csv, timeseries.csv)] of every pooled table set made so far
    (the study's and each preset's; each definition's), plus this run's own."""
    folders = {"study": Path("results/tables")}
    folders.update(
        {
            p.parent.parent.name: p.parent
            for p in Path("results/presets").glob("*/tables")
        }
    )
    if PRESET is not None:
        folders[PRESET] = Path(f"{RESULTS}/tables")
    sets = []
    for name, folder in sorted(folders.items()):
        if (folder / "aggregates.csv").exists() or folder == Path(f"{RESULTS}/tables"):
            sets.append(
                (name, str(folder / "aggregates.csv"), str(folder / "timeseries.csv"))
            )
        for source in sorted(folder.glob("*/aggregates.csv")):
            sets.append((name, str(source), str(source.with_name("timeseries.csv"))))
    return sets


PRESET_TABLE_SETS = _preset_table_sets()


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
