"""Tests of the Fuchs stability ratio and the critical coagulation concentration
(claysed.analysis.stability).

W is compared with tests/reference/stability_reference.csv, made by
tests/reference/make_stability_reference.py: scipy.integrate.quad in the centre distance r,
a separately typed Honig factor and the NumPy force edge (see that script).  Limits: W = 1
exactly with no interaction and no lubrication; W < 1 for pure attraction; W > 1 from the
Honig factor alone.  The CCC against the Derjaguin/LSA closed form where that form holds.
"""

from __future__ import annotations

import csv
import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from claysed import electrolyte
from claysed.analysis import stability as st
from claysed.analysis.energy import PairPhysics
from claysed.engine import load_config

REFERENCE = Path(__file__).parent / "reference" / "stability_reference.csv"


def _physics(**physics):
    return st.pair_physics(load_config({"physics": physics}))


def _rows():
    with REFERENCE.open() as handle:
        return list(csv.DictReader(line for line in handle if not line.startswith("#")))


def test_stability_ratio_matches_the_independent_quadrature():
    rows = _rows()
    assert len(rows) == 40
    for row in rows:
        physics = _physics(double_layer_model=row["double_layer_model"],
                           van_der_waals_model=row["van_der_waals_model"],
                           hamaker_constant=float(row["hamaker_constant"]),
                           ionic_strength=float(row["ionic_strength"]))
        psi = float(row["surface_potential"])
        result = st.stability_ratio(float(row["radius1"]), float(row["radius2"]), psi, psi, physics,
                                    lubrication=row["lubrication"] == "1")
        assert result["log10_stability_ratio"] == pytest.approx(float(row["log10_stability_ratio"]),
                                                                abs=1e-5, rel=1e-9), row


def test_no_interaction_gives_w_exactly_one_and_lubrication_alone_slows():
    none = replace(PairPhysics(), double_layer_model="none", van_der_waals_model="none", born_stiffness=0.0)
    for r1, r2 in [(0.5e-6, 0.5e-6), (0.5e-6, 25e-9)]:
        free = st.stability_ratio(r1, r2, 0.0, 0.0, none, lubrication=False)
        assert free["log10_stability_ratio"] == pytest.approx(0.0, abs=1e-10)
        honig = st.stability_ratio(r1, r2, 0.0, 0.0, none, lubrication=True)
        assert honig["log10_stability_ratio"] > 0.05  # the Honig factor alone slows contact


def test_pure_attraction_gives_w_below_one():
    attraction = replace(_physics(), double_layer_model="none")
    result = st.stability_ratio(0.5e-6, 0.5e-6, 0.05, 0.05, attraction, lubrication=False)
    assert math.isinf(result["barrier_gap"]) and result["log10_stability_ratio"] < -0.05


def test_barrier_dominates_log10_w_and_quadrature_converges():
    result = st.stability_ratio(0.5e-6, 0.5e-6, 0.25, 0.25, _physics(ionic_strength=0.001))
    assert result["relative_change"] < 1e-8
    # log10 W = U_b / (kT ln 10) + log10 of (barrier width x geometry), a few decades
    # against U_b / (kT ln 10) = 9297 here
    assert abs(result["log10_stability_ratio"] - result["barrier_height"] / math.log(10)) < 6


def test_ccc_equals_the_closed_form_in_its_regime():
    """LSA, unretarded Hamaker, 100 µm spheres (Derjaguin), potentials whose CCC puts the
    barrier at kappa h = 1 well outside the Born gap: within 1.5 %."""
    physics = _physics(double_layer_model="lsa")
    for psi in (0.02, 0.05):
        model = st.critical_coagulation_concentration(1e-4, 1e-4, psi, physics)
        closed = float(st.ccc_closed_form(psi, physics.hamaker_constant))
        assert model == pytest.approx(closed, rel=0.015)
        at = st.with_ionic_strength(physics, 0.999 * model)  # just below: a small barrier
        b = st.barrier(1e-4, 1e-4, psi, psi, at)
        assert b.gap / at.debye_length == pytest.approx(1.0, rel=0.02)  # kappa h = 1


def test_closed_form_is_schulze_hardy():
    psi = np.array([0.3, 0.5])  # gamma ~ 1
    ratio = st.ccc_closed_form(psi, 3.1e-20, valence=2) / st.ccc_closed_form(psi, 3.1e-20, valence=1)
    vt = float(electrolyte.thermal_voltage(298.15))
    gamma = np.tanh(np.array([2.0, 1.0])[:, None] * psi / (4 * vt))
    assert ratio == pytest.approx((gamma[0] / gamma[1]) ** 4 / 64, rel=1e-12)
    assert st.ccc_closed_form(0.05, 6.2e-20) == pytest.approx(st.ccc_closed_form(0.05, 3.1e-20) / 4, rel=1e-12)


def test_potential_for_ccc_inverts_the_ccc():
    physics = _physics(double_layer_model="lsa", van_der_waals_model="retarded", hamaker_constant="berka_rice_2004")
    psi = st.potential_for_ccc(st.BERKA_RICE_CCC, 0.5e-6, 25e-9, physics)
    assert 0.01 < psi < 0.2
    assert st.critical_coagulation_concentration(0.5e-6, 25e-9, psi, physics) == pytest.approx(0.085, rel=1e-5)


def test_figures_draw_the_tables():
    import matplotlib.pyplot as plt

    from claysed.figures import stability as figures

    physics = _physics()
    pairs = [(0.5e-6, 25e-9)]
    table = st.stability_map(physics, [0.01, 1.0], [0.05, 0.1], pairs)
    assert len(table) == 8 and set(table["lubrication"]) == {False, True}
    fig = figures.map_figure(table)
    texts = [t.get_text() for ax in fig.axes for t in ax.texts]
    assert f"{table['log10_stability_ratio'].iloc[0]:.3g}" in texts  # the cells show the table's values
    assert "no aggregate definition" in fig._suptitle.get_text()
    plt.close(fig)
    ccc = st.ccc_table(physics, [0.03, 0.05], pairs)
    potentials = st.potential_table(physics, [physics.hamaker_constant], pairs)
    fig = figures.ccc_figure(ccc, potentials, st.BERKA_RICE_CCC)
    ax = fig.axes[0]
    assert ax.get_yscale() == "log" and "critical coagulation concentration" in ax.get_ylabel()
    plt.close(fig)
