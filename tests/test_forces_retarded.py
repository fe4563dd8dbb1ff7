"""Tests of the retarded van der Waals law (``van_der_waals_model: retarded``) and the named
Hamaker constants.

The law: U = U_H(d) g(s), g = 1 - s ln(1 + 1/s), s = b d / lambda (b = 5.32,
lambda = 100 nm; Gregory 1981), U_H the exact Hamaker (1937) sphere-sphere energy.  Each
test compares with something computed another way: the formula evaluated here with mpmath
at 40 digits (and its force by mpmath's numerical derivative), Gregory's Derjaguin-limit
closed forms, a 5-point stencil of the kernel's own energy, and the engine's pair law.
"""

from __future__ import annotations

import mpmath
import numpy as np
import pytest

from claysed import constants, forces
from claysed.engine import laws, load_config, state
from claysed.errors import ConfigError
from claysed.forces import kernels

A = constants.KAOLINITE_HAMAKER
B, LAM = 5.32, 1e-7
GAPS = np.logspace(-10, -5, 26)  # 0.1 nm .. 10 um: both sides of the series switch (s = 10)
RADII = [(25e-9, 25e-9), (25e-9, 0.5e-6), (0.5e-6, 0.5e-6), (1e-6, 1e-6)]


def _mp_energy(d, r1, r2):
    """U_H g(s) by mpmath at 40 digits, from the literal Hamaker and Gregory formulas."""
    with mpmath.workdps(40):
        d, r1, r2 = mpmath.mpf(d), mpmath.mpf(r1), mpmath.mpf(r2)
        u = d * (d + 2 * r1 + 2 * r2)
        v = (d + 2 * r1) * (d + 2 * r2)
        hamaker = -mpmath.mpf(A) / 6 * (2 * r1 * r2 / u + 2 * r1 * r2 / v + mpmath.log(u / v))
        s = mpmath.mpf(B) * d / mpmath.mpf(LAM)
        return hamaker * (1 - s * mpmath.log(1 + 1 / s))


@pytest.mark.parametrize("r1,r2", RADII)
def test_retarded_matches_mpmath_closed_form_energy_and_force(r1, r2):
    for d in GAPS:
        u = forces.van_der_waals_energy(d, r1, r2, A, "retarded")
        assert u == pytest.approx(float(_mp_energy(d, r1, r2)), rel=1e-12)
        with mpmath.workdps(40):
            f_ref = -mpmath.diff(lambda x: _mp_energy(x, r1, r2), mpmath.mpf(d))
        assert forces.van_der_waals_force(d, r1, r2, A, "retarded") == pytest.approx(float(f_ref), rel=1e-12)


@pytest.mark.parametrize("r1,r2", RADII)
def test_retarded_force_is_minus_energy_derivative(r1, r2):
    for d in GAPS:
        h = 1e-3 * d
        u = [kernels.van_der_waals_energy(kernels.VDW_RETARDED, d + k * h, r1, r2, A) for k in (-2, -1, 1, 2)]
        numeric = -(u[0] - 8 * u[1] + 8 * u[2] - u[3]) / (12 * h)
        assert kernels.van_der_waals_force(kernels.VDW_RETARDED, d, r1, r2, A) == pytest.approx(numeric, rel=1e-7)


def test_derjaguin_limit_is_gregorys_sphere_sphere_form():
    """For d << r: U -> -(A a/6d) g(s), F -> -(A a/6d^2)/(1 + s) (Gregory 1981), to the
    same relative O(d/r) as the unretarded exact law approaches its Derjaguin limit."""
    r = 1e-3  # 1 mm spheres: d/r <= 1e-4 over 0.1-100 nm
    a = r / 2
    for d in np.logspace(-10, -7, 13):
        s = B * d / LAM
        u_gregory = -A * a / (6 * d) * (1 - s * np.log1p(1 / s))
        f_gregory = -A * a / (6 * d * d) / (1 + s)
        assert forces.van_der_waals_energy(d, r, r, A, "retarded") == pytest.approx(u_gregory, rel=1e-3)
        assert forces.van_der_waals_force(d, r, r, A, "retarded") == pytest.approx(f_gregory, rel=1e-4)


def test_unretarded_limit_at_small_gaps_and_its_leading_correction():
    """F_ret / F_H -> 1 as d -> 0, and 1 - F_ret/F_H = b d / lambda (1 + O(s ln s)): the
    leading correction is 5.3 % at 1 nm, 0.53 % at 0.1 nm."""
    r = 0.5e-6
    previous = 1.0
    for d in (1e-9, 3e-10, 1e-10, 3e-11):
        ratio = forces.van_der_waals_force(d, r, r, A, "retarded") / forces.van_der_waals_force(d, r, r, A)
        deficit = 1.0 - ratio
        assert 0.0 < deficit < previous  # tends to 0 monotonically
        previous = deficit
        s = B * d / LAM
        assert deficit == pytest.approx(s, rel=3 * s * np.log(1 / s) + 0.01)


