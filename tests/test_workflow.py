"""The Snakemake study: validation, job counts, an end-to-end run of the tiny config, which
jobs a config change reruns, checkpoint resume, the report, lint and formatting.

Every run happens in a temporary directory, so the checkout's own results/ is never read or
written: a copy of the workflow (Snakefile, workflow/, config/, data/, .test/), or, for the
tiny study, a working directory holding only its config (the checkout's Snakefile runs
there, as from any other directory).  One test uses the workflow as a Snakemake module.
"""

from __future__ import annotations

import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent
SNAKEMAKE = str(BIN / "snakemake")
WORKFLOW_FILES = ("Snakefile", "workflow", "config", "data", ".test")
RUN = "results/runs/ionic_strength={}/surface_potential={}/seed={}"


def copy_workflow(dest: Path) -> Path:
    dest.mkdir(parents=True, exist_ok=True)
    for name in WORKFLOW_FILES:
        src = ROOT / name
        if src.is_dir():
            shutil.copytree(src, dest / name, ignore=shutil.ignore_patterns("__pycache__"))
        else:
            shutil.copy2(src, dest / name)
    return dest


def snakemake(cwd: Path, *args: str, check: bool = True, timeout: float = 300) -> str:
    """Run Snakemake in ``cwd``; a directory without a Snakefile runs the checkout's."""
    if not (cwd / "Snakefile").is_file():
        args = ("--snakefile", str(ROOT / "Snakefile"), *args)
    proc = subprocess.run([SNAKEMAKE, *args], cwd=cwd, capture_output=True, text=True,
                          timeout=timeout)
    out = proc.stdout + proc.stderr
    if check and proc.returncode != 0:
        raise AssertionError(f"snakemake {' '.join(args)} failed ({proc.returncode}):\n{out[-6000:]}")
    return out


def planned_jobs(cwd: Path, *args: str) -> dict[str, int]:
    """Job counts per rule of a dry run (Snakemake's "Job stats" table); {} if none."""
    out = snakemake(cwd, "-n", "--quiet", "rules", *args)
    if "Nothing to be done" in out:
        return {}
    table = out.split("Job stats:")[1]
    counts = {}
    for line in table.splitlines()[3:]:
        m = re.fullmatch(r"\s*(\w+)\s+(\d+)\s*", line)
        if not m:
            break
        counts[m[1]] = int(m[2])
    assert counts.pop("total") == sum(counts.values())
    return counts


def write_config(path: Path, base: Path, **changes) -> Path:
    """``base`` with ``changes`` applied (keys "a.b.c" address nested values)."""
    data = yaml.safe_load(base.read_text())
    for key, value in changes.items():
        *parents, last = key.split(".")
        node = data
        for p in parents:
            node = node.setdefault(p, {})
        node[last] = value
    path.write_text(yaml.safe_dump(data))
    return path


FORCE_JOBS = {"force_figure4_table": 1, "force_study_tables": 1, "force_born_check": 1,
              "figure4_paper": 1, "figure4_study": 1}
STUDY_SINGLETONS = {"combine": 1, "figure5": 1, "figure6": 1, "figure7": 1,
                    "max_density_figure": 1, "reproduction": 1, "all": 1,
                    "combine_contacts": 1, "combine_source": 1, "density_figure_source": 3,
                    "sensitivity_table": 1, "sensitivity_figure": 1,
                    # the stability map and CCC (issue 16), from the simulation's force laws
                    "stability": 1}


@pytest.fixture(scope="module")
def fresh(tmp_path_factory) -> Path:
    """A copy of the workflow without results (for dry runs)."""
    return copy_workflow(tmp_path_factory.mktemp("fresh"))


# --- the default config --------------------------------------------------------------


def test_default_dry_run_job_counts(fresh):
    # paper mode: 4 ionic strengths at 50 mV + 5 potentials at 1 M, sharing (1 M, 50 mV):
    # 8 grid points x 3 seeds
    # and one movie per grid point; per run one job for its contacts and well-rule tables,
    # and the sensitivity sweep: 2 area fractions x 3 seeds at (1 M, 50 mV)
    # and one time-series figure per grid point
    assert planned_jobs(fresh) == {"simulate": 24, "analyse": 24, "movie": 8, "analyse_definitions": 24,
                                   "simulate_sensitivity": 6, "timeseries_figure": 8, **STUDY_SINGLETONS,
                                   **FORCE_JOBS}


