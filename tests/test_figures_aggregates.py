"""Figure functions on hand-built trajectories (geometry test input, not results).

Checks: files are written; every aggregate of the last frame is one drawn point; the
fitted D_f in the legend equals an independent log-log fit; conditions without aggregates
say "no aggregates" and get no points.  Layout, from the drawn bounding boxes: the "no
aggregates" notes sit above the axes, as wide as a panel at most, for any number of
panels; the footnote clears every axis label; y labels stay beside their axes; Figure 5
has no text over the particles and no empty band; neighbouring aggregates get different
colours; the Figure 4 legends use readable names and cover no curve, and the symlog tick
labels of the study figure do not overlap.
"""

import numpy as np
import pandas as pd
import pytest

from test_analysis_helpers import make_trajectory
from claysed.analysis.experimental import default_directory, load_experimental
from claysed.analysis.io import analyse_dataset
from claysed.figures import style
from claysed.figures.fig5 import figure5
from claysed.figures.fig6 import figure6
from claysed.figures.fig7 import figure7
from claysed.figures.max_density import max_density_figure, max_density_table

R = 0.5e-6
W, H = 40e-6, 30e-6


def hexagon_ring(x0, y0, rings, r=R):
    """Centres of a hexagonally packed patch with ``rings`` shells around (x0, y0)."""
    pts = []
    for i in range(-rings, rings + 1):
        for j in range(-rings, rings + 1):
            if abs(i + j) <= rings:
                pts.append((x0 + 2 * r * (i + 0.5 * j), y0 + 2 * r * (np.sqrt(3) / 2) * j))
    return np.array(pts)



