"""The reproduction table (claysed.analysis.reproduction), the presets and the aggregate
source option: verdicts on hand-built numbers (every verdict reachable, tolerances
honoured), the spread over seeds, every preset loading and validating at every grid point,
and the gap rule against the engine's aggregate_id on a hand-built trajectory.
"""

from __future__ import annotations

import copy
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import xarray as xr
import yaml

from claysed.analysis import analyse_dataset, frame_aggregates
from claysed.analysis.clusters import connecting_gap, labels_from_ids
from claysed.analysis.experimental import default_directory, load_experimental
from claysed.analysis.reproduction import (
    TABLE_COLUMNS,
    TREND_QUOTES,
    VERDICTS,
    Tolerances,
    all_verdict,
    barrier_table,
    combine_verdicts,
    render_discussion,
    reproduction_table,
    run_metrics,
    seed_spread,
    spread,
    trend_verdict,
    value_verdict,
)
from claysed.engine import load_config
from claysed.errors import ConfigError

ROOT = Path(__file__).resolve().parents[1]
PAPER = Path("/work/shared/seeds/000_7ce43fb53ada25dc.txt")
PRESETS = sorted((ROOT / "config/presets").glob("*.yaml"))
TOL = Tolerances(tolerance=0.05, partly_tolerance=0.15, trend_sigma=1.0, min_change=0.01)


# --- verdict logic ----------------------------------------------------------------------

@pytest.mark.parametrize("ours, expected", [
    (1.59, "reproduced"), (1.59 * 1.0499, "reproduced"), (1.59 * 0.951, "reproduced"),
    (1.59 * 1.10, "partly"), (1.59 * 0.86, "partly"),
    (1.59 * 1.20, "not"), (1.59 * 0.5, "not"), (np.nan, "not testable"),
])
def test_value_verdict_point_claim(ours, expected):
    assert value_verdict(ours, 1.59, 1.59, TOL)[0] == expected


def test_value_verdict_honours_the_tolerances():
    ours = 1.59 * 1.10  # 10 % off
    assert value_verdict(ours, 1.59, 1.59, TOL)[0] == "partly"
    assert value_verdict(ours, 1.59, 1.59, Tolerances(0.11, 0.2))[0] == "reproduced"
    assert value_verdict(ours, 1.59, 1.59, Tolerances(0.01, 0.09))[0] == "not"
    with pytest.raises(ConfigError):
        Tolerances(0.2, 0.1)


def test_value_verdict_range_and_lower_bound():
    assert value_verdict(9e-6, 8e-6, 10e-6, TOL)[0] == "reproduced"  # inside the range
    assert value_verdict(11e-6, 8e-6, 10e-6, TOL)[0] == "partly"  # 10 % above the top
    assert value_verdict(0.95, 0.9, np.inf, TOL)[0] == "reproduced"  # above a lower bound
    assert value_verdict(0.8, 0.9, np.inf, TOL)[0] == "partly"  # 11 % below
    assert value_verdict(0.3, 0.9, np.inf, TOL)[0] == "not"


def test_trend_verdict_every_outcome():
    assert trend_verdict([300.0, 310.0, 320.0], +1, 1275.0, TOL)[0] == "reproduced"
    # right sign and material (mean 20 > 1 % of 1275), but within one s.d. of the seeds
    assert trend_verdict([0.0, 40.0, 20.0], +1, 1275.0, TOL)[0] == "partly"
    assert trend_verdict([50.0], +1, 1275.0, TOL)[0] == "partly"  # one seed: no s.d.
    # right sign, beyond the s.d., but below min_change x reference (12.75): immaterial
    assert trend_verdict([5.0, 5.1, 5.2], +1, 1275.0, TOL)[0] == "not"
    assert trend_verdict([5.0, 5.1, 5.2], +1, 1275.0,
                         Tolerances(min_change=0.001))[0] == "reproduced"
    assert trend_verdict([-300.0, -310.0], +1, 1275.0, TOL)[0] == "not"
    assert trend_verdict([-300.0, -310.0], -1, 1275.0, TOL)[0] == "reproduced"
    assert trend_verdict([0.0, 0.0], +1, 1.0, TOL)[0] == "not"
    assert trend_verdict([], +1, 1.0, TOL)[0] == "not testable"
    assert trend_verdict([np.nan], +1, 1.0, TOL)[0] == "not testable"
    # trend_sigma honoured
    assert trend_verdict([10.0, 30.0, 50.0], +1, 1.0, Tolerances(trend_sigma=1.0))[0] == "reproduced"
    assert trend_verdict([10.0, 30.0, 50.0], +1, 1.0, Tolerances(trend_sigma=2.0))[0] == "partly"