def test_sensitivity_paths_and_refusals(fresh, tmp_path):
    cfg = tmp_path / "sens.yaml"
    cfg.write_text("sweeps:\n  sensitivity:\n    parameters:\n"
                   "      - {name: domain.area_fraction, values: [5e-2, 0.20]}\n"
                   "      - {name: physics.hamaker_constant, values: [2.2e-20]}\n")
    out = snakemake(fresh, "-n", "--configfile", str(cfg))
    runs = set(re.findall(r"results/sensitivity/[^\s,]+/trajectory\.nc", out))
    point = "ionic_strength=1/surface_potential=0.05"
    assert runs == {f"results/sensitivity/{n}={v}/{point}/seed={s}/trajectory.nc"
                    for n, v in (("domain.area_fraction", "0.05"), ("domain.area_fraction", "0.2"),
                                 ("physics.hamaker_constant", "2.2e-20")) for s in (1, 2, 3)}
    assert planned_jobs(fresh, "--configfile", str(cfg))["simulate_sensitivity"] == 9
    # a sensitivity point off the grid is not refused: the study's value is run there too
    moved = tmp_path / "moved.yaml"
    moved.write_text("sweeps:\n  sensitivity: {ionic_strength: 0.3}\n")
    out = snakemake(fresh, "-n", "--configfile", str(moved))
    runs = set(re.findall(r"results/sensitivity/[^\s,]+/trajectory\.nc", out))
    assert {r.split("/")[2] for r in runs} == {f"domain.area_fraction={v}" for v in ("0.05", "0.2", "0.1")}
    assert all("ionic_strength=0.3/surface_potential=0.05" in r for r in runs)
    off = tmp_path / "off.yaml"
    off.write_text("sweeps: {sensitivity: {parameters: []}}\n")
    jobs = planned_jobs(fresh, "--configfile", str(off))
    assert not {"simulate_sensitivity", "sensitivity_table", "sensitivity_figure"} & set(jobs)
    for text, message in (
            ("[{name: physics.ionic_strength, values: [0.1]}]", "swept by sweeps"),
            ("[{name: domain.no_such_key, values: [1.0]}]", "no key 'no_such_key'"),
            ("[{name: domain.area_fraction, values: [2.0]}]", "area_fraction")):
        bad = tmp_path / "bad.yaml"
        bad.write_text(f"sweeps: {{sensitivity: {{parameters: {text}}}}}\n")
        out = snakemake(fresh, "-n", "--configfile", str(bad), check=False)
        assert message in out and "config:" in out, out[-2000:]


def test_cross_mode_dry_run_job_counts(fresh, tmp_path):
    cfg = tmp_path / "cross.yaml"
    cfg.write_text("sweeps: {mode: cross}\nseeds: [1, 2]\n")  # the rest from the schema
    counts = planned_jobs(fresh, "--configfile", str(cfg))
    assert counts["simulate"] == counts["analyse"] == 4 * 5 * 2


def test_config_route_accepts_whole_numbers(fresh):
    # `--config` hands nested values over as strings ("1"); they are read as the schema types
    counts = planned_jobs(fresh, "--config", "seeds=[1,2]", 'figures={"dpi": 100}',
                          'simulation={"numerics": {"duration": 2}}')
    assert counts["simulate"] == 8 * 2


@pytest.mark.parametrize("setting, message", [
    ('sweeps={"surface_potential": {"values": [50]}}',
     "sweeps.surface_potential.values[0] = 50 V is outside the allowed range [-1, 1] V; "
     "50 looks like mV: write 0.05 (V)"),
    ('sweeps={"ionic_strength": {"values": [10]}}', "10 looks like mM: write 0.01 (mol/L)"),
    ('simulation={"physics": {"ionic_strength": 6}}', "above 5 mol/L the model is not valid"),
])
def test_config_route_range_messages_say_units(fresh, setting, message):
    out = snakemake(fresh, "-n", "--config", setting, check=False)
    assert "Job stats" not in out and message in out, out[-3000:]


