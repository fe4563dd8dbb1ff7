# Shared definitions: config validation (defaults filled in from the schema), the grid of
# runs and the input functions.  Nothing here starts a job; every check runs before the DAG
# is built.  Every refusal is one WorkflowError "config: <key> ... <what is allowed>".
import json
from pathlib import Path

import pandas as pd
import yaml
from snakemake.exceptions import WorkflowError
from snakemake.utils import Paramspace, validate

from claysed.analysis.experimental import CLAIMS_SUFFIX, load_experimental
from claysed.engine import load_config
from claysed.engine.run import preflight
from claysed.engine.config import EXPONENT_NUMBER
from claysed.errors import ConfigError, describe_schema_error
from claysed.figures import fig5
from claysed.schema import coerce_to_schema


def refuse(message):
    """Stop before the DAG is built, with one message (no traceback of this file)."""
    raise WorkflowError(f"config: {message}")


# Snakemake reads config files itself; one that opts into YTE templating (a top-level
# `__use_yte__: true`) has had its `?` expressions evaluated as Python by then.  A claysed
# config is plain data: refuse such a file rather than run a study from computed values.
for _file in [*workflow.configfiles, *workflow.config_settings.configfiles]:
    try:
        _plain = yaml.safe_load(Path(_file).read_text())
    except (OSError, yaml.YAMLError):
        continue  # Snakemake has already read (or refused) it
    if isinstance(_plain, dict) and "__use_yte__" in _plain:
        refuse(
            f"{_file} is a YTE template (__use_yte__); claysed configs are plain YAML "
            "data, never evaluated"
        )

# PyYAML follows YAML 1.1, where "1e-3" (no dot) is a string, not a number.  Read every such
# string as the number it spells (the engine's rule, claysed.engine.config.EXPONENT_NUMBER),
# so that 1e-3 and 0.001 mean the same thing everywhere.


def _exponent_strings_to_float(node):
    if isinstance(node, dict):
        return {k: _exponent_strings_to_float(v) for k, v in node.items()}
    if isinstance(node, list):
        return [_exponent_strings_to_float(v) for v in node]
    if isinstance(node, str) and EXPONENT_NUMBER.fullmatch(node):
        return float(node)
    return node


# `--config` values nested in lists or mappings arrive as strings (seeds=[1,2] is
# ["1", "2"]): read each as the type the schema asks for (claysed.schema).
SCHEMA_FILE = "../schemas/config.schema.yaml"
_SCHEMA = yaml.safe_load(Path(workflow.source_path(SCHEMA_FILE)).read_text())
config.update(coerce_to_schema(_exponent_strings_to_float(config), _SCHEMA))
try:
    validate(config, schema=SCHEMA_FILE)
except WorkflowError as error:
    # jsonschema's message names neither the key nor the range; say both on one line,
    # with the unit and the value a slip of unit most likely meant
    if not hasattr(error.__context__, "validator"):
        raise
    refuse(describe_schema_error(error.__context__, _SCHEMA))


def _sorted_plain(node):
    """Nested dict with sorted keys and only built-in types: a repr that does not depend
    on the order of keys in the config file (Snakemake's params trigger compares reprs).
    """
    if isinstance(node, dict):
        return {str(k): _sorted_plain(node[k]) for k in sorted(node)}
    if isinstance(node, (list, tuple)):
        return [_sorted_plain(v) for v in node]
    return node


# Where every output goes: results_dir if given, else results/presets/<preset> for a preset
# (config/presets/*.yaml), else results/.  Presets never overwrite each other or the study.
PRESET = config["preset"]
if config["results_dir"] is not None:
    RESULTS = str(config["results_dir"]).rstrip("/")
elif PRESET is not None:
    RESULTS = f"results/presets/{PRESET}"
else:
    RESULTS = "results"
FORCE_STUDY = _sorted_plain(config["force_study"])
# gap ranges of the force tables: the schema checks each bound, not their order
for _where, _gaps in (
    ("force_study", FORCE_STUDY),
    ("force_study.figure4", FORCE_STUDY["figure4"]),
):
    if not _gaps["gap_min"] < _gaps["gap_max"]:
        refuse(
            f"{_where}.gap_min = {_gaps['gap_min']!r} must be smaller than "
            f"{_where}.gap_max = {_gaps['gap_max']!r}"
        )
SIMULATION = config["simulation"]
SWEEPS = config["sweeps"]
SEEDS = [int(s) for s in config["seeds"]]
SIMULATE_JOB = config["resources"]["simulate"]
ANALYSIS = config["analysis"]
FIGURES = config["figures"]
CONDITIONS = ["ionic_strength", "surface_potential"]