def test_retardation_weakens_and_far_field_decays_as_d_to_the_minus_7():
    r1, r2 = 25e-9, 0.5e-6
    ratio = (forces.van_der_waals_force(GAPS, r1, r2, A, "retarded")
             / forces.van_der_waals_force(GAPS, r1, r2, A))
    assert np.all((ratio > 0) & (ratio < 1)) and np.all(np.diff(ratio) < 0)
    # Casimir-Polder: U ~ d^-7 when d >> r and d >> lambda; U_H ~ d^-6 there
    far = np.array([1e-3, 2e-3])
    u = forces.van_der_waals_energy(far, r1, r2, A, "retarded")
    slope = np.log(u[1] / u[0]) / np.log(2.0)
    assert slope == pytest.approx(-7.0, abs=0.02)


def test_gap_floor_symmetry_and_numba():
    r1, r2 = 0.3e-6, 70e-9
    at_floor = forces.van_der_waals_force(kernels.GAP_FLOOR, r1, r2, A, "retarded")
    assert kernels.van_der_waals_force(kernels.VDW_RETARDED, -1e-10, r1, r2, A) == at_floor
    assert np.isfinite(at_floor) and at_floor < 0
    for d in (1e-9, 1e-7):
        assert forces.van_der_waals_force(d, r1, r2, A, "retarded") == pytest.approx(
            forces.van_der_waals_force(d, r2, r1, A, "retarded"), rel=1e-14)


def test_engine_pair_law_uses_the_retarded_model():
    config = load_config({"physics": {"van_der_waals_model": "retarded", "ionic_strength": 0.01,
                                      "surface_potential": 0.05}})
    p = state.make_params(config, 1.0, 1.0)
    assert p.vdw_model == kernels.VDW_RETARDED
    lam = 1.0 / p.kappa
    for d in (7e-10, 5e-9, 2e-8, 3e-7):
        expected = forces.net_force(d, 0.5e-6, 25e-9, 0.05, 0.05, lam, A, "hhf", "retarded")
        assert laws.net_pair_force(d, 0.5e-6, 25e-9, 0.05, 0.05, p) == pytest.approx(expected, rel=1e-13)
        expected_u = forces.net_energy(d, 0.5e-6, 25e-9, 0.05, 0.05, lam, A, "hhf", "retarded")
        assert laws.net_pair_energy(d, 0.5e-6, 25e-9, 0.05, 0.05, p) == pytest.approx(expected_u, rel=1e-13)
    unretarded = state.make_params(load_config({}), 1.0, 1.0)
    assert abs(laws.net_pair_force(3e-7, 0.5e-6, 0.5e-6, 0.05, 0.05, p)) < abs(
        laws.net_pair_force(3e-7, 0.5e-6, 0.5e-6, 0.05, 0.05, unretarded))


def test_named_hamaker_constants():
    assert constants.HAMAKER_CONSTANTS["berka_rice_2004"] == 4.7e-20
    config = load_config({"physics": {"hamaker_constant": "berka_rice_2004"}})
    assert config.physics.hamaker_constant == 4.7e-20
    assert load_config({"physics": {"hamaker_constant": "lu2008"}}).physics.hamaker_constant == 3.1e-20
    with pytest.raises(ConfigError, match="physics.hamaker_constant.*berka_rice_2004"):
        load_config({"physics": {"hamaker_constant": "kaolin"}})
    with pytest.raises(ConfigError, match="physics.hamaker_constant"):
        load_config({"physics": {"hamaker_constant": 1e-10}})


def test_forces_cli_and_figure4_table_accept_the_retarded_model(tmp_path):
    import pandas as pd

    from claysed import forcecurves
    from claysed.cli import main

    out = tmp_path / "curve.csv"
    assert main(["forces", "--van-der-waals-model", "retarded", "--gap-min", "1e-9", "--gap-max", "1e-6",
                 "--num", "7", "-o", str(out)]) == 0
    table = pd.read_csv(out, comment="#")
    gaps = table["gap [m]"].to_numpy()
    expected = forces.van_der_waals_force(gaps, 0.5e-6, 0.5e-6, A, "retarded")
    assert table["van_der_waals_force [N]"].to_numpy() == pytest.approx(expected, rel=1e-9)
    fig4 = forcecurves.figure4_table(1e-6, 5e-9, 0.05, A, gaps, van_der_waals_model="retarded")
    vdw = fig4[(fig4["component"] == "van_der_waals") & (fig4["double_layer_model"] == "hhf")]
    assert vdw["force"].to_numpy() == pytest.approx(expected, rel=1e-12)
    assert set(fig4["van_der_waals_model"]) == {"retarded"}