def test_number_spelling_does_not_rename_paths(fresh, tmp_path):
    cfg = tmp_path / "spelled.yaml"
    cfg.write_text(
        "sweeps:\n"
        "  ionic_strength: {values: [1e-3, 0.010, 1.0e-1, 1], surface_potential: 5e-2}\n"
        "  surface_potential: {values: [0.05, 1e-1, 0.150, 2e-1, 0.25], ionic_strength: 1.0}\n"
    )
    out = snakemake(fresh, "-n", "--configfile", str(cfg))
    runs = set(re.findall(r"results/runs/[^\s,]+/trajectory\.nc", out))
    expected = {f"{RUN.format(i, '0.05', s)}/trajectory.nc"
                for i in ("0.001", "0.01", "0.1", "1") for s in (1, 2, 3)}
    expected |= {f"{RUN.format('1', p, s)}/trajectory.nc"
                 for p in ("0.1", "0.15", "0.2", "0.25") for s in (1, 2, 3)}
    assert runs == expected


@pytest.mark.parametrize("change, message", [
    ({"simulation.numerics.duration": -1.0}, "duration"),
    ({"simulation.physics.born_stiffness": "stiff"}, "born_stiffness"),
    ({"sweeps.mode": "diagonal"}, "mode"),
    ({"simulation.particles.diameter_min": 2e-6}, "diameter_min"),  # engine's own check
    ({"figures.figure5.ionic_strength": [0.5]}, "figure5"),
    # a 2 s run cannot show 3.5 s or 7 s
    ({"simulation.numerics.duration": 2.0, "figures.figure5.times": [0.0, 1.0, 3.5, 7.0]},
     "figures.figure5.times = [0.0, 1.0, 3.5, 7.0]: 3.5 s is beyond the run"),
])
def test_bad_config_stops_before_any_job(fresh, tmp_path, change, message):
    cfg = write_config(tmp_path / "bad.yaml", fresh / "config/config.yaml", **change)
    out = snakemake(fresh, "-n", "--configfile", str(cfg), check=False)
    assert "Job stats" not in out and message in out, out[-3000:]


def test_figure5_follows_the_sweep(fresh, tmp_path):
    cfg = write_config(tmp_path / "sweep.yaml", fresh / "config/config.yaml",
                       **{"sweeps.ionic_strength.values": [0.01, 0.1, 0.3],
                          "sweeps.ionic_strength.surface_potential": 0.12,
                          "simulation.numerics.duration": 2.0})
    out = snakemake(fresh, "-n", "figure5", "--configfile", str(cfg))
    rows = re.search(r"rule figure5:\n\s+input: (.+)", out)[1].split(", ")
    assert sorted(rows) == [f"{RUN.format(i, '0.12', 1)}/trajectory.nc" for i in ("0.01", "0.1", "0.3")]


def test_schema_defaults_are_the_engine_defaults():
    from claysed.engine import RunConfig

    schema = yaml.safe_load((ROOT / "workflow/schemas/config.schema.yaml").read_text())
    sections = schema["properties"]["simulation"]["properties"]
    engine = RunConfig().to_dict()
    config = yaml.safe_load((ROOT / "config/config.yaml").read_text())["simulation"]
    for section, keys in sections.items():
        defaults = {k: v["default"] for k, v in keys["properties"].items()}
        assert defaults == engine[section], section
        assert config[section] == engine[section], section
        for key, prop in keys["properties"].items():  # units of every number, in the schema
            kinds = prop["type"] if isinstance(prop["type"], list) else [prop["type"]]
            if {"number", "integer"} & set(kinds):
                assert re.search(r"\[.+\]", prop["description"]), f"{section}.{key}"


def test_every_report_item_has_a_label():
    for rules in (ROOT / "workflow/rules").glob("*.smk"):
        text = rules.read_text()
        assert text.count("report(") == len(re.findall(r'labels=\{"item": "[^"]+"\}', text)), rules.name