def test_combined_verdicts():
    assert combine_verdicts(["reproduced", "reproduced"], "reproduced") == "reproduced"
    assert combine_verdicts(["not", "not"], "reproduced") == "partly"
    assert combine_verdicts(["partly", "reproduced"], "not") == "partly"
    assert combine_verdicts(["not", "partly"], "not") == "not"
    assert combine_verdicts(["not testable", "reproduced"], "reproduced") == "not testable"
    assert all_verdict(["reproduced"] * 3) == "reproduced"
    assert all_verdict(["not testable", "not", "partly"]) == "partly"
    assert all_verdict(["not testable", "not"]) == "not"
    assert all_verdict(["not testable"] * 2) == all_verdict([]) == "not testable"


# --- spread over seeds --------------------------------------------------------------------

def test_spread_over_seeds():
    s = spread([1.0, 2.0, 4.0, np.nan])
    assert s["n"] == 3 and s["mean"] == pytest.approx(7 / 3)
    assert s["sd"] == pytest.approx(np.std([1.0, 2.0, 4.0], ddof=1))
    assert (s["min"], s["max"]) == (1.0, 4.0)
    one = spread([5.0])
    assert one["n"] == 1 and one["mean"] == 5.0 and np.isnan(one["sd"])
    assert spread([np.nan])["n"] == 0 and np.isnan(spread([])["mean"])


# --- the table on hand-built per-run metrics ----------------------------------------------

I_SWEEP = {"values": [0.001, 0.1, 1.0], "surface_potential": 0.05}
P_SWEEP = {"values": [0.05, 0.25], "ionic_strength": 1.0}


def hand_metrics(density, sources=("gap",), min_particles=(2,), seeds=(1, 2, 3)):
    """Per-run metrics with max density ``density[(I, psi)] + 10 * (seed - 2)`` [kg/m3]."""
    rows = []
    for (ionic, potential), rho in density.items():
        for seed in seeds:
            for source in sources:
                for m in min_particles:
                    value = np.nan if rho is None else rho + 10.0 * (seed - 2)
                    rows.append({
                        "run": f"{ionic}/{potential}/{seed}", "ionic_strength": ionic,
                        "surface_potential": potential, "seed": seed,
                        "aggregate_source": source, "min_particles": m,
                        "num_aggregates": 0 if rho is None else 10,
                        "max_aggregate_density": value,
                        "size_at_max_binned_density": np.nan if rho is None else 9e-6,
                        "fraction_size_2_14um": np.nan if rho is None else 0.95,
                        "fraction_aggregated": 0.0 if rho is None else ionic,
                        "density_ratio_beyond": np.nan,
                        "mean_settling_velocity": 1e-7 * (1 + ionic) + 1e-9 * seed,
                        "fraction_at_top": 0.5 - 0.1 * ionic + 0.001 * seed,
                    })
    return pd.DataFrame(rows)


@pytest.fixture(scope="module")
def claims():
    return load_experimental(default_directory()).claims


def paper_like():
    # the paper's own numbers at the sweep ends (kg/m3)
    return {(0.001, 0.05): 1275.0, (0.1, 0.05): 1560.0, (1.0, 0.05): 1590.0,
            (1.0, 0.25): 1560.0}


def row(table, claim, part=None, **where):
    sel = table["claim"] == claim
    if part is not None:
        sel &= table["part"].str.contains(part, regex=False)
    for k, v in where.items():
        sel &= table[k] == v
    assert sel.sum() == 1, (claim, part, where, table.loc[sel, "part"].tolist())
    return table[sel].iloc[0]


