"""The stability map (log10 W over ionic strength x potential) and the CCC against potential.

Both take the tidy tables of :mod:`claysed.analysis.stability` and draw pair properties of
the force laws: no aggregates and so no aggregate definition enter them (the titles say so).
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import seaborn as sns

from claysed.figures import style
from claysed.quantities import display_factor, label

NO_AGGREGATES = "pair property of the force laws; no aggregate definition involved"


def _laws(table) -> str:
    first = table.iloc[0]
    return (f"{first.double_layer_model} double layer, {first.van_der_waals_model} van der Waals, "
            f"A = {first.hamaker_constant:.2g} J")


def _pair_name(r1, r2) -> str:
    return f"radii {r1 * 1e6:g} / {r2 * 1e6:g} µm"


def map_figure(table):
    """Heatmaps of log10 W: one column per radius pair, one row without / with the Honig
    factor; cells annotated with log10 W (1 decimal; the colour scale is symlog-like via
    log10(1 + log10 W) for W > 1)."""
    style.apply()
    pairs = list(dict.fromkeys(zip(table["radius1"], table["radius2"])))
    rows = [False, True]
    fig, axes = plt.subplots(len(rows), len(pairs), figsize=(4.6 * len(pairs), 3.6 * len(rows)),
                             squeeze=False, layout="constrained")
    vmax = float(np.log10(1.0 + table["log10_stability_ratio"].clip(lower=0).max()))
    for i, lub in enumerate(rows):
        for j, (r1, r2) in enumerate(pairs):
            block = table[(table["radius1"] == r1) & (table["radius2"] == r2) & (table["lubrication"] == lub)]
            grid = block.pivot(index="surface_potential", columns="ionic_strength", values="log10_stability_ratio")
            grid.index = [f"{v * display_factor('surface_potential'):g}" for v in grid.index]
            colour = np.log10(1.0 + grid.clip(lower=0))
            sns.heatmap(colour, annot=grid.map(lambda v: f"{v:.3g}"), fmt="", cmap="viridis", vmin=0, vmax=vmax,
                        cbar=j == len(pairs) - 1, ax=axes[i, j],
                        cbar_kws={"label": "log10(1 + log10 W)"} if j == len(pairs) - 1 else None,
                        annot_kws={"fontsize": 7})
            axes[i, j].invert_yaxis()
            axes[i, j].set_xlabel(label("ionic_strength"))
            axes[i, j].set_ylabel(label("surface_potential"))
            axes[i, j].set_title(f"{_pair_name(r1, r2)}, {'Honig lubrication' if lub else 'free draining'}",
                                 fontsize=9)
    fig.suptitle(style.wrap(
        f"Fuchs stability ratio, cells: {label('log10_stability_ratio')} ({_laws(table)}; "
        f"contact at the Born gap; {NO_AGGREGATES})", 4.6 * len(pairs), 9.5), fontsize=9.5)
    return fig


def ccc_figure(ccc, potentials, target):
    """The model's CCC against potential (one line per radius pair), the closed form
    (dashed), the target CCC (horizontal) and the potentials that reach it (markers)."""
    style.apply()
    fig, ax = plt.subplots(figsize=(6.4, 4.6), layout="constrained")
    data = ccc.copy()
    data["psi"] = data["surface_potential"] * display_factor("surface_potential")
    data["pair"] = [_pair_name(a, b) for a, b in zip(data["radius1"], data["radius2"])]
    finite = data[np.isfinite(data["critical_coagulation_concentration"])]
    sns.lineplot(data=finite, x="psi", y="critical_coagulation_concentration", hue="pair", marker="o", ax=ax,
                 palette=style.QUALITATIVE[:finite["pair"].nunique()])
    closed = data.drop_duplicates("psi")
    ax.plot(closed["psi"], closed["ccc_closed_form"], "k--", linewidth=1.0,
            label="closed form: Derjaguin, LSA, unretarded (∝ γ⁴/A²)")
    ax.axhline(target, color="crimson", linewidth=0.8, linestyle=":", label=f"target {target:g} mol/L")
    same_a = potentials[potentials["hamaker_constant"] == data["hamaker_constant"].iloc[0]]
    hit = same_a[np.isfinite(same_a["surface_potential"])]
    ax.plot(hit["surface_potential"] * display_factor("surface_potential"), np.full(len(hit), target), "x",
            color="crimson", markersize=8, label="potential reaching the target")
    ax.set_yscale("log")
    ax.set_xlabel(label("surface_potential"))
    ax.set_ylabel(label("critical_coagulation_concentration"))
    ax.legend(fontsize=7, loc="lower right")
    ax.set_title(style.wrap(f"CCC where the barrier vanishes ({_laws(data)}; {NO_AGGREGATES})", 6.4, 9),
                 fontsize=9)
    return fig