def test_lint_is_clean():
    out = snakemake(ROOT, "--lint")
    assert "Congratulations, your workflow is in a good condition!" in out, out[-4000:]


def test_snakefmt_check_is_clean():
    proc = subprocess.run([str(BIN / "snakefmt"), "--check", "Snakefile", "workflow"],
                          cwd=ROOT, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout + proc.stderr


# --- the tiny study, end to end ---------------------------------------------------------

TINY = ".test/config/config.yaml"  # the catalog-style test config
TINY_RUNS = [RUN.format("0.001", "0.05", 1), RUN.format("1", "0.05", 1)]


def tiny_directory(dest: Path) -> Path:
    """A working directory holding only config/config.yaml, the tiny study's (.test/)."""
    (dest / "config").mkdir(parents=True)
    shutil.copy(ROOT / TINY, dest / "config/config.yaml")
    return dest


@pytest.fixture(scope="module")
def tiny(tmp_path_factory) -> Path:
    """The tiny study run to the end, report included, in a directory other than the
    workflow's: its sourced data, templates and scripts are found from the workflow."""
    cwd = tiny_directory(tmp_path_factory.mktemp("tiny"))
    snakemake(cwd, "--cores", "2")
    snakemake(cwd, "--cores", "1", "--report", "results/report.html")
    assert not (cwd / "workflow").exists() and not (cwd / "data").exists()
    return cwd


@pytest.mark.slow
def test_tiny_study_outputs(tiny):
    import pandas as pd
    import xarray as xr

    for run in TINY_RUNS:
        with xr.open_dataset(tiny / run / "trajectory.nc", decode_times=False) as ds:
            assert ds.sizes["particle"] == 40 and ds.sizes["time"] == 4
            assert float(ds["time"][-1]) == pytest.approx(0.3)
            assert ds.attrs["counter.steps"] > 0
        assert not list((tiny / run).glob("*.checkpoint-*.npz"))  # removed on completion
        assert (tiny / run.replace("runs", "benchmarks/simulate")).with_suffix(".tsv").is_file()
    tables = tiny / "results/tables"
    timeseries = pd.read_csv(tables / "timeseries.csv")
    assert len(timeseries) == 2 * 4
    assert set(timeseries["run"]) == {r.removeprefix("results/runs/") for r in TINY_RUNS}
    assert {"num_aggregates", "fraction_aggregated"} <= set(timeseries.columns)
    aggregates = pd.read_csv(tables / "aggregates.csv")
    assert {"aggregate_size", "aggregate_density", "ionic_strength"} <= set(aggregates.columns)
    max_density = pd.read_csv(tables / "max_density.csv")
    assert len(max_density) == 2 and "max_aggregate_density" in max_density
    comparison = pd.read_csv(tables / "comparison.csv")
    assert {"ours", "sourced_low", "relative_difference", "reference"} <= set(comparison.columns)
    for name in ("summary", "aggregates_final"):
        assert "ionic_strength" in pd.read_csv(tables / f"{name}.csv").columns
    for name in ("figure4_paper", "figure4_study_curves", "figure5", "figure6", "figure7",
                 "max_density", "energy/figure6", "energy/figure7", "energy/max_density",
                 "sensitivity", "timeseries/ionic_strength=1/surface_potential=0.05",
                 "timeseries/ionic_strength=0.001/surface_potential=0.05"):
        png = tiny / f"results/figures/{name}.png"
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", name
    for run in TINY_RUNS:  # one movie per condition, of seed 1: an MP4 container
        point = run.removeprefix("results/runs/").removesuffix("/seed=1")
        assert (tiny / f"results/movies/{point}/movie.mp4").read_bytes()[4:8] == b"ftyp"
    # the well rule's tables name their definition; contacts of every frame of every run
    energy = pd.read_csv(tables / "energy/timeseries.csv")
    assert set(energy["aggregate_definition"]) == {"well rule: U < −10 kT"}
    assert set(timeseries["aggregate_definition"]) == {"gap rule: gap < 10 Å"}
    contacts = pd.read_csv(tables / "contacts.csv")
    assert len(contacts) == 2 * 4
    assert {"primary_contacts", "secondary_contacts", "fraction_aggregated_energy",
            "fraction_aggregated_engine", "mean_height"} <= set(contacts.columns)
    # the sensitivity table: the study's area fraction (from the grid run) and 0.2
    sens = pd.read_csv(tables / "sensitivity.csv")
    assert sorted(set(sens["value"])) == [0.1, 0.2]
    assert set(sens["aggregate_source"]) == {"gap", "energy", "engine"}
    assert (tiny / "results/sensitivity/domain.area_fraction=0.2/ionic_strength=1/"
            "surface_potential=0.05/seed=1/trajectory.nc").is_file()


@pytest.mark.slow
def test_tiny_study_report(tiny):
    html = (tiny / "results/report.html").read_text(errors="replace")
    for name in ("figure5.png", "figure6.png", "figure7.png", "max_density.png",
                 "figure4_paper.png", "comparison.html", "summary.html", "max_density.html",
                 "timeseries.html", "aggregates_final.html", "critical_potentials.html",
                 "reproduction_table.html", "movie.mp4", "contacts.html", "sensitivity.png",
                 "sensitivity.html"):
        assert name in html, name
    # every item is listed by its label, and the introduction names the grid run
    for label in ("Figure 5: snapshots at three ionic strengths", "Summary per condition",
                  "Reproduction table", "Critical surface potentials"):
        assert label in html, label
    assert "the paper's two sweeps: ionic strengths 0.001, 1.0 mol/L" in html


CHROMIUM_FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                  "--disable-background-networking", "--disable-component-update", "--disable-sync"]