def test_table_on_the_papers_own_numbers(claims):
    table = reproduction_table(hand_metrics(paper_like()), claims, I_SWEEP, P_SWEEP, TOL, "hand")
    assert list(table.columns) == list(TABLE_COLUMNS)
    assert set(table["verdict"]) <= set(VERDICTS)
    ends = row(table, "max density rises with ionic strength", "0.001 M")
    # claimed value comes from the claims file, not typed here
    c = claims.set_index("claim_id").loc["lu2008_max_density_I0.001"]
    assert ends["claimed_low"] == c["value_low"] == pytest.approx(1275.0)
    assert ends["ours_mean"] == pytest.approx(1275.0)
    assert ends["ours_sd"] == pytest.approx(10.0)  # seeds at -10, 0, +10
    assert (ends["ours_min"], ends["ours_max"], ends["num_seeds"]) == (1265.0, 1285.0, 3)
    assert ends["verdict"] == "reproduced" and not ends["overall"]
    trend = row(table, "max density rises with ionic strength", "change")
    # per-seed changes are all exactly 315: s.d. 0, the trend is beyond any noise
    assert trend["ours_mean"] == pytest.approx(315.0) and trend["ours_sd"] == pytest.approx(0.0)
    assert trend["verdict"] == "reproduced" and trend["overall"]
    assert row(table, "density peaks at 8-10 um", "every")["verdict"] == "reproduced"
    assert row(table, "90 % of aggregates at 2-14 um")["verdict"] == "reproduced"
    assert row(table, "ionic strength matters more than surface potential")["verdict"] == "reproduced"
    assert row(table, "faster settling at high ionic strength")["verdict"] == "reproduced"
    assert row(table, "fewer particles left at the top")["verdict"] == "reproduced"
    assert row(table, "density falls beyond ~15 um")["verdict"] == "not testable"
    assert row(table, "about 10 % above the experiment")["verdict"] == "not testable"
    # the mean over seeds of the per-seed ratio (seeds at -10, 0, +10 kg/m3) against 25 %
    expected = np.mean([(1590 + d) / (1275 + d) - 1 for d in (-10, 0, 10)])
    assert row(table, "max density rises by 25 % from 0.001 to 1 M")["ours_mean"] == pytest.approx(expected)
    assert row(table, "max density rises by 25 % from 0.001 to 1 M")["verdict"] == "reproduced"


def test_table_verdicts_follow_the_numbers(claims):
    # densities 20 % too high everywhere, no rise with ionic strength, no aggregates at all
    # at 250 mV: the verdicts must change accordingly
    density = {k: 1.2 * 1590.0 for k in paper_like()}
    density[(1.0, 0.25)] = None
    table = reproduction_table(hand_metrics(density), claims, I_SWEEP, P_SWEEP, TOL)
    assert row(table, "max density rises with ionic strength", "0.001 M")["verdict"] == "not"
    assert row(table, "max density rises with ionic strength", "change")["verdict"] == "not"
    assert row(table, "max density falls with surface potential", "change")["verdict"] == "not testable"
    both = reproduction_table(hand_metrics(density), claims, I_SWEEP, P_SWEEP,
                              Tolerances(tolerance=0.25, partly_tolerance=0.3))
    # the tolerance decides: 20 % off reproduces under a 25 % tolerance
    assert row(both, "asymptote near 1.60 g/cm3", "max density")["verdict"] == "reproduced"
    # every verdict is reachable by the table itself
    seen = set(table["verdict"]) | set(reproduction_table(
        hand_metrics(paper_like()), claims, I_SWEEP, P_SWEEP, TOL)["verdict"])
    partly = dict(paper_like())
    partly[(0.001, 0.05)] = 1275.0 * 1.1
    seen |= set(reproduction_table(hand_metrics(partly), claims, I_SWEEP, P_SWEEP, TOL)["verdict"])
    assert seen == set(VERDICTS)


