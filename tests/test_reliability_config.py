"""Malformed configs are refused before any simulation job starts, by the workflow and by
``claysed simulate``, with one message naming the key and what it allows; and no config is
ever evaluated as code.

Each case of ``CASES`` is a config overlay for the workflow (``--configfile``, layered on
config/config.yaml) and, where the key is a simulation key, the same mistake in a run config
for ``claysed simulate``.  Workflow refusals are checked with dry runs (Snakemake parses the
config and builds the DAG exactly as for a real run; every check sits in common.smk, which
runs before any job), plus one real invocation; all subprocesses of a group run two at a
time in a module fixture, and each case asserts on its own result.

What users see from Snakemake: one line ``WorkflowError in file ".../common.smk", line N:``,
then the claysed message ``config: <key> ... <allowed>``, then the Snakefile lines that led
there (``File ".../common.smk", line M, in <module>``).  That is Snakemake's own report of
an error raised in a Snakefile; the tests require that no ``Traceback`` header and no frame
of claysed's library code (``src/claysed``) appear.
"""

from __future__ import annotations

import ast
import re
import shutil
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

import pytest
import yaml

from test_workflow import ROOT, SNAKEMAKE, copy_workflow

CLAYSED = [sys.executable, "-m", "claysed.cli"]

# a digitised-curve file lacking the required '# method:' header, and one with a word where
# a density belongs (test inputs only; data/experimental/README.md gives the format)
NO_METHOD_CSV = """\
# source: claysed test input, not a publication
# figure: none
aggregate_size_um,aggregate_density_g_cm3,ionic_strength_mol_L,source
2.0,1.4,0.1,test input
"""
NOT_A_NUMBER_CSV = """\
# source: claysed test input, not a publication
# figure: none
# method: typed by tests/test_reliability_config.py
aggregate_size_um,aggregate_density_g_cm3,ionic_strength_mol_L,source
2.0,dense,0.1,test input
"""


@dataclass
class Case:
    """One malformed config: the workflow overlay, and the run config for `claysed simulate`
    (None: not a simulation key).  ``key`` and ``allowed`` must appear in both messages
    (``allowed_simulate`` replaces ``allowed`` where the engine words the range itself)."""

    id: str
    key: str
    allowed: str
    workflow: dict | None = None
    simulate: dict | None = None
    allowed_simulate: str | None = None
    files: dict = field(default_factory=dict)  # path in the workflow copy -> text


def sim(section: str, key: str, value, key_text: str, allowed: str, allowed_simulate=None) -> Case:
    """A mistake in one simulation key: under `simulation:` for the workflow, top level for
    `claysed simulate`."""
    run = {section: {key: value}}
    return Case(f"{section}.{key}={value!r}", key_text, allowed, {"simulation": run}, run, allowed_simulate)