def chromium() -> str:
    """Debian's chromium, which `bash .ci/run` installs when missing; skip, saying why, only
    on a machine without it."""
    path = shutil.which("chromium")
    if path is None:
        pytest.skip("no chromium here: the report browser test needs Debian's chromium "
                    "(apt-get install chromium; bash .ci/run installs it when it can)")
    return path


@pytest.mark.slow
def test_report_renders_in_a_real_browser(tiny, tmp_path):
    """The report in headless Chromium: no JavaScript error, every figure and table of the
    study listed by its label and displayed, every movie listed by its label with its MP4
    embedded (the report offers a video as a download, so it is not clicked), the
    reproduction table and a table opening in place (no download)."""
    from playwright.sync_api import sync_playwright

    report = tiny / "results/report.html"
    # every report item: figures (the other definitions' and the time series too), table
    # pages and movies
    produced = {str(p.relative_to(tiny)) for pattern in ("figures/**/*.png", "tables/*.html",
                                                          "forces/*.html", "movies/**/*.mp4")
                for p in (tiny / "results").glob(pattern)}
    problems, downloads = [], []
    with sync_playwright() as pw:
        context = pw.chromium.launch_persistent_context(
            str(tmp_path / "profile"), executable_path=chromium(), headless=True, args=CHROMIUM_FLAGS)
        try:
            page = context.new_page()
            page.on("pageerror", lambda error: problems.append(f"page error: {error}"))
            page.on("console", lambda m: problems.append(f"console: {m.text}") if m.type == "error" else None)
            page.on("download", lambda d: downloads.append(d.suggested_filename))
            page.goto(report.as_uri())
            assert set(page.evaluate("Object.keys(results)")) == produced
            # label -> what it is: a figure (PNG), a discussion page or a table page
            kinds = {label: "figure" if mime.startswith("image/") else
                     "movie" if mime.startswith("video/") else
                     "page" if "discussion" in label else "table"
                     for label, mime in page.evaluate(
                         "Object.values(results).map(r => [r.labels.item, r.mime_type])")}
            assert len(kinds) == len(produced)  # one label per item, none repeated
            shown = {"figure": 0, "table": 0, "page": 0, "movie": 0}
            for category in ("Force laws", "Aggregation", "Aggregation, other definitions",
                             "Time series", "Sensitivity", "Movies", "Reproduction", "Tables"):
                page.goto(report.as_uri())  # back to the list of categories
                page.get_by_text(category, exact=True).first.click()
                rows = page.locator("tr:has(a[iconname=eye])")
                rows.first.wait_for()
                for k in range(rows.count()):
                    item = rows.nth(k).locator("td").all_inner_texts()[0]
                    assert not item.endswith((".png", ".html", ".mp4")), (category, item)  # a label
                    kind = kinds[item]
                    eye = rows.nth(k).locator("a[iconname=eye]")
                    if kind == "movie":  # Snakemake's report offers a video as a download
                        assert eye.get_attribute("href").startswith("data:video/mp4;"), item
                        assert eye.get_attribute("download") == "movie.mp4", item
                        shown[kind] += 1
                        continue
                    eye.click()
                    if kind == "figure":
                        image = page.locator("#app img").first
                        image.wait_for()
                        assert image.evaluate("i => i.complete && i.naturalWidth > 0"), item
                    else:
                        frame = page.frame_locator("iframe").first
                        if kind == "table":
                            frame.locator("table tbody tr").first.wait_for()
                            assert frame.locator("th").count() > 0, item
                        else:
                            frame.locator("h1, h2, p").first.wait_for()
                    if item == "Reproduction table":
                        assert "verdict" in frame.locator("th").all_inner_texts()
                    shown[kind] += 1
            assert shown["figure"] == len([p for p in produced if p.endswith(".png")])
            assert shown["table"] + shown["page"] == len([p for p in produced if p.endswith(".html")])
            assert shown["movie"] == len([p for p in produced if p.endswith(".mp4")])
            # a table opens in place: the summary's columns inside the report, no download
            page.goto(report.as_uri())
            page.get_by_text("Tables", exact=True).first.click()
            page.locator("tr", has_text="Summary per condition").locator("a[iconname=eye]").click()
            frame = page.frame_locator("iframe").first
            frame.locator("th", has_text="ionic_strength").first.wait_for()
            assert page.url.startswith(report.as_uri())
        finally:
            context.close()
    assert not problems, problems
    assert not downloads, downloads


