# Sensitivity sweeps (docs/analysis.md, "Sensitivity sweeps"): each of
# sweeps.sensitivity.parameters, a <section>.<key> of `simulation`, run at its values at
# one grid point over `seeds`, beside the grid point's own runs (the value in
# `simulation`).  Runs: <RESULTS>/sensitivity/<name>=<value>/<point>/seed=<s>/ (values
# written canonically).  Extra outputs of `all`: SENSITIVITY_OUTPUTS.


wildcard_constraints:
    parameter=r"(physics|particles|domain|numerics)\.[a-z_]+",
    value=r"[0-9.eE+-]+",


localrules:
    sensitivity_table,
    sensitivity_figure,


rule simulate_sensitivity:
    output:
        f"{RESULTS}/sensitivity/{{parameter}}={{value}}/{POINT}/seed={{seed}}/trajectory.nc",
    log:
        f"{RESULTS}/logs/simulate/sensitivity/{{parameter}}={{value}}/{POINT}/seed={{seed}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/simulate/sensitivity/{{parameter}}={{value}}/{POINT}/seed={{seed}}.tsv"
    conda:
        "../envs/claysed.yaml"
    # as rule simulate: the config's resources.simulate
    threads: SIMULATE_JOB["threads"]
    resources:
        mem_mb=SIMULATE_JOB["mem_mb"],
        runtime=SIMULATE_JOB["runtime"],
    params:
        run=lambda wildcards: SENSITIVITY_CONFIGS[
            (wildcards.parameter, wildcards.value, int(wildcards.seed))
        ],
    script:
        "../scripts/simulate.py"


rule sensitivity_table:
    input:
        [row[3] for row in SENSITIVITY_ROWS],
    output:
        table=f"{RESULTS}/tables/sensitivity.csv",
        page=report(
            f"{RESULTS}/tables/sensitivity.html",
            caption="../report/sensitivity_table.rst",
            category="Sensitivity",
            labels={"item": "Sensitivity table"},
        ),
    log:
        f"{RESULTS}/logs/sensitivity_table.log",
    conda:
        "../envs/claysed.yaml"
    params:
        rows=[row[:3] for row in SENSITIVITY_ROWS],
        gap_threshold=ANALYSIS["gap_threshold"],
        well_depth_kT=ANALYSIS["well_depth_kT"],
        min_particles=ANALYSIS["min_particles"],
        density_definition=ANALYSIS["density_definition"],
    script:
        "../scripts/sensitivity_table.py"


rule sensitivity_figure:
    input:
        f"{RESULTS}/tables/sensitivity.csv",
    output:
        report(
            f"{RESULTS}/figures/sensitivity.png",
            caption="../report/sensitivity.rst",
            category="Sensitivity",
            labels={"item": "Sensitivity of aggregation to the swept parameters"},
        ),
    log:
        f"{RESULTS}/logs/figures/sensitivity.log",
    conda:
        "../envs/claysed.yaml"
    params:
        baseline=SENSITIVITY_BASELINE,
        dpi=FIGURES["dpi"],
    script:
        "../scripts/sensitivity_figure.py"
