# Definitions shared by definitions.smk, sensitivity.smk and presets.smk (issue 17): which
# extra aggregate definitions are drawn, the sensitivity runs and their run configs, and
# the pooled table sets of every preset run so far.  No rules here; every check runs
# before the DAG is built.


# --- aggregate definitions (definitions.smk) ---------------------------------------------
EXTRA_SOURCES = [
    s for s in ANALYSIS["extra_sources"] if s != ANALYSIS["aggregate_source"]
]
DENSITY_FIGURES = ["figure6", "figure7", "max_density"]
# the per-run tables of each extra definition, as the analyse rule writes them
RUN_TABLES = ["aggregates.csv", "timeseries.csv", "aggregates.json"]
TIMESERIES_FIGURES = [f"{RESULTS}/figures/timeseries/{point}.png" for point in POINTS]
DEFINITION_OUTPUTS = [
    f"{RESULTS}/tables/contacts.csv",
    *TIMESERIES_FIGURES,
    *(
        f"{RESULTS}/figures/{source}/{figure}.png"
        for source in EXTRA_SOURCES
        for figure in DENSITY_FIGURES
    ),
]
# the conditions each density figure shows (as in figures.smk)
DENSITY_FIGURE_CONDITIONS = {
    "figure6": sweep_conditions("ionic_strength"),
    "figure7": sweep_conditions("surface_potential"),
    "max_density": [list(pair) for pair in _grid(SWEEPS)],
}


# --- sensitivity sweeps (sensitivity.smk) ------------------------------------------------
SENSITIVITY = SWEEPS["sensitivity"]
SENSITIVITY_POINT = POINT.format(
    ionic_strength=canonical(SENSITIVITY["ionic_strength"]),
    surface_potential=canonical(SENSITIVITY["surface_potential"]),
)
# the grid point's own runs give the point at each parameter's value in `simulation`; at a
# point off the grid that value is run in the sensitivity directory too
SENSITIVITY_ON_GRID = SENSITIVITY_POINT in POINT_VALUES
SENSITIVITY_CONDITIONS = {
    c: float(SENSITIVITY[c]) for c in ("ionic_strength", "surface_potential")
}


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
        given_values = list(sweep["values"])
        values = [canonical(v) for v in given_values]
        if len(set(values)) != len(values):
            refuse(f"{where}: values {sweep['values']!r} list a value twice")
        if default is not None and not isinstance(default, (bool, str)):
            baseline[name] = float(default)
            if canonical(default) in values:
                pass  # run like every listed value
            elif SENSITIVITY_ON_GRID:  # the grid point's own runs
                for seed in SEEDS:
                    run = (
                        f"{RESULTS}/runs/{SENSITIVITY_POINT}/seed={seed}/trajectory.nc"
                    )
                    rows.append([name, float(default), seed, run])
            else:  # run the study's value at the off-grid point too
                given_values.append(default)
                values.append(canonical(default))
        for value, given in zip(values, given_values):
            for seed in SEEDS:
                raw = json.loads(json.dumps(SIMULATION))
                raw[section][key] = given
                raw["physics"].update(SENSITIVITY_CONDITIONS)
                raw["seed"] = seed
                try:
                    run_config = _sorted_plain(load_config(raw).to_dict())
                except ConfigError as error:
                    refuse(f"{where} = {given!r}: {error}")
                configs[(name, value, seed)] = run_config
                folder = f"{RESULTS}/sensitivity/{name}={value}/{SENSITIVITY_POINT}"
                run = f"{folder}/seed={seed}/trajectory.nc"
                rows.append([name, float(given), seed, run])
    return configs, baseline, rows


SENSITIVITY_CONFIGS, SENSITIVITY_BASELINE, SENSITIVITY_ROWS = _sensitivity_runs()
SENSITIVITY_OUTPUTS = (
    [f"{RESULTS}/figures/sensitivity.png"] if SENSITIVITY["parameters"] else []
)


# --- presets side by side (presets.smk) --------------------------------------------------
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