CASES = [
    # ionic strength: negative, zero, not a number
    sim("physics", "ionic_strength", -0.1, "physics.ionic_strength", "(0, 5] mol/L"),
    sim("physics", "ionic_strength", 0, "physics.ionic_strength", "(0, 5] mol/L"),
    sim("physics", "ionic_strength", "salty", "physics.ionic_strength", "(0, 5] mol/L"),
    # potentials and other physics outside a sane range (250 = mV typed for V; 25 = degC for
    # K; 7 mol/L beyond the model): the unit, and the value most likely meant
    sim("physics", "surface_potential", 250, "physics.surface_potential",
        "[-1, 1] V; 250 looks like mV: write 0.25 (V)"),
    sim("physics", "temperature", 25, "physics.temperature",
        "[273.15, 373.15] K; 25 looks like °C: write 298.15 (K)"),
    sim("physics", "ionic_strength", 7, "physics.ionic_strength",
        "(0, 5] mol/L; above 5 mol/L the model is not valid"),
    # unknown keys in a simulation section, and an unknown section
    sim("physics", "ionic_strenght", 0.1, "ionic_strenght", "ionic_strength"),
    Case("simulation.solver", "solver", "physics", {"simulation": {"solver": {"order": 2}}},
         {"solver": {"order": 2}}),
    # wrong types
    sim("particles", "num_particles", 700.5, "particles.num_particles", "a whole number in [1, 1e+07]",
        "[1, 10000000]"),
    sim("numerics", "bonding", "yes", "numerics.bonding", "true or false"),
    Case("physics-not-a-mapping", "physics", "mapping", {"simulation": {"physics": 5}}, {"physics": 5}),
    # geometry: a diameter range that does not fit the box, or is upside down
    Case("diameter-does-not-fit-box", "particles.diameter_max", "does not fit the box (domain.box_width = 1e-06 m",
         {"simulation": {"domain": {"box_width": 1e-6, "box_height": 1e-6}}},
         {"domain": {"box_width": 1e-6, "box_height": 1e-6}}),
    sim("particles", "diameter_min", 2e-6, "particles.diameter_min", "exceeds particles.diameter_max = 1e-06 m"),
    sim("particles", "initial_state_csv", "no_such_initial_state.csv", "particles.initial_state_csv",
        "does not exist"),
    # time steps and tolerances: zero, negative, inconsistent
    sim("numerics", "max_time_step", 0, "numerics.max_time_step", "(0, 1000]"),
    sim("numerics", "stiffness_factor", 0, "numerics.stiffness_factor", "(0, 1]"),
    sim("numerics", "min_time_step", 0.01, "numerics.min_time_step",
        "must be smaller than numerics.max_time_step = 0.01 s"),
    sim("numerics", "duration", 0.05, "numerics.frame_interval", "exceeds numerics.duration = 0.05 s"),
    sim("numerics", "capture_gap", 5e-10, "numerics.capture_gap", "must exceed physics.born_gap = 6e-10 m"),
    # seeds
    Case("seed-negative", "seed", "[0, inf)", {"seeds": [-1]}, {"seed": -1}, ">= 0"),
    Case("seeds-repeated", "seeds", "repeats 1; each value may appear once", {"seeds": [1, 2, 1]}),
    Case("seeds-empty", "seeds", "at least 1 value", {"seeds": []}),
    # unknown keys at the other levels
    Case("unknown-top-level", "simulations", "unknown key(s) at the top level", {"simulations": {}}),
    Case("unknown-analysis-key", "analysis", "gap_treshold; known keys: gap_threshold",
         {"analysis": {"gap_treshold": 1e-9}}),
    Case("unknown-figures-key", "figures.figure5", "colour; known keys: ionic_strength",
         {"figures": {"figure5": {"colour": "red"}}}),
    # sweeps: values out of range, empty, a grid point twice, an unknown mode
    Case("sweep-potential-in-mV", "sweeps.surface_potential.values[0]",
         "[-1, 1] V; 50 looks like mV: write 0.05 (V)",
         {"sweeps": {"surface_potential": {"values": [50, 100]}}}),
    Case("sweep-empty", "sweeps.ionic_strength.values", "at least 1 value",
         {"sweeps": {"ionic_strength": {"values": []}}}),
    Case("grid-point-twice", "sweeps.ionic_strength.values", "the grid point ionic_strength = 0.1 twice",
         {"sweeps": {"ionic_strength": {"values": ["1e-1", 0.01, 0.1]}}}),
    Case("sweep-mode", "sweeps.mode", "is not one of paper, cross", {"sweeps": {"mode": "diagonal"}}),
    # analysis, reproduction and figures
    Case("experimental-directory-missing", "analysis.experimental_directory", "is not a directory",
         {"analysis": {"experimental_directory": "data/no_such_directory"}}),
    Case("experimental-claims-missing", "analysis.experimental_directory", "holds no *_text_claims.csv",
         {"analysis": {"experimental_directory": "empty_experimental"}},
         files={"empty_experimental/README.md": "nothing sourced here\n"}),
    Case("digitised-csv-without-method", "bad_method/curve.csv", "'# method: ...' is missing",
         {"analysis": {"experimental_directory": "bad_method"}},
         files={"bad_method/curve.csv": NO_METHOD_CSV}),
    Case("digitised-csv-not-a-number", "bad_number/curve.csv",
         "line 5, column aggregate_density_g_cm3: not a number: 'dense'",
         {"analysis": {"experimental_directory": "bad_number"}},
         files={"bad_number/curve.csv": NOT_A_NUMBER_CSV}),
    Case("reproduction-tolerance-negative", "reproduction.tolerance", "[0, inf)",
         {"reproduction": {"tolerance": -0.05}}),
    Case("dpi", "figures.dpi", "[10, 2400]", {"figures": {"dpi": 5}}),
    # the force study: potentials in mV where V belongs, gap ranges upside down
    Case("force-grid-potential-in-mV", "force_study.grid.surface_potential[0]", "[-1, 1]",
         {"force_study": {"grid": {"surface_potential": [50, 100]}}}),
    Case("force-described-shape-potential-in-mV", "force_study.figure4.described_shape.surface_potential",
         "[-1, 1]", {"force_study": {"figure4": {"described_shape": {"debye_length": 9e-10,
                                                                     "surface_potential": 40}}}}),
    Case("force-gap-range-upside-down", "force_study.gap_min",
         "must be smaller than force_study.gap_max = 1e-10", {"force_study": {"gap_max": 1e-10}}),
    Case("force-figure4-gap-range-upside-down", "force_study.figure4.gap_min",
         "must be smaller than force_study.figure4.gap_max = 6e-09",
         {"force_study": {"figure4": {"gap_min": 1e-8}}}),
]
CLAIMS = ROOT / "data/experimental/lu2008_text_claims.csv"
SIMULATE_CASES = [c for c in CASES if c.simulate is not None]