def test_table_page_shows_the_table_and_links_the_csv():
    import base64

    import pandas as pd

    from claysed.analysis.io import table_page

    table = pd.DataFrame({"ionic_strength": [0.001, 1.0], "note": ["a < b", "c"]})
    page = table_page(table, "Summary & more", "summary.csv")
    assert "<title>Summary &amp; more</title>" in page and "a &lt; b" in page
    link = re.search(r'href="data:text/csv;base64,([^"]+)"', page)[1]
    assert base64.b64decode(link).decode() == table.to_csv(index=False)


@pytest.mark.slow
def test_presets_figure_takes_whatever_has_been_run(tiny, tmp_path):
    # only the study has been run here: one row per definition (gap rule, well rule)
    # the target before --configfile, which takes several values
    snakemake(tiny, "--cores", "1", "results/reproduction/presets_figures.png",
              "--configfile", "config/config.yaml")  # the tiny directory's own: TINY's copy
    png = tiny / "results/reproduction/presets_figures.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    log = (tiny / "results/logs/presets_figure.log").read_text()
    assert "study, study" in log
    # a preset's tables, once they exist, join the figure without any change to the rules
    other = tiny / "results/presets/brownian/tables"
    other.mkdir(parents=True)
    for name in ("aggregates.csv", "timeseries.csv"):
        shutil.copy(tiny / "results/tables" / name, other / name)
    out = snakemake(tiny, "-n", "results/reproduction/presets_figures.png",
                    "--configfile", "config/config.yaml")
    assert "results/presets/brownian/tables/aggregates.csv" in out
    shutil.rmtree(tiny / "results/presets")


@pytest.mark.slow
def test_tiny_study_is_complete(tiny):
    assert planned_jobs(tiny) == {}


FIGURE_JOBS = {"figure4_paper": 1, "figure4_study": 1, "figure5": 1, "figure6": 1,
               "figure7": 1, "max_density_figure": 1,
               # the well rule's Figures 6, 7, max density; a time series per grid point
               "density_figure_source": 3, "timeseries_figure": 2, "sensitivity_figure": 1,
               # the stability rule draws its two figures beside its tables
               "stability": 1}