def test_rows_per_aggregate_source_and_min_particles(claims):
    metrics = hand_metrics(paper_like(), sources=("gap", "engine"), min_particles=(2, 5))
    table = reproduction_table(metrics, claims, I_SWEEP, P_SWEEP, TOL)
    variants = table[["aggregate_source", "min_particles"]].drop_duplicates().dropna()
    assert len(variants) == 4
    spread_table = seed_spread(metrics)
    assert len(spread_table) == 4 * len(paper_like())
    one = spread_table[(spread_table["aggregate_source"] == "engine")
                       & (spread_table["min_particles"] == 5)
                       & np.isclose(spread_table["ionic_strength"], 0.001)].iloc[0]
    assert one["max_aggregate_density_mean"] == pytest.approx(1275.0)
    assert one["max_aggregate_density_sd"] == pytest.approx(10.0)
    assert one["max_aggregate_density_n"] == 3


def test_discussion_is_rendered_from_the_table(claims):
    metrics = hand_metrics(paper_like(), sources=("gap", "engine"), min_particles=(2, 5))
    table = reproduction_table(metrics, claims, I_SWEEP, P_SWEEP, TOL, "hand")
    physics = load_config({}).to_dict()["physics"]
    conditions = [(0.001, 0.05), (1.0, 0.05)]
    info = {"duration": 7.0, "min_particles": [2, 5], "tolerances": TOL.__dict__,
            "time_scales": [{"diameter": 1e-6, "stokes_velocity": 1e-6, "distance": 7e-6,
                             "box_height": 6e-5, "share_of_height": 0.12}]}
    text = render_discussion((ROOT / "workflow/report/reproduction.rst").read_text(), [
        {"name": "hand", "note": "a hand-built test", "table": table, "metrics": metrics,
         "barriers": barrier_table(physics, conditions), "info": info}])
    assert "Preset ``hand``" in text and "a hand-built test" in text
    assert "1.275 ± 0.01 (1.265–1.285, 3 seeds)" in text  # 1275 ± 10 kg/m3, in g/cm3
    from claysed.analysis.reproduction import rst_to_html
    assert "<table" in rst_to_html(text)


def test_trend_quotes_are_in_the_paper():
    if not PAPER.exists():
        pytest.skip("paper text not available")
    norm = lambda s: re.sub(r"\s+", " ", s)  # noqa: E731
    text = norm(PAPER.read_text(encoding="utf-8"))
    for key, (_, quote) in TREND_QUOTES.items():
        assert norm(quote) in text, key


# --- run metrics and the aggregate source on a hand-built trajectory ----------------------

def two_pair_frame():
    """Pair 0-1 at a 0.5 nm gap (primary, inside the 10 A rule); pair 2-3 at a 20 nm gap
    (a secondary-minimum bond), across the periodic seam; particle 4 alone."""
    r = np.array([0.5e-6, 0.5e-6, 0.25e-6, 0.25e-6, 0.1e-6])
    x = np.array([5e-6, 5e-6 + 1e-6 + 0.5e-9, 20e-6 - 0.26e-6, 0.25e-6 - 0.25e-6 + 0.01e-6, 12e-6])
    # 2-3 across the seam: centres 20 - 0.26 um and 0.01 um of a 20 um box: separation
    # 0.27 um... set exactly: gap 20 nm = separation - 0.5 um
    x[3] = (x[2] + 0.5e-6 + 20e-9) - 20e-6
    y = np.array([3e-6, 3e-6, 8e-6, 8e-6, 15e-6])
    ids = np.array([0, 0, 2, 2, 4])
    return x, y, r, ids


def test_gap_rule_against_engine_ids():
    x, y, r, ids = two_pair_frame()
    gap_table, _ = frame_aggregates(x, y, r, 20e-6, True, 2650.0, 997.0)
    engine_table, labels = frame_aggregates(x, y, r, 20e-6, True, 2650.0, 997.0, aggregate_ids=ids)
    assert len(gap_table) == 1 and gap_table["num_particles"].tolist() == [2]
    assert len(engine_table) == 2 and sorted(engine_table["num_particles"]) == [2, 2]
    assert labels.tolist() == [0, 0, 1, 1, 2]
    across = engine_table[engine_table["num_particles"] == 2].iloc[1]
    # the seam-crossing doublet is unwrapped: its circle spans both discs, 2 r + gap + 2 r
    assert across["aggregate_size"] == pytest.approx(4 * 0.25e-6 + 20e-9, rel=1e-9)
    assert not across["spans_box"]
    assert connecting_gap(x, y, r, [2, 3], 20e-6, True) == pytest.approx(20e-9, rel=1e-6)
    assert labels_from_ids([7, 7, 3, 9, 3]).tolist() == [0, 0, 1, 2, 1]