def runs():
    """Three ionic strengths from one start: apart (none), one patch, two patches."""
    start = np.column_stack([(np.arange(26) % 13 + 0.5) * 3e-6, 5e-6 + (np.arange(26) // 13) * 10e-6])
    # final frames: 0.001 M stays spread out; 0.1 M one hexagon of 7 and one of 19; 1 M the same
    # 19-patch, a 5-disc part of the 7-patch and a dimer
    p7 = hexagon_ring(8e-6, 6e-6, 1)
    p19 = hexagon_ring(25e-6, 8e-6, 2)
    final = {0.001: start.copy(),
             0.1: np.vstack([p7, p19]),
             1.0: np.vstack([p7[:5], p19, [[35e-6, 4e-6], [35e-6 + 2 * R, 4e-6]]])}
    out = []
    for ionic, fin in final.items():
        # per-run spread so the two seeds differ slightly; pad with free discs far apart
        for seed in (1, 2):
            pad = 26 - len(fin)
            end = fin.copy()
            if pad > 0:
                end = np.vstack([fin, np.column_stack([np.linspace(3e-6, 37e-6, pad), np.full(pad, 25e-6)])])
            end = end + [0, (seed - 1) * 0.5e-6]
            xs = np.array([start[:, 0], end[:, 0]])
            ys = np.array([start[:, 1], end[:, 1]])
            out.append(make_trajectory(xs, ys, np.full(26, R), [0.0, 7.0], W, H,
                                       ionic_strength=ionic, surface_potential=0.05, seed=seed))
    return out


@pytest.fixture(scope="module")
def tables():
    trajs = runs()
    aggs, tss = zip(*(analyse_dataset(d, run=f"I{d.attrs['ionic_strength']}_s{d.attrs['seed']}")
                      for d in trajs))
    return trajs, pd.concat(aggs, ignore_index=True), pd.concat(tss, ignore_index=True)


def texts(fig):
    """Every text of the figure: in the axes, the axes' titles, the figure's own texts."""
    return " ".join(t.get_text() for ax in fig.axes for t in [*ax.texts, ax.title]) + " " + \
        " ".join(t.get_text() for t in fig.texts)


def extent(artist, fig):
    return artist.get_window_extent(fig.canvas.get_renderer())


def overlaps(a, b, pad=0.0):
    """Whether two display-space boxes overlap (``pad`` pixels of tolerance)."""
    return a.x0 < b.x1 - pad and b.x0 < a.x1 - pad and a.y0 < b.y1 - pad and b.y0 < a.y1 - pad


def test_figure5_snapshots(tables, tmp_path):
    trajs, _, _ = tables
    fig = figure5([d for d in trajs if d.attrs["seed"] == 1], times=[0.0, 7.0])
    assert len(fig.axes) == 6
    # every panel draws each disc once, plus periodic images (none cross the sides here)
    for ax in fig.axes:
        assert len(ax.collections[0].get_offsets()) == 26
        assert ax.get_aspect() == 1.0
    assert "no aggregates" in texts(fig)  # the 0.001 M row and the t = 0 column
    assert "do not share" not in texts(fig)
    # the counts are in the titles; nothing is written over the particles
    assert all(not ax.texts for ax in fig.axes)
    titles = [ax.get_title().splitlines()[-1] for ax in fig.axes]
    # rows 0.001, 0.1, 1 M; columns t = 0, 7 s (the hexagons of 7 and 19; 19, 5 and a dimer)
    assert titles == ["no aggregates"] * 3 + ["2 aggregates", "no aggregates", "3 aggregates"]
    style.save(fig, tmp_path / "fig5.png")
    assert (tmp_path / "fig5.png").stat().st_size > 1000


def test_figure6_points_fit_and_empty_condition(tables, tmp_path):
    _, agg, ts = tables
    fig = figure6(agg, ts)
    ax = fig.axes[0]
    # one point per aggregate of the last frames: 0.1 M 2 per seed, 1.0 M 3 per seed
    n_points = sum(len(c.get_offsets()) for c in ax.collections if c.get_alpha() == 0.35)
    assert n_points == 2 * 2 + 3 * 2
    assert "no aggregates: I = 0.001 mol/L" in texts(fig)
    last = agg[agg.frame == 1]
    g = last[last.ionic_strength == 1.0]
    slope = np.polyfit(np.log(g.aggregate_size), np.log(g.aggregate_density - 997.0), 1)[0]
    labels = ax.get_legend_handles_labels()[1]
    assert any(f"D_f$ = {slope + 3:.2f}" in s for s in labels), labels
    style.save(fig, tmp_path / "fig6.png")
    assert (tmp_path / "fig6.png").exists()


def test_figure7_and_max_density(tables, tmp_path):
    _, agg, ts = tables
    fig = figure7(agg, ts)
    style.save(fig, tmp_path / "fig7.png")
    table = max_density_table(agg, ts)
    assert len(table) == 6
    assert table[table.ionic_strength == 0.001]["max_aggregate_density"].isna().all()
    expected = agg[agg.frame == 1].groupby("run")["aggregate_density"].max()
    got = table.dropna().set_index("run")["max_aggregate_density"]
    pd.testing.assert_series_equal(got.sort_index(), expected.sort_index(), check_names=False)
    exp = load_experimental(default_directory())
    fig = max_density_figure(agg, ts, exp)
    assert "no aggregates: I = 0.001 mol/L" in texts(fig)
    labels = fig.axes[0].get_legend_handles_labels()[1]
    assert any("Lu et al. 2008" in s for s in labels)
    style.save(fig, tmp_path / "max_density.png")


def test_all_empty_figures(tables, tmp_path):
    _, agg, ts = tables
    none = agg.iloc[0:0]
    ts0 = ts[ts.ionic_strength == 0.001]
    for f in (figure6, figure7, max_density_figure):
        fig = f(none, ts0)
        assert "no aggregates" in texts(fig)
        style.save(fig, tmp_path / f"{f.__name__}.png")


# --- layout --------------------------------------------------------------------------------


def more_facets(agg, ts, potentials=(0.05, 0.1, 0.15)):
    """The tables repeated at several surface potentials (three Figure 6 panels), with the
    1 M runs left out at the second and the 0.1 M runs at the third, so every panel has a
    different "no aggregates" list."""
    a_parts, t_parts = [], []
    for k, psi in enumerate(potentials):
        drop = {1: 1.0, 2: 0.1}.get(k)
        a = agg.assign(surface_potential=psi, run=agg["run"] + f"_{k}")
        t = ts.assign(surface_potential=psi, run=ts["run"] + f"_{k}")
        if drop is not None:
            a = a[~np.isclose(a.ionic_strength, drop)]
        a_parts.append(a)
        t_parts.append(t)
    return pd.concat(a_parts, ignore_index=True), pd.concat(t_parts, ignore_index=True)


def assert_clean_layout(fig):
    """Titles (where the notes are) above and within their panel; the footnote clear of all
    axis labels and tick labels; each y label within the height of its axes."""
    fig.canvas.draw()
    axes = [ax for ax in fig.axes if ax.get_visible()]
    for ax in axes:
        box = extent(ax, fig)
        title = extent(ax.title, fig)
        if ax.get_title():
            assert title.y0 >= box.y1 - 1, ax.get_title()  # above the axes, over no point
            assert title.width <= box.width * 1.05, ax.get_title()  # wrapped to the panel
            for other in axes:
                assert not overlaps(title, extent(other, fig)), ax.get_title()
        if ax.get_ylabel():
            ylabel = extent(ax.yaxis.label, fig)
            assert ylabel.y0 >= box.y0 - 2 and ylabel.y1 <= box.y1 + 2, ax.get_ylabel()
    note = fig.get_supxlabel()
    if note:
        foot = extent(fig._supxlabel, fig)
        for ax in axes:
            assert not overlaps(foot, extent(ax.xaxis.label, fig)), note
            assert not overlaps(foot, ax.get_tightbbox(fig.canvas.get_renderer())), note


def test_notes_and_footnotes_clear_the_data(tables, tmp_path):
    _, agg, ts = tables
    agg3, ts3 = more_facets(agg, ts)
    for fig in (figure6(agg, ts), figure6(agg3, ts3), figure7(agg3, ts3),
                max_density_figure(agg3, ts3, load_experimental(default_directory()))):
        assert "no aggregates: " in texts(fig)
        assert_clean_layout(fig)
        style.save(fig, tmp_path / "layout.png")
    fig = figure6(agg3, ts3)
    notes = [ax.get_title() for ax in fig.axes]
    assert notes == ["ψ = 50 mV\nno aggregates: I = 0.001 mol/L",
                     "ψ = 100 mV\nno aggregates: I = 0.001, 1 mol/L",
                     "ψ = 150 mV\nno aggregates: I = 0.001, 0.1 mol/L"]


def test_max_density_shows_every_seed_and_the_maximum(tables):
    _, agg, ts = tables
    fig = max_density_figure(agg, ts)
    ax = fig.axes[0]
    table = max_density_table(agg, ts).dropna()
    dots = np.vstack([c.get_offsets() for c in ax.collections])
    assert sorted(dots[:, 1]) == pytest.approx(sorted(table["max_aggregate_density"] / 1000))
    (ring,) = [line for line in ax.lines if line.get_marker() == "o" and len(line.get_xdata())]
    assert ring.get_markerfacecolor() == "none"  # hollow: the seed dot inside stays visible
    best = table.groupby("ionic_strength")["max_aggregate_density"].max()
    assert ring.get_ydata() == pytest.approx(best.to_numpy() / 1000)
    labels = ax.get_legend_handles_labels()[1]
    assert "ring: maximum over seeds" in labels and "dot: one seed" in labels


def test_figure5_has_no_empty_band(tables):
    trajs, _, _ = tables
    fig = figure5([d for d in trajs if d.attrs["seed"] == 1], times=[0.0, 7.0])
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    bottom = min(ax.get_tightbbox(renderer).y0 for ax in fig.axes)
    label_top = extent(fig._supxlabel, fig).y1
    assert 0 <= bottom - label_top < 0.25 * fig.dpi  # less than a quarter inch between


def test_neighbouring_aggregates_get_different_colours():
    from scipy.spatial.distance import cdist

    from claysed.figures.fig5 import aggregate_colours

    # a 5 x 4 grid of dimers 1.2 um apart: each neighbours the dimers around it
    r = 0.25e-6
    centres = [(2e-6 + 1.2e-6 * i, 2e-6 + 1.2e-6 * j) for j in range(4) for i in range(5)]
    x = np.array([cx + dx for cx, _ in centres for dx in (-r, r)])
    y = np.array([cy for _, cy in centres for _ in (0, 1)])
    radius = np.full(x.size, r)
    labels = np.repeat(np.arange(len(centres)), 2)
    colours = aggregate_colours(x, y, radius, labels, np.arange(len(centres)), 20e-6, False)
    assert colours == aggregate_colours(x, y, radius, labels, np.arange(len(centres)), 20e-6,
                                        False)  # deterministic
    gaps = cdist(np.column_stack([x, y]), np.column_stack([x, y])) - 2 * r
    reach = 4 * r  # two mean diameters
    pairs = {(labels[i], labels[j]) for i, j in zip(*np.nonzero(gaps < reach))
             if labels[i] != labels[j]}
    assert len(pairs) > 2 * len(centres)  # the grid really is crowded
    assert all(colours[a] != colours[b] for a, b in pairs)
    assert set(colours.values()) <= set(range(len(style.QUALITATIVE)))


def test_figure4_legends_and_ticks():
    from claysed import forcecurves
    from claysed.figures import fig4

    gaps = forcecurves.gap_grid(5e-11, 6e-9, 200, "linear")
    table = pd.concat([forcecurves.figure4_table(1e-6, lam, psi, 2.2e-20, gaps, case=case)
                       for case, lam, psi in (("paper", 5e-9, 0.5),
                                              ("described shape", 9e-10, 0.04))],
                      ignore_index=True)
    fig = fig4.paper_figure(table, forcecurves.figure4_shape(table))
    fig.canvas.draw()
    (legend,) = fig.legends  # one, for both panels
    names = [t.get_text() for t in legend.get_texts()]
    assert "double layer (HHF, constant potential)" in names
    assert "van der Waals (Hamaker)" in names
    assert "net, printed Eq. 1 (constant charge)" in names and any("LSA" in n for n in names)
    assert not {"double_layer", "van_der_waals", "paper_eq1", "lsa"} & set(names)
    for ax in fig.axes:
        assert ax.get_legend() is None
        assert not overlaps(extent(legend, fig), extent(ax, fig))

    curves = forcecurves.study_curves([0.001, 1.0], [0.05, 0.25], [1e-6], 3.1e-20,
                                      forcecurves.gap_grid(6e-10, 1e-6, 60, "log"))
    fig = fig4.study_figure(curves)
    fig.canvas.draw()
    labelled = [ax for ax in fig.axes if ax.yaxis.get_tick_params()["labelleft"]]
    assert labelled  # the first column (shared y)
    for ax in labelled:
        ticks = [t for t in ax.get_yticklabels() if t.get_visible() and t.get_text()]
        boxes = sorted((extent(t, fig) for t in ticks), key=lambda b: b.y0)
        assert len(boxes) >= 4
        assert all(a.y1 <= b.y0 for a, b in zip(boxes, boxes[1:])), [t.get_text() for t in ticks]
    assert "(−1)" in fig._suptitle.get_text() and "(+1)" in fig._suptitle.get_text()