def _dry_run(cwd: Path, case: Case) -> tuple[int, str]:
    for name, text in case.files.items():
        path = cwd / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
        if name.startswith("bad_"):  # a valid claims file beside the bad curve
            shutil.copy(CLAIMS, path.parent / CLAIMS.name)
    cfg = cwd / f"overlay_{re.sub(r'[^A-Za-z0-9]+', '_', case.id)}.yaml"
    cfg.write_text(yaml.safe_dump(case.workflow))
    proc = subprocess.run([SNAKEMAKE, "-n", "--configfile", str(cfg)], cwd=cwd, capture_output=True,
                          text=True, timeout=120)
    return proc.returncode, proc.stdout + proc.stderr


def _simulate(tmp: Path, case: Case) -> tuple[int, str, Path]:
    cfg = tmp / f"run_{re.sub(r'[^A-Za-z0-9]+', '_', case.id)}.yaml"
    cfg.write_text(yaml.safe_dump(case.simulate))
    out = cfg.with_suffix(".nc")
    proc = subprocess.run([*CLAYSED, "simulate", str(cfg), "-o", str(out), "--quiet"], cwd=tmp,
                          capture_output=True, text=True, timeout=120)
    return proc.returncode, proc.stderr, out


@pytest.fixture(scope="module")
def workflow_copy(tmp_path_factory) -> Path:
    return copy_workflow(tmp_path_factory.mktemp("wf"))


@pytest.fixture(scope="module")
def dry_runs(workflow_copy):
    with ThreadPoolExecutor(max_workers=2) as pool:
        results = pool.map(lambda case: _dry_run(workflow_copy, case), CASES)
        return dict(zip((c.id for c in CASES), results))


