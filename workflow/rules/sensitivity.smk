# Sensitivity sweeps (docs/analysis.md, "Sensitivity sweeps"): each of
# sweeps.sensitivity.parameters, a <section>.<key> of `simulation`, run at its values at
# one grid point over `seeds`, beside the grid point's own runs (the value in
# `simulation`).  Runs: <RESULTS>/sensitivity/<name>=<value>/<point>/seed=<s>/ (values
# written canonically).  Extra outputs of `all`: SENSITIVITY_OUTPUTS.

SENSITIVITY = SWEEPS["sensitivity"]
SENSITIVITY_POINT = POINT.format(
    ionic_strength=canonical(SENSITIVITY["ionic_strength"]),
    surface_potential=canonical(SENSITIVITY["surface_potential"]),
)
if SENSITIVITY["parameters"] and SENSITIVITY_POINT not in POINT_VALUES:
    refuse(
        f"sweeps.sensitivity: {SENSITIVITY_POINT} is not a grid point of sweeps; "
        f"grid points: {', '.join(POINTS)}"
    )


def _sensitivity_runs():
    """{(name, canonical value, seed): run config}, the baseline {name: value} and the
    rows [name, value, seed, trajectory path] the sensitivity table reads."""
    configs, baseline, rows, seen = {}, {}, [], set()
    for sweep in SENSITIVITY["parameters"]:
        name = sweep["name"]
        section, key = name.split(".", 1)
        where = f"sweeps.sensitivity.parameters ({name})"
        if name in ("physics.ionic_strength", "physics.surface_potential"):
            refuse(f"{where}: {name} is swept by sweeps.{key} already")
        if key not in SIMULATION[section]:
            refuse(f"{where}: simulation.{section} has no key {key!r}")
        if name in seen:
            refuse(f"{where}: the parameter is listed twice")
        seen.add(name)
        default = SIMULATION[section][key]
        values = [canonical(v) for v in sweep["values"]]
        if len(set(values)) != len(values):
            refuse(f"{where}: values {sweep['values']!r} list a value twice")
        if default is not None and not isinstance(default, (bool, str)):
            baseline[name] = float(default)
            if canonical(default) not in values:  # the grid point's own runs
                for seed in SEEDS:
                    run = (
                        f"{RESULTS}/runs/{SENSITIVITY_POINT}/seed={seed}/trajectory.nc"
                    )
                    rows.append([name, float(default), seed, run])
        for value, given in zip(values, sweep["values"]):
            for seed in SEEDS:
                raw = json.loads(json.dumps(SIMULATION))
                raw[section][key] = given
                raw["physics"].update(POINT_VALUES[SENSITIVITY_POINT])
                raw["seed"] = seed
                try:
                    run_config = _sorted_plain(load_config(raw).to_dict())
                except ConfigError as error:
                    refuse(f"{where} = {given!r}: {error}")
                configs[(name, value, seed)] = run_config
                run = (
                    f"{RESULTS}/sensitivity/{name}={value}/{SENSITIVITY_POINT}"
                    f"/seed={seed}/trajectory.nc"
                )
                rows.append([name, float(given), seed, run])
    return configs, baseline, rows


SENSITIVITY_CONFIGS, SENSITIVITY_BASELINE, SENSITIVITY_ROWS = _sensitivity_runs()
SENSITIVITY_OUTPUTS = (
    [f"{RESULTS}/figures/sensitivity.png"] if SENSITIVITY["parameters"] else []
)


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
    threads: 1
    resources:
        mem_mb=1000,
        runtime=60,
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
        report(
            f"{RESULTS}/tables/sensitivity.csv",
            caption="../report/sensitivity_table.rst",
            category="Sensitivity",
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
