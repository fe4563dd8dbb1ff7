"""Tests of the pair-force laws (claysed.forces and claysed.forces.kernels).

Each test compares against something computed another way: mpmath reference values of the
literal printed formulas (tests/reference/), a numerical derivative of the energy, a
closed-form limit, or a symmetry.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numba
import numpy as np
import pytest

from claysed import constants
from claysed import forces
from claysed.errors import ConfigError
from claysed.forces import kernels

REFERENCE = Path(__file__).parent / "reference" / "forces_reference.csv"
EPS = constants.VACUUM_PERMITTIVITY * constants.WATER_RELATIVE_PERMITTIVITY
VT = constants.BOLTZMANN * constants.TEMPERATURE / constants.ELEMENTARY_CHARGE
A = constants.KAOLINITE_HAMAKER

GAPS = np.logspace(-10, -6, 41)  # 0.1 nm .. 1 um
RADII = [(25e-9, 25e-9), (25e-9, 1e-6), (0.5e-6, 0.5e-6), (1e-6, 1e-6), (0.3e-6, 70e-9)]
POTENTIALS = [(0.05, 0.05), (0.025, 0.2), (-0.25, -0.1), (0.15, 0.15)]
KAPPAS = [1 / 9.61e-9, 1 / 3.04e-9, 1 / 0.304e-9]
DL_CODES = {
    "hhf": kernels.DL_HHF_CONSTANT_POTENTIAL,
    "paper_eq1": kernels.DL_CONSTANT_CHARGE_PAPER_EQ1,
    "lsa": kernels.DL_LSA,
}


# --- reference values (mpmath, literal formulas) -----------------------------------------------
def _reference_rows():
    with REFERENCE.open() as handle:
        lines = [line for line in handle if not line.startswith("#")]
    return list(csv.DictReader(lines))


def _kernel_value(row):
    f = {k: float(row[k]) for k in row if k not in ("law", "quantity")}
    if row["law"] in DL_CODES:
        fn = kernels.double_layer_force if row["quantity"] == "force" else kernels.double_layer_energy
        return fn(DL_CODES[row["law"]], f["gap"], f["radius1"], f["radius2"], f["potential1"],
                  f["potential2"], f["kappa"], f["epsilon"], f["thermal_voltage"])
    code = kernels.VDW_HAMAKER if row["law"] == "hamaker" else kernels.VDW_PAPER_EQ2
    fn = kernels.van_der_waals_force if row["quantity"] == "force" else kernels.van_der_waals_energy
    return fn(code, f["gap"], f["radius1"], f["radius2"], f["hamaker"])


def test_reference_file_covers_every_law():
    rows = _reference_rows()
    laws = {(r["law"], r["quantity"]) for r in rows}
    assert laws == {(law, q) for law in ("hhf", "paper_eq1", "lsa", "hamaker")
                    for q in ("force", "energy")} | {("paper_eq2", "force")}
    assert len(rows) > 900


def test_kernels_match_mpmath_reference():
    """Kernels agree with 50-digit evaluations of the literal formulas to 1e-10 (relative)."""
    worst = 0.0
    for row in _reference_rows():
        expected = float(row["value"])
        got = _kernel_value(row)
        if abs(expected) < 1e-290:  # underflows in double precision
            assert abs(got) < 1e-290, row
            continue
        err = abs(got - expected) / abs(expected)
        worst = max(worst, err)
        assert err < 1e-10, (row, got)
    assert worst > 0.0  # the comparison ran on real numbers


def test_python_edge_matches_kernels():
    """The NumPy edge and a direct kernel call give identical results (same formula)."""
    gap = GAPS
    for name, code in DL_CODES.items():
        edge = forces.double_layer_force(gap, 0.3e-6, 70e-9, 0.1, 0.04, 3.04e-9, model=name)
        direct = [kernels.double_layer_force(code, g, 0.3e-6, 70e-9, 0.1, 0.04, 1 / 3.04e-9,
                                             EPS, VT) for g in gap]
        np.testing.assert_allclose(edge, direct, rtol=1e-15, atol=0)
    edge = forces.van_der_waals_energy(gap, 0.3e-6, 70e-9, A)
    direct = [kernels.van_der_waals_energy(kernels.VDW_HAMAKER, g, 0.3e-6, 70e-9, A) for g in gap]
    np.testing.assert_allclose(edge, direct, rtol=1e-15, atol=0)


# --- F = -dU/dd --------------------------------------------------------------------------------
def _five_point_derivative(fn, d, h):
    return (-fn(d + 2 * h) + 8 * fn(d + h) - 8 * fn(d - h) + fn(d - 2 * h)) / (12 * h)


DERIVATIVE_RTOL = 1e-7  # 5-point stencil, h = 1e-3 * min(d, 1/kappa): truncation ~1e-12


@pytest.mark.parametrize("law", list(DL_CODES))
def test_double_layer_force_is_minus_energy_derivative(law):
    code = DL_CODES[law]
    checked = 0
    for (r1, r2), (p1, p2), kappa in zip(*_cycle(RADII, POTENTIALS, KAPPAS)):
        for d in GAPS:
            h = 1e-3 * min(d, 1 / kappa)

            def energy(s):
                return kernels.double_layer_energy(code, s, r1, r2, p1, p2, kappa, EPS, VT)

            if abs(energy(d)) < 1e-280:  # exp(-kappa d) underflowed: nothing to compare
                continue
            force = kernels.double_layer_force(code, d, r1, r2, p1, p2, kappa, EPS, VT)
            numeric = -_five_point_derivative(energy, d, h)
            # scale: magnitude of the largest term (the hhf force changes sign for psi1 != psi2)
            x = math.exp(-kappa * d)
            scale = math.pi * EPS * kappa * r1 * r2 / (r1 + r2) * x * (
                (p1 + p2) ** 2 / (1 + x) + (p1 - p2) ** 2 / (-math.expm1(-kappa * d)))
            assert abs(numeric - force) <= DERIVATIVE_RTOL * max(abs(force), scale), (
                law, d, r1, r2, p1, p2, kappa, force, numeric)
            checked += 1
    assert checked > 300


def _cycle(*lists):
    """All combinations of the lists, as parallel tuples."""
    import itertools

    combos = list(itertools.product(*lists))
    return tuple(zip(*combos))


@pytest.mark.parametrize("r1, r2", RADII)
def test_hamaker_force_is_minus_energy_derivative(r1, r2):
    """Includes large d/r, where the energy needs its series form to keep 1e-7 accuracy."""
    for d in GAPS:
        h = 1e-3 * d

        def energy(s):
            return kernels.van_der_waals_energy(kernels.VDW_HAMAKER, s, r1, r2, A)

        force = kernels.van_der_waals_force(kernels.VDW_HAMAKER, d, r1, r2, A)
        numeric = -_five_point_derivative(energy, d, h)
        assert numeric == pytest.approx(force, rel=DERIVATIVE_RTOL), (d, r1, r2)


def test_born_force_is_minus_energy_derivative():
    for d in np.linspace(-3e-10, 8e-10, 23):
        h = 1e-13
        if abs(d - forces.BORN_GAP) < 3 * h:
            continue  # the kink
        numeric = -_five_point_derivative(
            lambda s: kernels.born_energy(s, forces.BORN_GAP, 100.0), d, h)
        assert numeric == pytest.approx(kernels.born_force(d, forces.BORN_GAP, 100.0),
                                        rel=1e-6, abs=1e-15)


# --- limits and closed forms -------------------------------------------------------------------
@pytest.mark.parametrize("r1, r2", RADII)
def test_hamaker_derjaguin_limit(r1, r2):
    """F -> -A a / (6 d^2) as d/a -> 0; the relative deviation shrinks linearly with d."""
    a = r1 * r2 / (r1 + r2)
    deviations = []
    for d in (1e-10, 1e-11 * 3, 1e-11):
        derjaguin = -A * a / (6 * d**2)
        f = kernels.van_der_waals_force(kernels.VDW_HAMAKER, d, r1, r2, A)
        deviations.append(abs(f / derjaguin - 1))
    assert deviations[0] < 3 * 1e-10 / a
    assert deviations[2] < deviations[1] < deviations[0]


def test_hamaker_far_field_and_paper_eq2_misprint():
    """Exact law decays as d^-7; the printed Eq. 2 as d^-2 (76x too large at 50 nm, 25 nm)."""
    r = 25e-9
    d = 1e-3
    far = -(32.0 / 3.0) * A * r**6 / d**7
    assert kernels.van_der_waals_force(kernels.VDW_HAMAKER, d, r, r, A) == pytest.approx(far, rel=1e-4)
    printed_far = -A * 2 * r / (3 * d**2)
    assert kernels.van_der_waals_force(kernels.VDW_PAPER_EQ2, d, r, r, A) == pytest.approx(
        printed_far, rel=1e-4)
    ratio = forces.van_der_waals_force(50e-9, r, r, A, model="paper_eq2") / forces.van_der_waals_force(
        50e-9, r, r, A)
    assert 70 < ratio < 80
    # at sub-nm gaps the two agree (the misprinted terms are subdominant there)
    near = forces.van_der_waals_force(1e-10, r, r, A, model="paper_eq2") / forces.van_der_waals_force(
        1e-10, r, r, A)
    assert near == pytest.approx(1.0, rel=1e-3)


@pytest.mark.parametrize("kappa", KAPPAS)
@pytest.mark.parametrize("r1, r2", RADII)
def test_hhf_equal_potential_closed_form(kappa, r1, r2):
    """psi1 = psi2: F = 4 pi eps kappa a psi^2 x / (1 + x) (Hogg et al. 1966)."""
    psi = 0.1
    a = r1 * r2 / (r1 + r2)
    for d in GAPS:
        x = math.exp(-kappa * d)
        closed = 4 * math.pi * EPS * kappa * a * psi**2 * x / (1 + x)
        got = kernels.double_layer_force(kernels.DL_HHF_CONSTANT_POTENTIAL, d, r1, r2, psi, psi,
                                         kappa, EPS, VT)
        # abs: beyond kappa d = 600 the kernel returns exactly 0 (no subnormals), < 1e-260 N
        assert got == pytest.approx(closed, rel=1e-13, abs=1e-250)


def test_constant_charge_diverges_at_contact_constant_potential_does_not():
    kappa, r, psi = 1 / 9.61e-9, 0.5e-6, 0.05
    f = {
        code: [kernels.double_layer_force(code, d, r, r, psi, psi, kappa, EPS, VT)
               for d in (1e-9, 1e-10, 1e-11)]
        for code in (kernels.DL_HHF_CONSTANT_POTENTIAL, kernels.DL_CONSTANT_CHARGE_PAPER_EQ1)
    }
    cp, cc = f[kernels.DL_HHF_CONSTANT_POTENTIAL], f[kernels.DL_CONSTANT_CHARGE_PAPER_EQ1]
    # constant potential: finite limit 2 pi eps kappa a psi^2
    limit = 2 * math.pi * EPS * kappa * (r / 2) * psi**2
    assert cp[2] == pytest.approx(limit, rel=1e-2)
    assert cp[1] / cp[2] == pytest.approx(1.0, rel=1e-2)
    # constant charge: ~ 1/d, i.e. x10 per decade of gap
    assert cc[1] / cc[0] == pytest.approx(10.0, rel=0.05)
    assert cc[2] / cc[1] == pytest.approx(10.0, rel=0.01)
    # at 1 mM, 0.6 nm the printed (constant-charge) force is (1+x)/(1-x) = 32x the HHF one
    ratio = forces.double_layer_force(6e-10, r, r, psi, psi, 9.61e-9, "paper_eq1") / \
        forces.double_layer_force(6e-10, r, r, psi, psi, 9.61e-9, "hhf")
    assert ratio == pytest.approx(32.0, rel=0.01)


def test_lsa_saturates_at_4kT_over_e():
    kappa, r, d = 1 / 3.04e-9, 0.5e-6, 2e-9
    saturated = 64 * math.pi * EPS * kappa * (r / 2) * VT**2 * math.exp(-kappa * d)
    values = [kernels.double_layer_force(kernels.DL_LSA, d, r, r, p, p, kappa, EPS, VT)
              for p in (0.05, 0.1, 0.2, 0.5, 1.0)]
    assert all(v < saturated for v in values)
    assert np.all(np.diff(values) > 0)
    assert values[-1] == pytest.approx(saturated, rel=1e-6)
    # the effective potential 4kT/e: 0.5 V and 1 V are already indistinguishable
    assert values[-2] == pytest.approx(values[-1], rel=1e-6)
    # low potential: tanh(y) ~ y, so LSA -> 4 pi eps kappa a psi^2 x = HHF far field
    p = 1e-4
    low = kernels.double_layer_force(kernels.DL_LSA, 10e-9, r, r, p, p, kappa, EPS, VT)
    assert low == pytest.approx(4 * math.pi * EPS * kappa * (r / 2) * p**2 * math.exp(-kappa * 10e-9),
                                rel=1e-6)


@pytest.mark.parametrize("code", list(DL_CODES.values()))
def test_double_layer_symmetric_in_the_two_spheres(code):
    for (r1, r2), (p1, p2), kappa in zip(*_cycle(RADII, POTENTIALS, KAPPAS)):
        for d in GAPS[::5]:
            for fn in (kernels.double_layer_force, kernels.double_layer_energy):
                a = fn(code, d, r1, r2, p1, p2, kappa, EPS, VT)
                b = fn(code, d, r2, r1, p2, p1, kappa, EPS, VT)
                assert a == pytest.approx(b, rel=1e-14, abs=1e-300)


@pytest.mark.parametrize("r1, r2", RADII)
def test_van_der_waals_symmetric_in_the_two_spheres(r1, r2):
    for code in (kernels.VDW_HAMAKER, kernels.VDW_PAPER_EQ2):
        for d in GAPS:
            assert kernels.van_der_waals_force(code, d, r1, r2, A) == pytest.approx(
                kernels.van_der_waals_force(code, d, r2, r1, A), rel=1e-14)
    for d in GAPS:
        assert kernels.van_der_waals_energy(kernels.VDW_HAMAKER, d, r1, r2, A) == pytest.approx(
            kernels.van_der_waals_energy(kernels.VDW_HAMAKER, d, r2, r1, A), rel=1e-14)


def test_signs_and_zero_at_large_gap():
    r, kappa = 0.5e-6, 1 / 3.04e-9
    assert kernels.double_layer_force(1, 1e-9, r, r, 0.1, 0.1, kappa, EPS, VT) > 0
    assert kernels.van_der_waals_force(1, 1e-9, r, r, A) < 0
    assert kernels.van_der_waals_energy(1, 1e-9, r, r, A) < 0
    assert kernels.double_layer_energy(1, 1e-5, r, r, 0.1, 0.1, kappa, EPS, VT) == 0.0
    assert kernels.double_layer_force(kernels.DL_NONE, 1e-9, r, r, 0.1, 0.1, kappa, EPS, VT) == 0
    assert kernels.van_der_waals_force(kernels.VDW_NONE, 1e-9, r, r, A) == 0
    assert math.isnan(kernels.van_der_waals_energy(kernels.VDW_PAPER_EQ2, 1e-9, r, r, A))


def test_gap_floor_clamps_and_born_stays_linear_in_overlap():
    r, kappa = 0.5e-6, 1 / 3.04e-9
    for gap in (0.0, -1e-10, -1e-7):
        for code in (1, 2, 3):
            f = kernels.double_layer_force(code, gap, r, r, 0.1, 0.05, kappa, EPS, VT)
            u = kernels.double_layer_energy(code, gap, r, r, 0.1, 0.05, kappa, EPS, VT)
            assert math.isfinite(f) and math.isfinite(u)
            assert f == kernels.double_layer_force(code, kernels.GAP_FLOOR, r, r, 0.1, 0.05,
                                                   kappa, EPS, VT)
        for code in (1, 2):
            assert math.isfinite(kernels.van_der_waals_force(code, gap, r, r, A))
        assert math.isfinite(kernels.van_der_waals_energy(1, gap, r, r, A))
        assert kernels.born_force(gap, 6e-10, 100.0) == pytest.approx(100.0 * (6e-10 - gap))
    assert kernels.born_force(6e-10, 6e-10, 100.0) == 0.0
    assert kernels.born_force(1e-9, 6e-10, 100.0) == 0.0


def test_net_force_is_the_sum_and_matches_pair_force_kernel():
    args = (GAPS, 0.5e-6, 25e-9, 0.1, 0.15, 0.961e-9, A)
    total = (np.asarray(forces.double_layer_force(*args[:6])) + forces.van_der_waals_force(
        GAPS, 0.5e-6, 25e-9, A) + forces.born_force(GAPS))
    np.testing.assert_allclose(forces.net_force(*args), total, rtol=1e-15)
    kernel = [kernels.pair_force(g, 0.5e-6, 25e-9, 0.1, 0.15, 1 / 0.961e-9, EPS, VT, A,
                                 forces.BORN_GAP, forces.BORN_STIFFNESS, 1, 1) for g in GAPS]
    np.testing.assert_allclose(forces.net_force(*args), kernel, rtol=1e-14)


# --- called from inside another njit function (as the DEM engine does) -------------------------
@numba.njit
def _engine_like_loop(gaps, r1, r2, psi, kappa, eps, vt, hamaker, dl_model, vdw_model):
    out = np.empty_like(gaps)
    for i in range(gaps.size):
        out[i] = kernels.pair_force(gaps[i], r1, r2, psi, psi, kappa, eps, vt, hamaker,
                                    6e-10, 100.0, dl_model, vdw_model)
    return out


def test_kernels_callable_from_njit():
    gaps = np.linspace(-1e-10, 20e-9, 50)
    for dl_name, vdw_name in (("hhf", "hamaker"), ("lsa", "paper_eq2"), ("paper_eq1", "none")):
        got = _engine_like_loop(gaps, 0.5e-6, 0.5e-6, 0.1, 1 / 3.04e-9, EPS, VT, A,
                                forces.model_code("double_layer", dl_name),
                                forces.model_code("van_der_waals", vdw_name))
        expected = forces.net_force(np.maximum(gaps, 0.0), 0.5e-6, 0.5e-6, 0.1, 0.1, 3.04e-9, A,
                                    dl_name, vdw_name, born_stiffness=100.0)
        # the public edge rejects negative gaps; compare where both are defined
        np.testing.assert_allclose(got[gaps >= 0], expected[gaps >= 0], rtol=1e-14)
        assert np.all(np.isfinite(got))


# --- Stokes drag and settling ------------------------------------------------------------------
def test_stokes_settling():
    rho_s, rho_w, mu, g = 2650.0, 997.0, 0.890e-3, 9.80665
    for diameter in (0.05e-6, 1e-6):
        v = (rho_s - rho_w) * g * diameter**2 / (18 * mu)
        assert forces.stokes_velocity(diameter) == pytest.approx(v, rel=1e-12)
        assert forces.stokes_drag_coefficient(diameter) == pytest.approx(3 * math.pi * mu * diameter)
        assert forces.buoyant_weight(diameter) == pytest.approx(
            (rho_s - rho_w) * g * math.pi * diameter**3 / 6, rel=1e-12)
    assert forces.stokes_velocity(1e-6) == pytest.approx(1.0e-6, rel=0.02)  # ~1 um/s
    assert forces.buoyant_weight(1e-6) == pytest.approx(8.5e-15, rel=0.01)  # 8.5 fN


# --- argument checking -------------------------------------------------------------------------
@pytest.mark.parametrize("call, name", [
    (lambda: forces.double_layer_force(1e-9, 0.0, 1e-6, 0.1, 0.1, 1e-9), "radius1"),
    (lambda: forces.double_layer_force(1e-9, 1e-6, -1e-6, 0.1, 0.1, 1e-9), "radius2"),
    (lambda: forces.double_layer_force(-1e-9, 1e-6, 1e-6, 0.1, 0.1, 1e-9), "gap"),
    (lambda: forces.double_layer_force(1e-9, 1e-6, 1e-6, 0.1, 0.1, 0.0), "debye_length"),
    (lambda: forces.double_layer_force(1e-9, 1e-6, 1e-6, 0.1, 0.1, 1e-9, model="dlvo"),
     "double_layer_model"),
    (lambda: forces.double_layer_energy(1e-9, 1e-6, 1e-6, np.nan, 0.1, 1e-9), "potential1"),
    (lambda: forces.van_der_waals_force([1e-9, -1e-9], 1e-6, 1e-6, A), "gap"),
    (lambda: forces.van_der_waals_force(1e-9, 1e-6, 1e-6, A, model="lifshitz"),
     "van_der_waals_model"),
    (lambda: forces.van_der_waals_energy(1e-9, 1e-6, 1e-6, A, model="paper_eq2"), "paper_eq2"),
    (lambda: forces.van_der_waals_force(1e-9, 1e-6, 0, A), "radius2"),
    (lambda: forces.born_force(1e-10, born_gap=0.0), "born_gap"),
    (lambda: forces.born_force(1e-10, born_stiffness=-1.0), "born_stiffness"),
    (lambda: forces.buoyant_weight(-1e-6), "diameter"),
    (lambda: forces.stokes_drag_coefficient(1e-6, viscosity=0.0), "viscosity"),
    (lambda: forces.model_code("double_layer", "HHF"), "double_layer_model"),
    (lambda: forces.model_code("magnetic", "hhf"), "kind"),
])
def test_bad_arguments_raise_config_error_naming_them(call, name):
    with pytest.raises(ConfigError, match=name):
        call()
    assert issubclass(ConfigError, ValueError)


def test_broadcasting_and_scalar_results():
    assert isinstance(forces.born_force(1e-10), float)
    out = forces.double_layer_force(np.array([[1e-9], [2e-9]]), [25e-9, 0.5e-6, 1e-6],
                                    0.5e-6, 0.1, 0.1, 3.04e-9)
    assert out.shape == (2, 3)


# --- study tables (claysed.forcecurves) --------------------------------------------------------
def test_figure4_parameters_give_no_attraction_at_6_to_10_angstrom():
    from claysed import forcecurves

    gaps = forcecurves.gap_grid(6e-10, 6e-9, 300, "linear")
    table = forcecurves.figure4_table(1e-6, 5e-9, 0.5, 2.2e-20, gaps, ("hhf", "paper_eq1"))
    net = table[table["component"] == "net"]
    assert (net["force"] > 0).all()  # repulsive at every gap outside the Born wall


def test_barrier_is_the_maximum_and_weight_crosses_only_at_low_potential_high_salt():
    from claysed import forcecurves
    from claysed.electrolyte import debye_length

    gaps = forcecurves.gap_grid(6e-10, 1e-6, 500)
    height, where = forcecurves.barrier(1e-6, 0.05, debye_length(0.01), A, gaps)
    dense = np.linspace(max(6e-10, where * 0.5), where * 1.5, 20001)
    brute = forces.net_force(dense, 0.5e-6, 0.5e-6, 0.05, 0.05, debye_length(0.01), A,
                             born_stiffness=0.0).max()
    assert height == pytest.approx(brute, rel=1e-6)
    summary = forcecurves.study_summary([0.001, 1.0], [0.05, 0.25], [1e-6], A, gaps)
    crosses = summary.set_index(["ionic_strength", "surface_potential"])["settling_crosses"]
    assert crosses.to_dict() == {(0.001, 0.05): False, (0.001, 0.25): False,
                                 (1.0, 0.05): True, (1.0, 0.25): False}
    psi = forcecurves.critical_potential(0.01, 1e-6, A, gaps)
    assert forcecurves.barrier(1e-6, psi, debye_length(0.01), A, gaps)[0] == pytest.approx(
        forces.buoyant_weight(1e-6), rel=1e-3)


def test_double_layer_is_exactly_zero_beyond_kappa_d_600_and_normal_below():
    # Beyond kappa d = 600 the kernels return 0 instead of a subnormal (< 1e-260 of contact)
    debye = 1e-9
    for model in ("hhf", "paper_eq1", "lsa"):
        far = forces.double_layer_force(601e-9, 5e-7, 5e-7, 0.05, 0.05, debye, model)
        assert far == 0.0
        assert forces.double_layer_energy(601e-9, 5e-7, 5e-7, 0.05, 0.05, debye, model) == 0.0
        near = forces.double_layer_force(599e-9, 5e-7, 5e-7, 0.05, 0.05, debye, model)
        # closed form of all three laws at large kappa d: prefactor x exp(-kappa d), normal number
        contact = forces.double_layer_force(40e-9, 5e-7, 5e-7, 0.05, 0.05, debye, model)
        assert near > 2.3e-308
        np.testing.assert_allclose(near / contact, np.exp(-(599 - 40)), rtol=1e-9)


def test_force_study_tables_use_the_van_der_waals_model():
    from claysed import forcecurves

    gaps = forcecurves.gap_grid(6e-10, 1e-6, 200, "log")
    args = ([0.1], [0.05], [1e-6], constants.KAOLINITE_HAMAKER, gaps)
    exact = forcecurves.study_summary(*args)
    printed = forcecurves.study_summary(*args, van_der_waals_model="paper_eq2")
    assert exact["van_der_waals_model"].tolist() == ["hamaker"]
    assert printed["van_der_waals_model"].tolist() == ["paper_eq2"]
    # the contact force is the net force at the Born gap: the two laws' difference there
    radius = 5e-7
    expected = (forces.van_der_waals_force(6e-10, radius, radius, constants.KAOLINITE_HAMAKER, model="paper_eq2")
                - forces.van_der_waals_force(6e-10, radius, radius, constants.KAOLINITE_HAMAKER))
    got = printed["contact_force"].iloc[0] - exact["contact_force"].iloc[0]
    np.testing.assert_allclose(got, expected, rtol=1e-9)
    table = forcecurves.figure4_table(1e-6, 1e-9, 0.05, constants.KAOLINITE_HAMAKER, gaps[:5],
                                      van_der_waals_model="paper_eq2")
    vdw = table[(table["component"] == "van_der_waals") & (table["double_layer_model"] == "hhf")]["force"]
    np.testing.assert_allclose(vdw, forces.van_der_waals_force(gaps[:5], radius, radius, constants.KAOLINITE_HAMAKER,
                                                                model="paper_eq2"), rtol=1e-12)