@pytest.fixture(scope="module")
def simulate_runs(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("simulate")
    with ThreadPoolExecutor(max_workers=2) as pool:
        results = pool.map(lambda case: _simulate(tmp, case), SIMULATE_CASES)
        return dict(zip((c.id for c in SIMULATE_CASES), results))


def assert_no_claysed_traceback(text: str) -> None:
    assert "Traceback" not in text, text[-3000:]
    assert not re.search(r'File "[^"]*src/claysed/', text), text[-3000:]


def test_the_suite_holds_enough_distinct_cases():
    assert len(CASES) >= 30 and len(SIMULATE_CASES) >= 15
    assert len({c.id for c in CASES}) == len(CASES)


@pytest.mark.parametrize("case", CASES, ids=[c.id for c in CASES])
def test_workflow_refuses_before_any_job(dry_runs, case):
    status, out = dry_runs[case.id]
    assert status != 0, out[-3000:]
    assert "Job stats" not in out and "rule simulate" not in out, out[-3000:]  # no DAG, no job
    message = re.search(r"^config: .*$", out, re.MULTILINE)
    assert message, out[-3000:]
    assert case.key in message[0] and case.allowed in message[0], message[0]
    assert_no_claysed_traceback(out)


@pytest.mark.parametrize("case", SIMULATE_CASES, ids=[c.id for c in SIMULATE_CASES])
def test_claysed_simulate_refuses_with_one_line(simulate_runs, case):
    status, err, out = simulate_runs[case.id]
    assert status == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("claysed: error: "), err
    allowed = case.allowed_simulate or case.allowed
    assert case.key in lines[0] and allowed in lines[0], lines[0]
    assert_no_claysed_traceback(err)
    assert not out.exists()


def test_real_invocation_starts_no_job(tmp_path):
    """Not a dry run: a malformed digitised curve stops `snakemake --cores 1` before any
    job, so not one simulation (or any other output) is made."""
    cwd = copy_workflow(tmp_path / "wf")
    case = next(c for c in CASES if c.id == "digitised-csv-not-a-number")
    (cwd / "bad_number").mkdir()
    (cwd / "bad_number/curve.csv").write_text(NOT_A_NUMBER_CSV)
    shutil.copy(CLAIMS, cwd / "bad_number" / CLAIMS.name)
    cfg = cwd / "config/bad.yaml"
    cfg.write_text(yaml.safe_dump({**yaml.safe_load((cwd / ".test/config/config.yaml").read_text()), **case.workflow}))
    proc = subprocess.run([SNAKEMAKE, "--cores", "1", "--configfile", str(cfg)], cwd=cwd,
                          capture_output=True, text=True, timeout=120)
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0 and case.allowed in out, out[-3000:]
    assert not (cwd / "results").exists()


def test_simulate_refuses_invalid_yaml_and_overrides_in_one_line(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("physics:\n  ionic_strength: [0.1\n")  # unclosed list
    good = tmp_path / "good.yaml"
    good.write_text("physics: {ionic_strength: 0.1}\n")
    for args, expected in [
        ([str(bad)], "is not valid YAML"),
        ([str(good), "--set", "physics.ionic_strength=[0.1"], "--set physics.ionic_strength: value"),
        ([str(good), "--set", "physics.ionic_strength=-1"], "physics.ionic_strength = -1.0 mol/L is outside the "
                                                             "allowed range (0, 5] mol/L"),
    ]:
        done = subprocess.run([*CLAYSED, "simulate", *args, "-o", str(tmp_path / "o.nc")], capture_output=True,
                              text=True)
        assert done.returncode == 2, done.stderr
        assert done.stderr.strip().count("\n") == 0 and expected in done.stderr, done.stderr
        assert_no_claysed_traceback(done.stderr)


def test_initial_state_potentials_outside_the_range_are_refused(tmp_path):
    from claysed.engine import load_config, simulate
    from claysed.errors import ConfigError

    csv_potentials = tmp_path / "with_potentials.csv"  # 50 V: millivolts typed for volts
    csv_potentials.write_text("x,y,diameter,surface_potential\n5e-6,10e-6,1e-6,0.05\n8e-6,10e-6,1e-6,50\n")

    raw = {"particles": {"num_particles": 2, "initial_state_csv": str(csv_potentials),
                         "diameter_min": 1e-6, "diameter_max": 1e-6},
           "domain": {"box_width": 20e-6, "box_height": 40e-6}}
    with pytest.raises(ConfigError, match=r"surface_potential of particle\(s\) \[1\] is outside the allowed "
                                          r"range \[-1, 1\] V"):
        simulate(load_config(raw), progress=False)


def test_huge_integer_is_refused_not_crashed():
    from claysed.engine import load_config
    from claysed.errors import ConfigError

    with pytest.raises(ConfigError, match=r"physics\.viscosity = inf Pa s is outside the allowed range \[1e-05, 1\] Pa s"):
        load_config({"physics": {"viscosity": 10**400}})
    with pytest.raises(ConfigError, match=r"unknown key\(s\) in physics: 1, x"):
        load_config({"physics": {1: 2, "x": 3}})  # keys of mixed types


# --- safe YAML: nothing in a config is evaluated ---------------------------------------------

PYTHON_TAG = '!!python/object/apply:os.system ["touch PWNED"]'


def test_python_object_tag_is_refused_by_claysed_simulate(tmp_path):
    cfg = tmp_path / "evil.yaml"
    cfg.write_text(f"physics:\n  ionic_strength: {PYTHON_TAG}\n")
    done = subprocess.run([*CLAYSED, "simulate", str(cfg), "-o", str(tmp_path / "o.nc")], cwd=tmp_path,
                          capture_output=True, text=True)
    assert done.returncode == 2
    assert "is not valid YAML" in done.stderr and "python/object/apply:os.system" in done.stderr
    assert done.stderr.strip().count("\n") == 0 and "Traceback" not in done.stderr
    assert not (tmp_path / "PWNED").exists()
    # the same through --set
    done = subprocess.run([*CLAYSED, "simulate", str(tmp_path / "evil.yaml"), "--set",
                           f"physics.surface_potential={PYTHON_TAG}", "-o", str(tmp_path / "o.nc")],
                          cwd=tmp_path, capture_output=True, text=True)
    assert done.returncode == 2 and not (tmp_path / "PWNED").exists()


def test_python_object_tag_is_refused_by_the_workflow(workflow_copy):
    cfg = workflow_copy / "evil.yaml"
    cfg.write_text(f"seeds: {PYTHON_TAG}\n")
    proc = subprocess.run([SNAKEMAKE, "-n", "--configfile", str(cfg)], cwd=workflow_copy, capture_output=True,
                          text=True)
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0 and "Job stats" not in out
    assert "Config file is not valid JSON or YAML" in out  # Snakemake's own (safe) loader refuses it
    assert not (workflow_copy / "PWNED").exists()


def test_yte_template_config_is_refused_by_the_workflow(workflow_copy):
    """Snakemake evaluates a config that opts into YTE templating (``__use_yte__: true``)
    while reading it, before the Snakefile runs; claysed then refuses to plan any job from
    it.  (docs/guarantees.md: the one place where Python in a config can run is Snakemake's
    own opt-in template feature.)"""
    cfg = workflow_copy / "template.yaml"
    cfg.write_text("__use_yte__: true\nseeds:\n  - ?1 + 1\n")
    proc = subprocess.run([SNAKEMAKE, "-n", "--configfile", str(cfg)], cwd=workflow_copy, capture_output=True,
                          text=True)
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0 and "Job stats" not in out
    assert "is a YTE template (__use_yte__); claysed configs are plain YAML data" in out


def _yaml_calls(path: Path):
    """(line, text) of every yaml.load-like call or Loader= keyword in a Python source."""
    tree = ast.parse(path.read_text(), filename=str(path))
    for node in ast.walk(tree):
        if isinstance(node, ast.Call):
            func = node.func
            name = func.attr if isinstance(func, ast.Attribute) else getattr(func, "id", "")
            if name in {"load", "load_all", "full_load", "full_load_all", "unsafe_load", "unsafe_load_all"}:
                owner = func.value.id if isinstance(func, ast.Attribute) and isinstance(func.value, ast.Name) else ""
                if owner == "yaml":
                    yield node.lineno, ast.unparse(node)
            if any(k.arg == "Loader" for k in node.keywords):
                yield node.lineno, ast.unparse(node)


def test_every_yaml_read_uses_the_safe_loader():
    sources = [*ROOT.glob("src/**/*.py"), *ROOT.glob("workflow/**/*.py"), *ROOT.glob("benchmarks/**/*.py"),
               *ROOT.glob("tests/**/*.py")]
    smk = [*ROOT.glob("workflow/**/*.smk"), ROOT / "Snakefile"]
    unsafe = [(str(p.relative_to(ROOT)), *hit) for p in sources for hit in _yaml_calls(p)]
    assert unsafe == []
    for path in smk:  # Snakemake files are not plain Python; a text check suffices there
        text = path.read_text()
        assert not re.search(r"yaml\.(load|full_load|unsafe_load)\(|Loader\s*=", text), path
    reads = sum(p.read_text().count("yaml.safe_load(") for p in [*sources, *smk])
    assert reads >= 5  # the config readers really were scanned