def canonical(value):
    """The path spelling of a number: 12 significant digits, shortest form (0.1, 1, 1e-05).

    A number written 1e-1, 0.1 or 0.10 in the config gives the same path."""
    return format(float(value), ".12g")


def _grid(sweeps):
    """(ionic_strength, surface_potential) pairs of the study, each once, sorted.

    A value given twice in one sweep (also as 0.1 and 1e-1) is refused: it would
    silently run once.  The point the two sweeps of paper mode share is run once."""
    i_sweep, psi_sweep = sweeps["ionic_strength"], sweeps["surface_potential"]
    for name, sweep in (("ionic_strength", i_sweep), ("surface_potential", psi_sweep)):
        seen = set()
        for value in sweep["values"]:
            if canonical(value) in seen:
                refuse(
                    f"sweeps.{name}.values = {sweep['values']!r} lists the grid point "
                    f"{name} = {value!r} twice; each value may appear once"
                )
            seen.add(canonical(value))
    if sweeps["mode"] == "cross":
        pairs = [(i, p) for i in i_sweep["values"] for p in psi_sweep["values"]]
    else:
        pairs = [(i, i_sweep["surface_potential"]) for i in i_sweep["values"]]
        pairs += [(psi_sweep["ionic_strength"], p) for p in psi_sweep["values"]]
    unique = {}
    for i, p in pairs:
        unique.setdefault((canonical(i), canonical(p)), (float(i), float(p)))
    return [unique[k] for k in sorted(unique, key=lambda k: unique[k])]


GRID = pd.DataFrame(
    [{c: canonical(v) for c, v in zip(CONDITIONS, pair)} for pair in _grid(SWEEPS)],
    columns=CONDITIONS,
)
# <RESULTS>/runs/ionic_strength=0.1/surface_potential=0.05/seed=1/...
PARAMSPACE = Paramspace(GRID, param_sep="=")
POINT = PARAMSPACE.wildcard_pattern
POINTS = list(PARAMSPACE.instance_patterns)
# path of a point -> its values as given in the config (floats, not parsed from the path)
POINT_VALUES = {
    path: dict(zip(CONDITIONS, pair)) for path, pair in zip(POINTS, _grid(SWEEPS))
}
RUN = f"{RESULTS}/runs/{POINT}/seed={{seed}}"
RUNS = [f"{RESULTS}/runs/{point}/seed={seed}" for point in POINTS for seed in SEEDS]


wildcard_constraints:
    ionic_strength=r"[0-9.eE+-]+",
    surface_potential=r"[0-9.eE+-]+",
    seed=r"\d+",


def sweep_conditions(sweep):
    """[[ionic_strength, surface_potential], ...] of the runs along one sweep (paper mode)
    or of every run (cross mode): what Figure 6 (sweep "ionic_strength") or Figure 7
    ("surface_potential") shows."""
    if SWEEPS["mode"] == "cross":
        pairs = _grid(SWEEPS)
    else:
        only = {"mode": "paper", sweep: SWEEPS[sweep]}
        other = "surface_potential" if sweep == "ionic_strength" else "ionic_strength"
        only[other] = {"values": [], sweep: SWEEPS[other][sweep]}
        pairs = _grid(only)
    return [[i, p] for i, p in pairs]


def _run_config(point, seed):
    raw = json.loads(json.dumps(SIMULATION))
    raw["physics"].update(POINT_VALUES[point])
    raw["seed"] = int(seed)
    try:
        # the engine's own validation; its dict has every key with the engine's types
        config = load_config(raw)
        if (
            config.physics.brownian
        ):  # the inner gap and the method's limits, before any job
            preflight(config)
        return _sorted_plain(config.to_dict())
    except ConfigError as error:
        refuse(f"simulation (grid point {point}, seed {seed}): {error}")


# Check every run config now, so that a bad value stops the workflow before any job runs.
RUN_CONFIGS = {(p, s): _run_config(p, s) for p in POINTS for s in SEEDS}


def point_of(wildcards):
    """The grid-point part of a run's path, from its wildcards."""
    return POINT.format(**{c: wildcards[c] for c in CONDITIONS})


def run_config(wildcards):
    """params of `simulate`: the complete run config of one grid point and seed."""
    return RUN_CONFIGS[(point_of(wildcards), int(wildcards.seed))]


