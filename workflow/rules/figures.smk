# Figures 5-7 and the maximum-density figure.  Only plotting parameters reach these rules.


localrules:
    figure5,
    figure6,
    figure7,
    max_density_figure,


rule figure5:
    input:
        FIGURE5_RUNS,
    output:
        report(
            f"{RESULTS}/figures/figure5.png",
            caption="../report/figure5.rst",
            category="Aggregation",
            labels={"item": "Figure 5: snapshots at three ionic strengths"},
        ),
    log:
        f"{RESULTS}/logs/figures/figure5.log",
    benchmark:
        f"{RESULTS}/benchmarks/figure5.tsv"
    conda:
        "../envs/claysed.yaml"
    params:
        times=FIGURE5_TIMES,
        panel_width=FIGURES["figure5"]["panel_width"],
        gap_threshold=ANALYSIS["gap_threshold"],
        min_particles=ANALYSIS["min_particles"],
        dpi=FIGURES["dpi"],
    script:
        "../scripts/figure5.py"


rule figure6:
    input:
        aggregates=f"{RESULTS}/tables/aggregates.csv",
        timeseries=f"{RESULTS}/tables/timeseries.csv",
        contacts=f"{RESULTS}/tables/contacts.csv",
        experimental=EXPERIMENTAL_FILES,
    output:
        report(
            f"{RESULTS}/figures/figure6.png",
            caption="../report/figure6.rst",
            category="Aggregation",
            labels={"item": "Figure 6: density against size, by ionic strength"},
        ),
    log:
        f"{RESULTS}/logs/figures/figure6.log",
    benchmark:
        f"{RESULTS}/benchmarks/figure6.tsv"
    conda:
        "../envs/claysed.yaml"
    params:
        figure="figure6",
        conditions=sweep_conditions("ionic_strength"),
        frame=ANALYSIS["frame"],
        experimental_directory=experimental_directory,
        experimental_overlay=FIGURES["experimental_overlay"],
        dpi=FIGURES["dpi"],
    script:
        "../scripts/density_figure.py"


rule figure7:
    input:
        aggregates=f"{RESULTS}/tables/aggregates.csv",
        timeseries=f"{RESULTS}/tables/timeseries.csv",
        contacts=f"{RESULTS}/tables/contacts.csv",
        experimental=EXPERIMENTAL_FILES,
    output:
        report(
            f"{RESULTS}/figures/figure7.png",
            caption="../report/figure7.rst",
            category="Aggregation",
            labels={"item": "Figure 7: density against size, by surface potential"},
        ),
    log:
        f"{RESULTS}/logs/figures/figure7.log",
    benchmark:
        f"{RESULTS}/benchmarks/figure7.tsv"
    conda:
        "../envs/claysed.yaml"
    params:
        figure="figure7",
        conditions=sweep_conditions("surface_potential"),
        frame=ANALYSIS["frame"],
        experimental_directory=experimental_directory,
        experimental_overlay=FIGURES["experimental_overlay"],
        dpi=FIGURES["dpi"],
    script:
        "../scripts/density_figure.py"


rule max_density_figure:
    input:
        aggregates=f"{RESULTS}/tables/aggregates.csv",
        timeseries=f"{RESULTS}/tables/timeseries.csv",
        contacts=f"{RESULTS}/tables/contacts.csv",
        experimental=EXPERIMENTAL_FILES,
    output:
        report(
            f"{RESULTS}/figures/max_density.png",
            caption="../report/max_density.rst",
            category="Aggregation",
            labels={"item": "Maximum aggregate density per condition"},
        ),
    log:
        f"{RESULTS}/logs/figures/max_density.log",
    benchmark:
        f"{RESULTS}/benchmarks/max_density.tsv"
    conda:
        "../envs/claysed.yaml"
    params:
        figure="max_density",
        conditions=[list(pair) for pair in _grid(SWEEPS)],
        experimental_directory=experimental_directory,
        experimental_overlay=FIGURES["experimental_overlay"],
        dpi=FIGURES["dpi"],
    script:
        "../scripts/density_figure.py"