@pytest.mark.slow
@pytest.mark.parametrize("change, reruns", [
    ({"figures.dpi": 90}, FIGURE_JOBS),  # every PNG, the Figure 4 ones included
    ({"figures.figure5.times": [0.0, 0.3]}, {"figure5": 1}),
    ({"figures.experimental_overlay": False},
     {"figure6": 1, "figure7": 1, "max_density_figure": 1, "density_figure_source": 3}),
])
def test_plot_parameter_reruns_only_figures(tiny, change, reruns):
    cfg = write_config(tiny / "config/changed.yaml", tiny / "config/config.yaml", **change)
    jobs = planned_jobs(tiny, "--configfile", str(cfg))
    assert jobs == {**reruns, "all": 1}, change


@pytest.mark.slow
@pytest.mark.parametrize("change, reruns", [
    ({"force_study.figure4.described_shape": {"debye_length": 1.0e-9, "surface_potential": 0.04}},
     {"force_figure4_table", "figure4_paper"}),
    ({"force_study.grid.critical_ionic_strength": [0.01, 0.1]},
     {"force_study_tables", "figure4_study"}),
    ({"force_study.born_check.born_stiffness": [50.0]}, {"force_born_check"}),
    ({"force_study.van_der_waals_model": "paper_eq2"},
     {"force_figure4_table", "figure4_paper", "force_study_tables", "figure4_study"}),
    ({"force_study.born_gap": 5.0e-10}, set(FORCE_JOBS)),  # read by every force table
])
def test_force_study_change_reruns_only_its_jobs(tiny, change, reruns):
    """Each force rule takes only the part of force_study it reads."""
    cfg = write_config(tiny / "config/changed.yaml", tiny / "config/config.yaml", **change)
    assert planned_jobs(tiny, "--configfile", str(cfg)) == dict.fromkeys(reruns | {"all"}, 1)


@pytest.mark.slow
def test_sweep_change_reruns_only_its_simulations(tiny):
    # the potential sweep's fixed ionic strength: its one point moves from (1 M, 50 mV) to
    # (0.1 M, 50 mV); the ionic-strength sweep still holds (1 M, 50 mV), so exactly one
    # new simulation, its analysis and everything pooled downstream; Figure 5 follows the
    # grid, whose 50 mV row set grows from 0.001, 1 M to 0.001, 0.1, 1 M
    cfg = write_config(tiny / "config/changed.yaml", tiny / "config/config.yaml",
                       **{"sweeps.surface_potential.ionic_strength": 0.1})
    out = snakemake(tiny, "-n", "--configfile", str(cfg))
    assert planned_jobs(tiny, "--configfile", str(cfg)) == {
        "simulate": 1, "analyse": 1, "movie": 1, "combine": 1, "figure5": 1, "figure6": 1, "figure7": 1,
        "max_density_figure": 1, "reproduction": 1, "all": 1,
        # its contacts and well-rule tables, and what pools them
        "analyse_definitions": 1, "combine_contacts": 1, "combine_source": 1,
        "density_figure_source": 3,
        # the pooled contacts change: the time series of all three grid points
        "timeseries_figure": 3}
    assert f"{RUN.format('0.1', '0.05', 1)}/trajectory.nc" in out


@pytest.mark.slow
def test_physical_parameter_reruns_every_simulation(tiny):
    cfg = write_config(tiny / "config/changed.yaml", tiny / "config/config.yaml",
                       **{"simulation.physics.hamaker_constant": 2.2e-20})
    jobs = planned_jobs(tiny, "--configfile", str(cfg))
    assert jobs["simulate"] == jobs["analyse"] == 2
    assert not set(jobs) & set(FORCE_JOBS)  # the force study has its own parameters
    assert jobs["stability"] == 1  # the stability map follows the simulation's force laws


@pytest.mark.slow
def test_analysis_parameter_reruns_analysis_not_simulation(tiny):
    cfg = write_config(tiny / "config/changed.yaml", tiny / "config/config.yaml",
                       **{"analysis.gap_threshold": 2e-9})
    jobs = planned_jobs(tiny, "--configfile", str(cfg))
    assert jobs["analyse"] == 2 and "simulate" not in jobs