def trajectory(frames=2):
    x, y, r, ids = two_pair_frame()
    ds = xr.Dataset(
        {"x": (("time", "particle"), np.tile(x, (frames, 1))),
         "y": (("time", "particle"), np.vstack([y + 1e-6 * (frames - 1 - k) for k in range(frames)])),
         "aggregate_id": (("time", "particle"), np.tile(ids, (frames, 1))),
         "radius": (("particle",), r)},
        coords={"time": ("time", np.arange(frames, dtype=float))},
        attrs={"box_width": 20e-6, "periodic_x": 1, "ionic_strength": 0.1,
               "surface_potential": 0.05, "seed": 1})
    return ds


def test_analyse_dataset_aggregate_source():
    ds = trajectory()
    gap, _ = analyse_dataset(ds, "hand")
    engine, series = analyse_dataset(ds, "hand", aggregate_source="engine")
    last = lambda t: t[t["frame"] == 1]  # noqa: E731
    assert len(last(gap)) == 1 and len(last(engine)) == 2
    assert set(engine["aggregate_source"]) == {"engine"} and set(gap["aggregate_source"]) == {"gap"}
    assert series["fraction_aggregated"].iloc[-1] == pytest.approx(4 / 5)
    with pytest.raises(ConfigError, match="aggregate_id"):
        analyse_dataset(ds.drop_vars("aggregate_id"), "hand", aggregate_source="engine")
    with pytest.raises(ConfigError, match="aggregate_source"):
        analyse_dataset(ds, "hand", aggregate_source="bonds")


def test_run_metrics_on_a_hand_built_trajectory():
    ds = trajectory()
    x, y, r = ds["x"].to_numpy(), ds["y"].to_numpy(), ds["radius"].to_numpy()
    m = run_metrics(x, y, r, ds["time"].to_numpy(), 20e-6, True, 2650.0, 997.0,
                    {"seed": 1}, min_particles=(2, 3), aggregate_id=ds["aggregate_id"].to_numpy())
    gap2 = m[(m["aggregate_source"] == "gap") & (m["min_particles"] == 2)].iloc[0]
    eng2 = m[(m["aggregate_source"] == "engine") & (m["min_particles"] == 2)].iloc[0]
    eng3 = m[(m["aggregate_source"] == "engine") & (m["min_particles"] == 3)].iloc[0]
    assert (gap2["num_aggregates"], eng2["num_aggregates"], eng3["num_aggregates"]) == (1, 2, 0)
    assert gap2["fraction_aggregated"] == pytest.approx(2 / 5)
    assert eng2["fraction_aggregated"] == pytest.approx(4 / 5)
    assert np.isnan(eng3["max_aggregate_density"])
    # two equal touching discs: phi = 2 r^2 / (2 r)^2 = 1/2 (gap 0.5 nm: slightly less)
    assert gap2["max_aggregate_density"] == pytest.approx(997 + 0.5 * 1653, rel=1e-3)
    # every particle fell 1 um in 1 s; the top half starts above 0.5 * max(y0 + r)
    assert gap2["mean_settling_velocity"] == pytest.approx(1e-6)
    height0 = np.max(y[0] + r)
    assert gap2["fraction_at_top"] == pytest.approx(np.mean(y[-1] > 0.5 * height0))


# --- the presets ---------------------------------------------------------------------------

