"""Time series, sensitivity and presets-side-by-side figures: what they draw comes from
the tables (means, bands, definitions named), on hand-built tables."""

import numpy as np
import pandas as pd
import pytest

from claysed.figures.presets import presets_figure, sweep_of
from claysed.figures.sensitivity import sensitivity_figure
from claysed.figures.timeseries import timeseries_figure


def contacts(seeds=(1, 2, 3)):
    rows = []
    for seed in seeds:
        for k, t in enumerate(np.linspace(0, 1, 5)):
            rows.append({"run": f"s{seed}", "ionic_strength": 1.0, "surface_potential": 0.05,
                         "seed": seed, "frame": k, "time": t, "mean_height": 3e-5 - 1e-6 * t,
                         "primary_contacts": seed * k, "secondary_contacts": k,
                         "bound_pairs": seed * k + k,
                         "num_aggregates_gap": k, "fraction_aggregated_gap": 0.1 * k * seed / 3,
                         "num_aggregates_energy": 2 * k, "fraction_aggregated_energy": 0.2 * k,
                         "num_aggregates_engine": 2 * k, "fraction_aggregated_engine": 0.2 * k,
                         "gap_threshold": 1e-9, "well_depth_kT": 10.0})
    return pd.DataFrame(rows)


def test_timeseries_figure_draws_the_mean_over_seeds_and_names_each_definition():
    table = contacts()
    fig = timeseries_figure(table)
    ax = fig.axes[0]
    lines = {line.get_label(): line for line in ax.get_lines()}
    gap = next(line for label, line in lines.items() if label.startswith("gap rule: gap < 10 Å"))
    want = table.groupby("time")["fraction_aggregated_gap"].mean().to_numpy()
    np.testing.assert_allclose(gap.get_ydata(), want)
    labels = ax.get_legend_handles_labels()[1]
    assert any(label.startswith("well rule: U < −10 kT") for label in labels)
    assert any(label.startswith("engine clusters") for label in labels)
    assert len(ax.collections) == 3  # one ± 1 s.d. band per definition
    assert all(a.get_xlabel() == "time [s]" for a in fig.axes[2:4])
    assert all(a.get_ylabel() for a in fig.axes)
    # one seed: no band
    assert len(timeseries_figure(contacts(seeds=(1,))).axes[0].collections) == 0


def test_sensitivity_figure_bands_and_definitions():
    rows = []
    for value in (0.05, 0.1, 0.2):
        for seed in (1, 2, 3):
            for source, share in (("gap", value * seed), ("energy", 2 * value)):
                rows.append({"parameter": "domain.area_fraction", "value": value, "seed": seed,
                             "ionic_strength": 1.0, "surface_potential": 0.05,
                             "aggregate_source": source,
                             "aggregate_definition": {"gap": "gap rule: gap < 10 Å",
                                                      "energy": "well rule: U < −10 kT"}[source],
                             "num_aggregates": 3, "fraction_aggregated": share,
                             "max_aggregate_density": np.nan if source == "gap" else 1500.0 + value})
    table = pd.DataFrame(rows)
    fig = sensitivity_figure(table, {"domain.area_fraction": 0.1})
    left, right = fig.axes
    gap = next(line for line in left.get_lines() if line.get_label().startswith("gap rule"))
    np.testing.assert_allclose(gap.get_ydata(), [0.05 * 2, 0.1 * 2, 0.2 * 2])  # mean of seeds 1-3
    assert left.get_xlabel() == "solid area fraction of the discs [1]"
    # the gap rule has no aggregate density anywhere: said above the panel
    assert "gap rule" in right.get_title() and "no aggregates" in right.get_title()
    assert any("study's value" in label for label in right.get_legend_handles_labels()[1])


def preset_tables(dense: bool):
    """A paper-mode grid: I sweep at 50 mV and psi sweep at 1 M, two seeds."""
    grid = [(i, 0.05) for i in (0.001, 0.1, 1.0)] + [(1.0, p) for p in (0.1, 0.25)]
    ts, agg = [], []
    for i, p in grid:
        for seed in (1, 2):
            run = f"I{i}_p{p}_s{seed}"
            ts.append({"run": run, "ionic_strength": i, "surface_potential": p, "seed": seed,
                       "frame": 1, "aggregate_definition": "gap rule: gap < 10 Å"})
            if dense and i == 1.0:
                for k in range(4):
                    agg.append({"run": run, "ionic_strength": i, "surface_potential": p,
                                "seed": seed, "frame": 1, "aggregate_size": 2e-6 * (k + 1),
                                "aggregate_density": 1400.0 + 10 * k + seed, "spans_box": False,
                                "num_particles": 3, "water_density": 997.0,
                                "aggregate_definition": "gap rule: gap < 10 Å"})
    columns = ["run", "ionic_strength", "surface_potential", "seed", "frame", "aggregate_size",
               "aggregate_density", "spans_box", "num_particles", "water_density",
               "aggregate_definition"]
    return pd.DataFrame(agg, columns=columns), pd.DataFrame(ts)


def test_presets_figure_one_row_per_preset_and_empty_rows_say_so():
    a1, t1 = preset_tables(True)
    a2, t2 = preset_tables(False)
    assert sweep_of(t1, "ionic_strength") == (0.05, [0.001, 0.1, 1.0])
    assert sweep_of(t1, "surface_potential") == (1.0, [0.05, 0.1, 0.25])
    fig = presets_figure([{"name": "literal", "aggregates": a1, "timeseries": t1},
                          {"name": "brownian", "aggregates": a2, "timeseries": t2}])
    axes = np.array(fig.axes).reshape(2, 4)
    assert axes[0, 0].get_ylabel().startswith("literal")
    assert "gap rule: gap < 10 Å" in axes[0, 0].get_ylabel()
    # maximum over seeds along the potential sweep at 1 M: seed 2 is densest
    ring = axes[0, 3].get_lines()[0]
    np.testing.assert_allclose(ring.get_ydata(), [(1400 + 30 + 2) * 1e-3] * 3)
    assert "no aggregates: I = 0.001, 0.1 mol/L" in axes[0, 0].get_title()
    assert all("no aggregates" in t.get_text() for ax in axes[1] for t in ax.texts)
