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


@pytest.mark.parametrize("r1, r2", [(0.5e-6, 0.5e-6), (0.5e-6, 0.025e-6)])
def test_engine_beta_slope_is_the_derivative_of_the_tapered_factor(r1, r2):
    """claysed.engine.hydro.beta_and_slope: beta with the bits of lubrication_beta, and
    d(1/beta)/dgap in closed form against mpmath's numerical derivative of the tapered
    factor written out here (Honig's fit, C1 smoothstep from 0.8 to 1.0 of the cutoff),
    across the untapered range, the taper and beyond the cutoff."""
    import mpmath as mp

    from claysed.engine.hydro import TAPER_START, beta_and_slope, lubrication_beta

    cutoff = 1e-6
    mp.mp.dps = 30

    def inverse_beta(h):
        u = h * (r1 + r2) / (2 * r1 * r2)
        beta = (6 * u**2 + 13 * u + 2) / (6 * u**2 + 4 * u)
        s = (h - TAPER_START * cutoff) / ((1 - TAPER_START) * cutoff)
        s = min(max(s, mp.mpf(0)), mp.mpf(1))
        return 1 / (1 + (beta - 1) * (1 - s * s * (3 - 2 * s)))

    for gap in (2e-10, 1e-9, 3e-8, 5e-7, 0.85e-6, 0.95e-6, 1.2e-6):
        beta, slope = beta_and_slope(gap, r1, r2, cutoff)
        assert beta == lubrication_beta(gap, r1, r2, cutoff)
        expected = float(mp.diff(inverse_beta, mp.mpf(gap)))
        assert slope == pytest.approx(expected, rel=1e-9, abs=1e-3), gap
    assert beta_and_slope(-1e-9, r1, r2, cutoff)[1] == 0.0  # below the floor beta is constant


def test_member_grouping_is_kept_only_while_the_labels_stay():
    """engine.hydro._members groups the members of each cluster (increasing index) and keeps
    the grouping in the Rigid record while the labels are unchanged: compared with a plain
    Python grouping for a sequence of label arrays, each changed in one place or reused."""
    import numpy as np

    from claysed.engine.hydro import _members
    from claysed.engine.state import new_rigid

    rng = np.random.default_rng(3)
    n = 40
    r = new_rigid(n)
    label = np.arange(n, dtype=np.int64)
    for trial in range(30):
        if trial % 3:  # merge one cluster into another (roots are the smallest member here)
            a, b = sorted(rng.choice(np.unique(label), 2, replace=False))
            label[label == b] = a
        order, first = _members(label, r)
        for c in range(n):
            assert list(order[first[c]:first[c + 1]]) == [i for i in range(n) if label[i] == c]
        assert first[n] == n


def test_work_without_hydrodynamics_arrays_is_refused_when_they_are_needed():
    # state.new_work sizes the hydrodynamics arrays by the run's options: one row when both
    # lubrication and cluster hydrodynamics are off; hydro.begin refuses such a record for
    # a run that needs them rather than read past its arrays
    import numpy as np

    from claysed.engine import hydro, load_config, state

    label = np.arange(50, dtype=np.int64)
    cfg = load_config({"physics": {"brownian": True}, "particles": {"num_particles": 50}})
    p = state.make_params(cfg, 1e-5, 1e-5, inner_gap=1e-8)
    w = state.new_work(label, p)
    assert w.rig.hsig.shape == (1, 3) and w.rig.hrate.shape == (6, 1) and w.rig.fx.size == 50
    hydro.begin(w, p)  # off: accepted
    for option in ("lubrication", "cluster_hydro"):
        with pytest.raises(ValueError, match="without its arrays"):
            hydro.begin(w, p._replace(**{option: True}))
        full = state.new_work(label, p._replace(**{option: True}))
        assert full.rig.hsig.shape == (50, 3) and full.rig_p.hmob.shape == (50, 5)
        hydro.begin(full, p._replace(**{option: True}))