def merged(base: dict, over: dict) -> dict:
    out = copy.deepcopy(base)
    for k, v in over.items():
        out[k] = merged(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


def as_numbers(node):
    if isinstance(node, dict):
        return {k: as_numbers(v) for k, v in node.items()}
    if isinstance(node, list):
        return [as_numbers(v) for v in node]
    if isinstance(node, str) and re.fullmatch(r"[+-]?(\d+\.?\d*|\.\d+)[eE][+-]?\d+", node):
        return float(node)
    return node


def grid(sweeps):
    pairs = {(i, sweeps["ionic_strength"]["surface_potential"]) for i in sweeps["ionic_strength"]["values"]}
    pairs |= {(sweeps["surface_potential"]["ionic_strength"], p) for p in sweeps["surface_potential"]["values"]}
    return sorted(pairs)


def test_the_presets_exist():
    assert {p.stem for p in PRESETS} >= {"literal", "literal_hhf", "lsa", "eps_r_omitted"}


def _check_brownian_grid(config):
    """Brownian mode accepts every point of the paper's grid (trap bonds hold the wells
    inside the inner gap), checked by the engine's own preflight at seed 1; the brownian
    preset runs all four ionic strengths and 50, 100 and 250 mV of the potential sweep
    (150 and 200 mV are left out by choice, to keep it at 18 runs)."""
    from claysed.engine.run import preflight

    paper = {"mode": "paper", "ionic_strength": {"values": [0.001, 0.01, 0.1, 1.0], "surface_potential": 0.05},
             "surface_potential": {"values": [0.05, 0.1, 0.15, 0.2, 0.25], "ionic_strength": 1.0}}
    kept = set(grid(config["sweeps"]))
    assert kept <= set(grid(paper))
    assert {(i, 0.05) for i in (0.001, 0.01, 0.1, 1.0)} | {(1.0, 0.1), (1.0, 0.25)} <= kept
    for ionic, potential in sorted(grid(paper)):
        raw = copy.deepcopy(config["simulation"])
        raw["physics"].update(ionic_strength=ionic, surface_potential=potential)
        raw["seed"] = 1
        preflight(load_config(raw))


@pytest.mark.parametrize("path", PRESETS, ids=lambda p: p.stem)
def test_preset_loads_and_validates_at_every_grid_point(path):
    from snakemake.utils import validate

    base = as_numbers(yaml.safe_load((ROOT / "config/config.yaml").read_text()))
    preset = as_numbers(yaml.safe_load(path.read_text()))
    assert preset["preset"] == path.stem and preset["preset_note"].strip()
    config = merged(base, preset)
    validate(config, str(ROOT / "workflow/schemas/config.schema.yaml"))
    for ionic, potential in grid(config["sweeps"]):
        raw = copy.deepcopy(config["simulation"])
        raw["physics"].update(ionic_strength=ionic, surface_potential=potential)
        for seed in config["seeds"]:
            raw["seed"] = seed
            run = load_config(raw)
            assert run.physics.ionic_strength == ionic
    physics = load_config(config["simulation"]).physics
    sim = config["simulation"]
    assert (sim["particles"]["diameter_min"], sim["particles"]["diameter_max"]) == (5e-8, 1e-6)
    if path.stem == "physical":  # issue 16: physically standard forces, not the paper's
        assert (physics.double_layer_model, physics.van_der_waals_model, physics.brownian) == ("lsa", "retarded", True)
        assert physics.hamaker_constant == 4.7e-20  # Berka & Rice (2004), by name
        assert (physics.lubrication, physics.cluster_hydrodynamics) == ("honig", "kirkwood_riseman")
        assert config["force_study"]["van_der_waals_model"] == "retarded"
        assert sorted(config["sweeps"]["ionic_strength"]["values"]) == [0.001, 0.01, 0.1, 1.0]
        assert sorted(config["sweeps"]["surface_potential"]["values"]) == [0.05, 0.1, 0.15, 0.2, 0.25]
        _check_brownian_grid(config)  # every point accepted by the engine's preflight
        return
    literal = {"hamaker_constant": 3.1e-20}
    for key, value in literal.items():
        assert getattr(physics, key) == value
    if path.stem == "brownian":
        _check_brownian_grid(config)
        return
    if path.stem == "large":  # Brownian at 1e5 particles: its point passes the method's checks, its
        from claysed.engine.run import preflight  # jobs ask for more than the defaults' 1 thread, 1 GB, 1 h

        for ionic, potential in grid(config["sweeps"]):
            raw = copy.deepcopy(config["simulation"])
            raw["physics"].update(ionic_strength=ionic, surface_potential=potential)
            preflight(load_config(raw))
        job = config["resources"]["simulate"]
        assert config["simulation"]["particles"]["num_particles"] == 100_000
        assert job["threads"] == 2 and job["mem_mb"] > 1000 and job["runtime"] > 60
        return
    assert sorted(config["sweeps"]["ionic_strength"]["values"]) == [0.001, 0.01, 0.1, 1.0]
    assert sorted(config["sweeps"]["surface_potential"]["values"]) == [0.05, 0.1, 0.15, 0.2, 0.25]
    expected_model = {"literal": "paper_eq1", "literal_hhf": "hhf", "lsa": "lsa",
                      "eps_r_omitted": "hhf"}.get(path.stem)
    if expected_model:
        assert physics.double_layer_model == expected_model
        assert config["force_study"]["double_layer_model"] == expected_model
    assert physics.van_der_waals_model == "hamaker"
    scale = physics.double_layer_prefactor_scale
    if path.stem == "eps_r_omitted":
        assert scale == pytest.approx(1 / physics.relative_permittivity, rel=1e-12)
        assert "hypothesis" in preset["preset_note"].lower()
    else:
        assert scale == 1.0


@pytest.mark.parametrize("path", PRESETS, ids=lambda p: p.stem)
def test_preset_outputs_stay_in_their_own_directory(path, tmp_path):
    for name in ("Snakefile", "workflow", "config", "data"):
        src = ROOT / name
        if src.is_dir():
            import shutil
            shutil.copytree(src, tmp_path / name, ignore=shutil.ignore_patterns("__pycache__"))
        else:
            import shutil
            shutil.copy2(src, tmp_path / name)
    proc = subprocess.run([str(Path(sys.executable).parent / "snakemake"), "-n",
                           "--configfile", f"config/presets/{path.name}"],
                          cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    outputs = re.findall(r"^\s+output: (.+)$", proc.stdout, flags=re.M)
    files = [f.strip() for line in outputs for f in line.split(",")]
    assert files and all(f.startswith(f"results/presets/{path.stem}/") for f in files), files[:5]
    assert f"results/presets/{path.stem}/tables/reproduction.csv" in files
    if path.stem == "large":  # the simulate job asks for the preset's resources.simulate
        job = proc.stdout[proc.stdout.index("rule simulate:"):]
        job = job[:job.find("\nrule ", 1)]
        asked = yaml.safe_load(path.read_text())["resources"]["simulate"]
        assert re.search(rf"resources: .*runtime={asked['runtime']}, mem_mb={asked['mem_mb']}", job), job


def test_discussion_names_the_models_that_reproduce_each_claim(claims):
    # the paper's numbers under the well rule, 20 % off under the gap rule: the page says
    # claim by claim that the well rule (and not the gap rule) reproduces it
    good = hand_metrics(paper_like(), sources=("energy",))
    bad = hand_metrics({k: 1.2 * v for k, v in paper_like().items()}, sources=("gap",))
    metrics = pd.concat([good, bad], ignore_index=True)
    table = reproduction_table(metrics, claims, I_SWEEP, P_SWEEP, TOL, "hand")
    physics = load_config({}).to_dict()["physics"]
    info = {"duration": 7.0, "min_particles": [2], "tolerances": TOL.__dict__,
            "time_scales": [{"diameter": 1e-6, "stokes_velocity": 1e-6, "distance": 7e-6,
                             "box_height": 6e-5, "share_of_height": 0.12}]}
    from claysed.analysis.reproduction import discussion_context
    context = discussion_context([{"name": "hand", "note": "", "table": table, "metrics": metrics,
                                   "barriers": barrier_table(physics, [(1.0, 0.05)]), "info": info}])
    entry = next(s for s in context["survive"] if s["claim"] == "max density rises with ionic strength")
    assert entry["reproduced_by"] == ["hand (energy, ≥2)"]
    assert "gap" not in entry["reproduced_text"]
    text = render_discussion((ROOT / "workflow/report/reproduction.rst").read_text(), [
        {"name": "hand", "note": "", "table": table, "metrics": metrics,
         "barriers": barrier_table(physics, [(1.0, 0.05)]), "info": info}])
    assert "Which model reproduces which claim" in text and "hand (energy, ≥2)" in text
    assert "Under the well rule the share" in text
