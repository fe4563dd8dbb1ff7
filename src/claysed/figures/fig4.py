"""Figure 4 of Lu et al. (2008) and the force-barrier study beside it.

* :func:`paper_figure` - the force components and net force against gap (Angstrom) for the
  paper's Figure 4 parameters, and for a parameter set that does give the shape the paper's
  text describes; the title states, from the numbers, what the paper's parameters give.
* :func:`study_figure` - net force over the buoyant weight of one particle against gap on the
  study grid (ionic strength x surface potential, 1 um and 0.05 um pairs), symlog axis with
  the +/-1 lines: a curve above 1 is a barrier the particle's weight cannot push through.
* :func:`barrier_figure` - barrier height over the buoyant weight as a heat map.

Inputs are the tidy tables of :mod:`claysed.forcecurves`; axis labels come from
:func:`claysed.quantities.label`.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import seaborn as sns

from claysed.figures import style
from claysed.quantities import display_factor, label

RATIO_LABEL = "net force / buoyant weight [1]"
BARRIER_LABEL = "log10(barrier height / buoyant weight)"
COMPONENT_ORDER = ["double_layer", "van_der_waals", "born", "net"]
# legend names: the component and the law it is computed with (forcecurves.figure4_table:
# the components with the HHF double layer and the exact Hamaker law; the other
# double-layer laws as their net force only)
COMPONENT_NAMES = {
    "double_layer": "double layer (HHF, constant potential)",
    "van_der_waals": "van der Waals (Hamaker)",
    "born": "Born wall",
    "net": "net (HHF)",
}
NET_NAMES = {
    "paper_eq1": "net, printed Eq. 1 (constant charge)",
    "lsa": "net, LSA (linear superposition)",
    "hhf": "net (HHF)",
}
VAN_DER_WAALS_NAMES = {
    "hamaker": "van der Waals (Hamaker)",
    "retarded": "van der Waals (retarded, Gregory 1981)",
    "paper_eq2": "van der Waals (printed Eq. 2)",
    "none": "no van der Waals",
}
DOUBLE_LAYER_NAMES = {
    "hhf": "HHF constant potential",
    "paper_eq1": "printed Eq. 1, constant charge",
    "lsa": "LSA",
    "none": "no double layer",
}


def _describe(shape, case, model="hhf", born_gap=6e-10):
    """One sentence on where the net force of ``case`` is attractive, from figure4_shape."""
    rows = shape[(shape["case"] == case) & (shape["double_layer_model"] == model)]
    gap = display_factor("gap")
    force = display_factor("force")
    rows = rows[rows["gap_max"] >= born_gap]
    parts = [
        f"{r.sign} {max(r.gap_min, born_gap) * gap:.1f}-{r.gap_max * gap:.1f} Å"
        for r in rows.itertuples()
    ]
    peak = rows.iloc[0]
    return ("outside the Born wall " + ", ".join(parts)
            + f";\nlargest {peak.peak_force * force:.3g} nN at {peak.peak_gap * gap:.1f} Å")


def paper_figure(table, shape):
    """Components and net force against gap for each ``case`` of a figure4 table.

    Parameters
    ----------
    table : pandas.DataFrame
        Concatenated :func:`claysed.forcecurves.figure4_table` outputs (column ``case``).
    shape : pandas.DataFrame
        :func:`claysed.forcecurves.figure4_shape` of ``table``.
    """
    style.apply()
    cases = list(dict.fromkeys(table["case"]))
    fig, axes = plt.subplots(1, len(cases), figsize=(6.5 * len(cases), 5.4), squeeze=False,
                             layout="constrained")
    vdw_model = table["van_der_waals_model"].iloc[0] if "van_der_waals_model" in table else "hamaker"
    names = {**COMPONENT_NAMES, "van_der_waals": VAN_DER_WAALS_NAMES.get(vdw_model, vdw_model)}
    for ax, case in zip(axes[0], cases):
        block = table[table["case"] == case].copy()
        block["gap_display"] = block["gap"] * display_factor("gap")
        block["force_display"] = block["force"] * display_factor("force")
        main = block[block["double_layer_model"] == "hhf"].copy()
        main["name"] = main["component"].map(names)
        sns.lineplot(data=main, x="gap_display", y="force_display", hue="name",
                     hue_order=[names[c] for c in COMPONENT_ORDER], ax=ax,
                     linewidth=1.6, legend=ax is axes[0, 0])
        others = block[(block["component"] == "net")
                       & (block["double_layer_model"] != "hhf")].copy()
        others["name"] = others["double_layer_model"].map(NET_NAMES)
        sns.lineplot(data=others, x="gap_display", y="force_display", style="name",
                     color="0.4", ax=ax, linewidth=1.0, dashes=[(4, 2), (1, 1.5)],
                     legend=ax is axes[0, 0])
        ax.axhline(0.0, color="k", linewidth=0.6)
        ax.axvspan(0, 6, color="0.9", zorder=0)
        ax.axvspan(6, 10, color="#fde0dd", zorder=0, alpha=0.6)
        outside = main.loc[(main["gap_display"] >= 6.0) & (main["component"] == "net"),
                           "force_display"]
        span = outside.abs().max()
        ax.set_ylim(-1.5 * span, 1.5 * span)
        ax.set_xlim(0, block["gap_display"].max())
        ax.set_xlabel(label("gap"))
        ax.set_ylabel(label("force"))
        first = block.iloc[0]
        ax.set_title(
            f"{case}: D = {first.diameter * 1e6:g} µm, 1/κ = {first.debye_length * 1e10:.3g} Å, "
            f"ψ = {first.surface_potential * 1e3:g} mV, A = {first.hamaker_constant:.2g} J\n"
            f"HHF net: {_describe(shape, case)}",
            fontsize=8.5,
        )
    # one legend for every panel, below them: it covers no curve
    handles, labels = axes[0, 0].get_legend_handles_labels()
    axes[0, 0].get_legend().remove()
    fig.legend(handles, labels, loc="outside lower center", ncols=min(len(labels), 6),
               fontsize=8, frameon=False)
    paper = table[(table["case"] == cases[0]) & (table["double_layer_model"] == "hhf")
                  & (table["component"] == "net")]
    window = paper[(paper["gap"] >= 6e-10) & (paper["gap"] <= 10e-10)]
    verdict = ("the net force is attractive there: the claim is reproduced"
               if (window["force"] < 0).any() else
               "the net force is repulsive throughout 6-10 Å: the claim does not follow")
    fig.suptitle(
        "Figure 4 re-computed. The paper claims net attraction at 6-10 Å (shaded pink) and a "
        f"repulsive peak at 15 Å;\nwith its own parameters ({cases[0]}, left) {verdict}. "
        "Grey: the Born wall (< 6 Å).",
        fontsize=9.5,
    )
    return fig


def study_figure(curves):
    """Net force / buoyant weight against gap, faceted by diameter and ionic strength."""
    style.apply()
    data = curves.copy()
    data["gap_display"] = data["gap"] * display_factor("gap")
    potential = label("surface_potential")
    data[potential] = (data["surface_potential"]
                                      * display_factor("surface_potential")).round(1)
    data["diameter [µm]"] = (data["diameter"] * display_factor("diameter")).round(4)
    data["ionic strength [mol/L]"] = data["ionic_strength"]
    grid = sns.relplot(
        data=data, x="gap_display", y="force_to_weight", hue=potential,
        row="diameter [µm]", col="ionic strength [mol/L]", kind="line", palette="viridis",
        height=2.6, aspect=1.1, facet_kws={"sharey": True, "sharex": True},
    )
    for ax in grid.axes.flat:
        ax.set_xscale("log")
        # linscale 2: the linear part (-1..1) is two decades tall, room for its tick labels
        ax.set_yscale("symlog", linthresh=1.0, linscale=2.0)
        ax.axhline(1.0, color="crimson", linewidth=0.8, linestyle="--")
        ax.axhline(-1.0, color="crimson", linewidth=0.8, linestyle=":")
        ax.axhline(0.0, color="k", linewidth=0.5)
        ticks = [-1e8, -1e4, -1.0, 1.0, 1e4, 1e8]  # 0 is the thin black line
        ax.set_yticks(ticks)
        ax.set_yticklabels(["-1e8", "-1e4", "-1", "1", "1e4", "1e8"])
        ax.yaxis.set_minor_locator(plt.NullLocator())
    grid.set_titles(template="D = {row_name} µm, I = {col_name} mol/L")
    grid.set_axis_labels(label("gap"), RATIO_LABEL)
    laws = ", ".join(DOUBLE_LAYER_NAMES.get(m, m) for m in data["double_layer_model"].unique())
    if "van_der_waals_model" in data:
        laws += ", " + ", ".join(VAN_DER_WAALS_NAMES.get(m, m) for m in data["van_der_waals_model"].unique())
    hamaker = ", ".join(f"{a:.2g}" for a in data["hamaker_constant"].unique())
    sentences = [
        f"Study grid ({laws}, A = {hamaker} J). Dashed red (+1): repulsion equal to the "
        "buoyant weight of one particle; above it the weight cannot push the pair through.",
        "Dotted red (−1): attraction equal to that weight; below it the weight cannot pull "
        "a pair apart. Thin black: 0.",
    ]
    width = grid.figure.get_figwidth()
    grid.figure.suptitle("\n".join(style.wrap(t, width, 9) for t in sentences),
                         fontsize=9, y=1.0, va="bottom")  # grows upwards, over no title
    return grid.figure


def barrier_figure(summary):
    """Heat maps of log10(barrier height / buoyant weight) over ionic strength x potential.

    Cells marked "no barrier" have none (the net force outside the Born wall is attractive
    everywhere); a value below 0 means the weight of one particle crosses the barrier.
    """
    style.apply()
    diameters = sorted(summary["diameter"].unique(), reverse=True)
    fig, axes = plt.subplots(1, len(diameters), figsize=(5.0 * len(diameters), 3.8),
                             squeeze=False)
    for ax, diameter in zip(axes[0], diameters):
        block = summary[summary["diameter"] == diameter].copy()
        ratio = block["barrier_to_weight"].to_numpy()
        block["value"] = np.where(ratio > 0, np.log10(np.abs(ratio)), np.nan)
        block["surface_potential_mV"] = (block["surface_potential"]
                                         * display_factor("surface_potential")).round(1)
        pivot = block.pivot(index="surface_potential_mV", columns="ionic_strength",
                            values="value").sort_index(ascending=False)
        annot = pivot.map(lambda v: "" if np.isnan(v) else f"{v:.1f}")
        sns.heatmap(pivot, annot=annot, fmt="", cmap="magma_r", ax=ax,
                    cbar_kws={"label": BARRIER_LABEL}, vmin=0)
        for (i, j) in zip(*np.nonzero(pivot.isna().to_numpy())):
            ax.text(j + 0.5, i + 0.5, "no barrier", ha="center", va="center", fontsize=8)
        ax.set_xlabel(label("ionic_strength"))
        ax.set_ylabel(label("surface_potential"))
        n_cross = int(block["settling_crosses"].sum())
        ax.set_title(f"D = {diameter * display_factor('diameter'):g} µm pair: weight crosses the "
                     f"barrier at {n_cross} of {len(block)} grid points", fontsize=9)
    fig.tight_layout()
    return fig
