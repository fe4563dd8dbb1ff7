"""claysed.hydrodynamics.honig_beta against its independent limits."""

from __future__ import annotations

import math

import pytest

from claysed.hydrodynamics import honig_beta


@pytest.mark.parametrize("r1, r2", [(0.5e-6, 0.5e-6), (0.5e-6, 0.025e-6), (0.1e-6, 0.3e-6)])
def test_near_field_is_the_reynolds_lubrication_force(r1, r2):
    """At h -> 0 the approach resistance (zeta1 zeta2/(zeta1+zeta2)) beta equals the
    Reynolds lubrication resistance 6 pi mu (r1 r2/(r1+r2))^2 / h (Jeffrey & Onishi 1984,
    leading term), written here without beta: the viscosity cancels."""
    for h in (1e-10, 1e-9):
        zeta1, zeta2 = 6 * math.pi * r1, 6 * math.pi * r2  # per unit viscosity
        resistance = zeta1 * zeta2 / (zeta1 + zeta2) * honig_beta(h, r1, r2)
        reynolds = 6 * math.pi * (r1 * r2 / (r1 + r2)) ** 2 / h
        # beta = (1 + 5u + O(u^2)) / (2u), u = h/a_h: the first correction is 5u
        u = h * (r1 + r2) / (2 * r1 * r2)
        assert resistance == pytest.approx(reynolds, rel=6 * u)
        assert resistance != pytest.approx(reynolds, rel=4 * u)


def test_far_field_is_free_draining():
    """beta -> 1 + 3 a_h/(2h): free draining far away."""
    a = 0.5e-6
    for h in (1e-4, 1e-3):
        assert honig_beta(h, a, a) - 1 == pytest.approx(1.5 * a / h, rel=1e-2)


def test_monotone_and_floored():
    """beta decreases with the gap and stays finite at and below zero gap."""
    a = 0.5e-6
    gaps = [1e-11 * 2**k for k in range(30)]
    values = [honig_beta(h, a, a) for h in gaps]
    assert all(v1 > v2 for v1, v2 in zip(values, values[1:]))
    assert honig_beta(-1e-9, a, a) == honig_beta(0.0, a, a) == values[0]
    assert math.isfinite(values[0])