def _figure5_runs():
    """Figure 5's trajectories; rows and times follow the grid and the run unless
    figures.figure5 sets them (claysed.figures.fig5.default_rows, snapshot_times)."""
    f5 = FIGURES["figure5"]
    seed = SEEDS[0] if f5["seed"] is None else int(f5["seed"])
    if seed not in SEEDS:
        refuse(f"figures.figure5.seed = {seed} is not one of seeds {SEEDS}")
    grid = _grid(SWEEPS)
    if f5["surface_potential"] is None:
        potential, rows = fig5.default_rows(grid)
    else:
        potential = f5["surface_potential"]
        at_potential = [(i, p) for i, p in grid if canonical(p) == canonical(potential)]
        if not at_potential:
            refuse(
                f"figures.figure5.surface_potential = {potential!r} V is run at no grid "
                f"point; grid points: {', '.join(POINTS)}"
            )
        rows = fig5.default_rows(at_potential)[1]
    if f5["ionic_strength"] is not None:
        rows = f5["ionic_strength"]
    runs = []
    for ionic in rows:
        values = {"ionic_strength": canonical(ionic)}
        values["surface_potential"] = canonical(potential)
        point = POINT.format(**values)
        if point not in POINT_VALUES:
            refuse(
                f"figures.figure5 asks for {point}, which is not a grid point "
                f"of sweeps; grid points: {', '.join(POINTS)}"
            )
        runs.append(f"{RESULTS}/runs/{point}/seed={seed}/trajectory.nc")
    return runs


def _figure5_times():
    numerics = RUN_CONFIGS[(POINTS[0], SEEDS[0])]["numerics"]
    try:
        return fig5.snapshot_times(
            FIGURES["figure5"]["times"],
            numerics["duration"],
            numerics["frame_interval"],
        )
    except ConfigError as error:
        refuse(str(error))


FIGURE5_RUNS = _figure5_runs()
FIGURE5_TIMES = _figure5_times()
# The workflow's own directory (Snakefile, workflow/, data/), also when Snakemake runs in
# another working directory or uses this workflow as a module of another one (there
# `workflow.basedir` is the outer workflow's; `current_basedir` is this file's directory).
_RULES_DIR = workflow.current_basedir.get_path_or_uri(secret_free=True)
WORKFLOW_DIR = Path(_RULES_DIR).parent.parent
# A relative experimental_directory is a directory of this workflow (data/experimental ships
# with it), not of the working directory; an absolute one is used as it is.
_EXPERIMENTAL = WORKFLOW_DIR / ANALYSIS["experimental_directory"]
if not _EXPERIMENTAL.is_dir():
    refuse(
        f"analysis.experimental_directory = {ANALYSIS['experimental_directory']!r} "
        f"({str(_EXPERIMENTAL)!r}) is not a directory "
        "(it must hold the sourced values, data/experimental/README.md)"
    )
if not list(_EXPERIMENTAL.glob(f"*{CLAIMS_SUFFIX}")):
    refuse(
        f"analysis.experimental_directory = {str(_EXPERIMENTAL)!r} holds no "
        f"*{CLAIMS_SUFFIX} file: the reproduction table compares the paper's claims from it"
    )
# Validate every sourced file now: a malformed digitised curve must not wait for `combine`
try:
    load_experimental(_EXPERIMENTAL)
except ConfigError as error:
    refuse(f"analysis.experimental_directory: {error}")
EXPERIMENTAL_FILES = sorted(str(p) for p in _EXPERIMENTAL.glob("*.csv"))


def experimental_directory(wildcards, input):
    """The directory of the sourced values, from the rule's inputs where it has any."""
    files = input.experimental
    return str(Path(files[0]).parent) if files else str(_EXPERIMENTAL)


# The reproduction table (workflow/rules/reproduction.smk).
REPRODUCTION = config["reproduction"]
REPRODUCTION_TOLERANCES = {
    k: REPRODUCTION[k]
    for k in (
        "tolerance",
        "partly_tolerance",
        "trend_sigma",
        "min_change",
        "asymptote_share",
    )
}
if REPRODUCTION["tolerance"] > REPRODUCTION["partly_tolerance"]:
    refuse(
        f"reproduction.tolerance = {REPRODUCTION['tolerance']!r} must not exceed "
        f"reproduction.partly_tolerance = {REPRODUCTION['partly_tolerance']!r}"
    )
# maximum densities for the study's smallest aggregate and a larger one
REPRODUCTION_MIN_PARTICLES = sorted(
    {int(ANALYSIS["min_particles"]), int(REPRODUCTION["min_particles_large"])}
)
# every reproduction table made so far (the study's and each preset's), for the combined view
REPRODUCTION_TABLES = sorted(
    {
        *map(str, Path("results/presets").glob("*/tables/reproduction.csv")),
        *map(str, Path("results/tables").glob("reproduction.csv")),
    }
    | ({f"{RESULTS}/tables/reproduction.csv"} if PRESET is not None else set())
)
