"""Force-distance tables: the paper's Figure 4, the study grid, barrier heights.

Every function returns a tidy :class:`pandas.DataFrame` whose column names are the quantity
names of :mod:`claysed.quantities` where one exists (``gap``, ``force``, ``ionic_strength``,
``surface_potential``, ``debye_length``, ``diameter``, ``hamaker_constant``), all in SI.
Derived columns: ``component`` (double_layer, van_der_waals, born, net),
``double_layer_model``, ``buoyant_weight`` [N], ``force_to_weight`` [1] (net force divided
by the buoyant weight of one particle of the pair), ``barrier_height`` [N] and
``barrier_gap`` [m] (maximum of the net force at gaps >= the Born gap, and where it is),
``barrier_to_weight`` [1], ``barrier_exists`` (barrier_height > 0), ``settling_crosses``
(barrier_to_weight < 1: the buoyant weight alone pushes the pair over the barrier).
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from scipy import optimize

from claysed import constants, forces
from claysed.electrolyte import debye_length as debye_length_of
from claysed.errors import ConfigError

COMPONENTS = ("double_layer", "van_der_waals", "born", "net")


def gap_grid(minimum, maximum, num, spacing="log"):
    """``num`` gaps (m) from ``minimum`` to ``maximum``, log- or linearly spaced."""
    if not (minimum >= 0 and maximum > minimum):
        raise ConfigError(f"gap range must satisfy 0 <= gap_min < gap_max, got {minimum}, {maximum}")
    if int(num) < 2:
        raise ConfigError(f"num_gaps must be >= 2, got {num}")
    if spacing == "log":
        if minimum <= 0:
            raise ConfigError("gap_min must be > 0 m for log spacing")
        return np.geomspace(minimum, maximum, int(num))
    if spacing == "linear":
        return np.linspace(minimum, maximum, int(num))
    raise ConfigError(f"spacing must be 'log' or 'linear', got {spacing!r}")


def force_components(
    gap,
    radius1,
    radius2,
    potential1,
    potential2,
    debye_length,
    hamaker_constant,
    double_layer_model="hhf",
    van_der_waals_model="hamaker",
    born_gap=forces.BORN_GAP,
    born_stiffness=forces.BORN_STIFFNESS,
    temperature=constants.TEMPERATURE,
    relative_permittivity=constants.WATER_RELATIVE_PERMITTIVITY,
):
    """Wide table: ``gap`` and one column per force component plus ``net_force`` (N)."""
    gap = np.asarray(gap, dtype=float)
    dl = forces.double_layer_force(gap, radius1, radius2, potential1, potential2, debye_length,
                                   double_layer_model, temperature, relative_permittivity)
    vdw = forces.van_der_waals_force(gap, radius1, radius2, hamaker_constant, van_der_waals_model)
    born = forces.born_force(gap, born_gap, born_stiffness)
    table = pd.DataFrame({
        "gap": gap,
        "double_layer_force": dl,
        "van_der_waals_force": vdw,
        "born_force": born,
    })
    table["net_force"] = table["double_layer_force"] + table["van_der_waals_force"] + born
    return table


def sign_intervals(gap, force):
    """Contiguous gap intervals where ``force`` is attractive (< 0) or repulsive (> 0).

    Returns a table with ``sign`` ("attractive"/"repulsive"), ``gap_min``, ``gap_max`` (m).
    """
    gap = np.asarray(gap, dtype=float)
    sign = np.sign(np.asarray(force, dtype=float))
    edges = np.flatnonzero(np.diff(sign) != 0) + 1
    starts = np.r_[0, edges]
    stops = np.r_[edges, gap.size] - 1
    return pd.DataFrame({
        "sign": ["attractive" if sign[i] < 0 else "repulsive" for i in starts],
        "gap_min": gap[starts],
        "gap_max": gap[stops],
    })


def figure4_table(
    diameter,
    debye_length,
    surface_potential,
    hamaker_constant,
    gaps,
    double_layer_models=("hhf", "paper_eq1", "lsa"),
    born_gap=forces.BORN_GAP,
    born_stiffness=forces.BORN_STIFFNESS,
    case="paper",
    van_der_waals_model="hamaker",
):
    """Figure 4 of Lu et al. (2008): components and net force against gap, tidy.

    Two equal spheres of ``diameter`` (m) and ``surface_potential`` (V), Debye length (m),
    Hamaker constant (J).  One block per double-layer model; columns ``case``,
    ``double_layer_model``, ``gap``, ``component``, ``force`` plus the parameters.
    """
    blocks = []
    for model in double_layer_models:
        wide = force_components(gaps, diameter / 2, diameter / 2, surface_potential,
                                surface_potential, debye_length, hamaker_constant, model,
                                van_der_waals_model, born_gap=born_gap, born_stiffness=born_stiffness)
        long = wide.melt(id_vars="gap", var_name="component", value_name="force")
        long["component"] = long["component"].str.removesuffix("_force")
        long.insert(0, "double_layer_model", model)
        blocks.append(long)
    table = pd.concat(blocks, ignore_index=True)
    table.insert(0, "case", case)
    table["diameter"] = diameter
    table["debye_length"] = debye_length
    table["surface_potential"] = surface_potential
    table["hamaker_constant"] = hamaker_constant
    table["van_der_waals_model"] = van_der_waals_model
    return table


def figure4_shape(table, born_gap=forces.BORN_GAP):
    """Where the net force of a :func:`figure4_table` is attractive or repulsive.

    One row per (case, double_layer_model, interval), from :func:`sign_intervals`, with the
    largest net force outside the Born wall (``peak_force`` [N] at ``peak_gap`` [m], gaps
    >= ``born_gap``).
    """
    rows = []
    net = table[table["component"] == "net"]
    for (case, model), block in net.groupby(["case", "double_layer_model"], sort=False):
        block = block.sort_values("gap")
        intervals = sign_intervals(block["gap"], block["force"])
        intervals.insert(0, "double_layer_model", model)
        intervals.insert(0, "case", case)
        outside = block[block["gap"] >= born_gap]
        peak = outside.loc[outside["force"].idxmax()]
        intervals["peak_force"] = peak["force"]
        intervals["peak_gap"] = peak["gap"]
        rows.append(intervals)
    return pd.concat(rows, ignore_index=True)


def _net(gap, diameter, potential, debye_length, hamaker, model, born_gap, born_stiffness,
         van_der_waals_model="hamaker"):
    return forces.net_force(gap, diameter / 2, diameter / 2, potential, potential, debye_length,
                            hamaker, model, van_der_waals_model, born_gap, born_stiffness)


def barrier(diameter, potential, debye_length, hamaker_constant, gaps,
            double_layer_model="hhf", born_gap=forces.BORN_GAP, van_der_waals_model="hamaker"):
    """Height (N) and gap (m) of the maximum net DLVO force at gaps >= ``born_gap``.

    Evaluated on ``gaps`` (restricted to >= born_gap), then refined by a bounded scalar
    maximisation between the neighbours of the best grid point.  Born does not act there.
    """
    gaps = np.asarray(gaps, dtype=float)
    gaps = np.unique(np.r_[born_gap, gaps[gaps >= born_gap]])
    values = _net(gaps, diameter, potential, debye_length, hamaker_constant, double_layer_model,
                  born_gap, 0.0, van_der_waals_model)
    i = int(np.argmax(values))
    if 0 < i < gaps.size - 1:
        result = optimize.minimize_scalar(
            lambda g: -_net(g, diameter, potential, debye_length, hamaker_constant,
                            double_layer_model, born_gap, 0.0, van_der_waals_model),
            bounds=(gaps[i - 1], gaps[i + 1]), method="bounded",
            options={"xatol": 1e-4 * gaps[i]})
        if -result.fun > values[i]:
            return float(-result.fun), float(result.x)
    return float(values[i]), float(gaps[i])


def study_curves(ionic_strengths, surface_potentials, diameters, hamaker_constant, gaps,
                 double_layer_model="hhf", born_gap=forces.BORN_GAP,
                 born_stiffness=forces.BORN_STIFFNESS, van_der_waals_model="hamaker"):
    """Net force against gap on the grid ionic strength x surface potential x diameter, tidy.

    Equal pairs (both spheres of ``diameter``, both at ``surface_potential``), 1:1 salt at
    25 degC.  Columns: ionic_strength, debye_length, surface_potential, diameter,
    hamaker_constant, gap, force (net, N), buoyant_weight (N), force_to_weight (1).
    """
    blocks = []
    for strength in ionic_strengths:
        lam = debye_length_of(strength)
        for potential in surface_potentials:
            for diameter in diameters:
                net = _net(gaps, diameter, potential, lam, hamaker_constant, double_layer_model,
                           born_gap, born_stiffness, van_der_waals_model)
                weight = forces.buoyant_weight(diameter)
                blocks.append(pd.DataFrame({
                    "ionic_strength": strength, "debye_length": lam,
                    "surface_potential": potential, "diameter": diameter,
                    "hamaker_constant": hamaker_constant, "gap": gaps, "force": net,
                    "buoyant_weight": weight, "force_to_weight": net / weight,
                }))
    table = pd.concat(blocks, ignore_index=True)
    table.insert(0, "double_layer_model", double_layer_model)
    table.insert(1, "van_der_waals_model", van_der_waals_model)
    return table


def study_summary(ionic_strengths, surface_potentials, diameters, hamaker_constant, gaps,
                  double_layer_model="hhf", born_gap=forces.BORN_GAP, van_der_waals_model="hamaker"):
    """One row per grid point: barrier height and gap, and the barrier over the weight."""
    rows = []
    for strength in ionic_strengths:
        lam = debye_length_of(strength)
        for potential in surface_potentials:
            for diameter in diameters:
                height, where = barrier(diameter, potential, lam, hamaker_constant, gaps,
                                        double_layer_model, born_gap, van_der_waals_model)
                weight = forces.buoyant_weight(diameter)
                contact = float(_net(born_gap, diameter, potential, lam, hamaker_constant,
                                     double_layer_model, born_gap, 0.0, van_der_waals_model))
                rows.append({
                    "double_layer_model": double_layer_model,
                    "van_der_waals_model": van_der_waals_model,
                    "ionic_strength": strength, "debye_length": lam,
                    "surface_potential": potential, "diameter": diameter,
                    "hamaker_constant": hamaker_constant,
                    "barrier_height": height, "barrier_gap": where,
                    "contact_force": contact,
                    "buoyant_weight": weight, "barrier_to_weight": height / weight,
                    "barrier_exists": height > 0.0,
                    "settling_crosses": height < weight,
                })
    return pd.DataFrame(rows)


def critical_potential(ionic_strength, diameter, hamaker_constant, gaps,
                       double_layer_model="hhf", born_gap=forces.BORN_GAP,
                       bracket=(1e-4, 1.0), van_der_waals_model="hamaker"):
    """Surface potential (V) at which the barrier height equals the buoyant weight.

    Below it the weight of one particle pushes an equal pair over the barrier.  Found by
    Brent's method on ``barrier_height - buoyant_weight`` over ``bracket`` (V); nan when the
    bracket holds no root.
    """
    lam = debye_length_of(ionic_strength)
    weight = forces.buoyant_weight(diameter)

    def excess(potential):
        return barrier(diameter, potential, lam, hamaker_constant, gaps, double_layer_model,
                       born_gap, van_der_waals_model)[0] - weight

    low, high = bracket
    if np.sign(excess(low)) == np.sign(excess(high)):
        return float("nan")
    return float(optimize.brentq(excess, low, high, xtol=1e-6))


def critical_potentials(ionic_strengths, diameters, hamaker_constant, gaps,
                        double_layer_model="hhf", born_gap=forces.BORN_GAP, van_der_waals_model="hamaker"):
    """Table of :func:`critical_potential` over ionic strength x diameter."""
    rows = [
        {"double_layer_model": double_layer_model, "van_der_waals_model": van_der_waals_model,
         "ionic_strength": s, "diameter": d, "hamaker_constant": hamaker_constant,
         "surface_potential": critical_potential(s, d, hamaker_constant, gaps, double_layer_model,
                                                 born_gap, van_der_waals_model=van_der_waals_model)}
        for s in ionic_strengths for d in diameters
    ]
    return pd.DataFrame(rows)


def born_penetration(diameters, born_stiffnesses, hamaker_constants, born_gap=forces.BORN_GAP,
                     num=200_001):
    """Resting gap of an equal pair held by the Born wall against van der Waals alone.

    The worst case for the wall (no double-layer help).  For each combination: the stable
    resting gap (largest root of Born + van der Waals below ``born_gap``), its penetration
    ``born_gap - gap`` (m), the unstable root below which van der Waals wins (m), and the
    minimum stiffness 27 A a / (24 d0^3) (N/m) for a resting gap to exist (the linear wall
    against the Derjaguin force A a / (6 d^2)).  Roots are found on a grid of ``num`` gaps
    and refined by Brent's method; nan when the wall cannot hold the pair.
    """
    grid = np.linspace(forces.kernels.GAP_FLOOR, born_gap, num)
    rows = []
    for diameter in diameters:
        radius = diameter / 2
        for stiffness in born_stiffnesses:
            for hamaker in hamaker_constants:
                def total(g, k=stiffness, a_h=hamaker, r=radius):
                    return (forces.van_der_waals_force(g, r, r, a_h)
                            + forces.born_force(g, born_gap, k))

                values = total(grid)
                crossings = np.flatnonzero(np.diff(np.sign(values)) != 0)
                roots = [optimize.brentq(total, grid[i], grid[i + 1], xtol=1e-16)
                         for i in crossings]
                stable = roots[-1] if roots else np.nan
                unstable = roots[-2] if len(roots) > 1 else np.nan
                rows.append({
                    "diameter": diameter, "born_stiffness": stiffness,
                    "hamaker_constant": hamaker, "gap": stable,
                    "penetration": born_gap - stable, "unstable_gap": unstable,
                    "minimum_stiffness": 27 * hamaker * (radius / 2) / (24 * born_gap**3),
                })
    return pd.DataFrame(rows)


def write_table(table, path):
    """Write ``table`` as CSV to ``path`` atomically (temporary file, then rename)."""
    import os
    from pathlib import Path

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
    table.to_csv(tmp, index=False, float_format="%.10g")
    os.replace(tmp, path)