# --- the workflow as a module of another one ----------------------------------------------

MODULE_SNAKEFILE = """\
configfile: "config/config.yaml"


module claysed:
    snakefile:
        {snakefile!r}
    config:
        config


use rule * from claysed as claysed_*
"""


@pytest.mark.slow
def test_workflow_runs_as_a_module_from_another_directory(tmp_path):
    """A user's own workflow in another directory that imports this one as a module (what
    snakedeploy writes): the whole tiny study and its report, outputs in the user's directory."""
    cwd = tiny_directory(tmp_path / "user")
    (cwd / "Snakefile").write_text(MODULE_SNAKEFILE.format(snakefile=str(ROOT / "Snakefile")))
    counts = planned_jobs(cwd)
    assert counts["claysed_simulate"] == 2 and counts["claysed_all"] == 1
    snakemake(cwd, "--cores", "2")
    snakemake(cwd, "--cores", "1", "--report", "results/report.html")
    for name in ("figures/figure5.png", "tables/reproduction_table.html", "forces/study_barriers.html"):
        assert (cwd / "results" / name).is_file(), name
    html = (cwd / "results/report.html").read_text(errors="replace")
    assert "Reproduction table" in html and "the paper's two sweeps" in html


# --- a killed simulation resumes from its checkpoint ------------------------------------


@pytest.mark.slow
def test_killed_simulation_resumes(tmp_path):
    cwd = copy_workflow(tmp_path / "wf")
    cfg = write_config(cwd / "config/resume.yaml", cwd / TINY, **{
        "simulation.particles.num_particles": 700,
        "simulation.numerics.duration": 2.0,
        "simulation.numerics.checkpoint_interval": 0.2,
        "sweeps.ionic_strength.values": [0.001],
        "sweeps.surface_potential.values": [0.05],
        "sweeps.surface_potential.ionic_strength": 0.001,
        "figures.figure5.ionic_strength": [0.001],
    })
    run = cwd / RUN.format("0.001", "0.05", 1)
    target = str(run.relative_to(cwd) / "trajectory.nc")
    proc = subprocess.Popen([SNAKEMAKE, target, "--cores", "1", "--configfile", str(cfg)],
                            cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)
    try:
        deadline = time.monotonic() + 120
        while not list(run.glob("*.checkpoint-*.npz")):
            assert proc.poll() is None, "the run finished before writing a checkpoint"
            assert time.monotonic() < deadline, "no checkpoint within 120 s"
            time.sleep(0.05)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)  # the whole job, as a scheduler would
        proc.wait()
    assert not (run / "trajectory.nc").exists()
    snakemake(cwd, "--unlock", "--configfile", str(cfg))  # a killed Snakemake leaves its lock
    snakemake(cwd, target, "--cores", "1", "--rerun-incomplete", "--configfile", str(cfg))
    log = (cwd / "results/logs/simulate/ionic_strength=0.001/surface_potential=0.05/seed=1.log")
    assert "resumed from" in log.read_text()
    assert (run / "trajectory.nc").is_file() and not list(run.glob("*.checkpoint-*.npz"))
    # the same config run without interruption, in a second copy: identical data variables
    clean = copy_workflow(tmp_path / "uninterrupted")
    shutil.copy(cfg, clean / "config/resume.yaml")
    snakemake(clean, target, "--cores", "1", "--configfile", "config/resume.yaml")
    import xarray as xr

    with (xr.open_dataset(run / "trajectory.nc", decode_times=False) as resumed,
          xr.open_dataset(clean / target, decode_times=False) as uninterrupted):
        assert set(resumed.variables) == set(uninterrupted.variables)
        assert resumed.sizes["time"] == 21  # 2 s in frames of 0.1 s
        for name in resumed.variables:
            assert np.array_equal(resumed[name].values, uninterrupted[name].values, equal_nan=True), name
        assert resumed.attrs["counter.steps"] == uninterrupted.attrs["counter.steps"]
