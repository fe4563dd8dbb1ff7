"""Cluster hydrodynamics (physics.cluster_hydrodynamics: kirkwood_riseman) against exact and
tabulated Stokes-flow results, and in the engine (docs/engine.md, "Hydrodynamics beyond
free draining").

References, each computed or cited here, never taken from the engine:
* Stimson & Jeffery (1926), Proc. R. Soc. A 111, 110: two equal spheres translating along
  their line of centres, drag per sphere lambda(alpha) 6 pi mu a with the series below,
  summed with mpmath; touching is alpha -> 0 (0.64514 at alpha = 0.005; alpha = 1 gives
  0.70245, the tabulated 0.702).
* The Rotne-Prager tensor in closed form for two spheres (Rotne & Prager 1969), written out
  by hand below, for the engine's doublet velocities and Brownian statistics.
* tests/reference/chain_drag.csv: the drag of rigid straight chains of N = 2..8 touching
  spheres, end-on and broadside, computed by the rigid multiblob method (Usabiaga et al.
  2016, CAMCoS 11, 217) in benchmarks/make_chain_drag.py (numpy/scipy only, nothing from
  claysed), converged to 0.03 % (its doublet is Stimson-Jeffery to 0.018 %). Its touching
  doublet broadside, 0.7245 per sphere, is the broadside reference (the 0.716 once quoted
  from memory for Goldman, Cox & Brenner 1966 was never verified and is 1.2 % lower;
  docs/engine.md, "Linear chains").
Rotne-Prager (Kirkwood-Riseman) is a far-field approximation: for a touching doublet it is
4.6 % below Stimson-Jeffery end-on and 4.0 % below the multiblob value broadside, so the
doublet tolerances are 6 % and 5 % (its error at contact, the worst case).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from claysed import constants
from claysed.engine import hydro, load_config, simulate
from engine_helpers import killed_and_resumed
from stimson_jeffery import stimson_jeffery

MU = constants.WATER_VISCOSITY
KT = constants.BOLTZMANN * constants.TEMPERATURE
# drag per sphere / (6 pi mu a) of straight chains of touching spheres (benchmarks/make_chain_drag.py)
CHAIN_DRAG = pd.read_csv(Path(__file__).parent / "reference" / "chain_drag.csv", comment="#").set_index(
    ["num_spheres", "orientation"])




def test_stimson_jeffery_series_gives_its_tabulated_values():
    assert stimson_jeffery(1.0) == pytest.approx(0.702, abs=5e-4)
    assert stimson_jeffery(0.005) == pytest.approx(0.6451, abs=1e-4)


def _drag_ratios(a=0.5e-6):
    mxx, _, myy, _, _, _ = hydro.cluster_mobility(np.array([0.0, 2 * a]), np.zeros(2), np.full(2, a), MU)
    single = 6 * math.pi * MU * a
    return 1 / mxx / single, 1 / myy / single  # along the axis, broadside


def test_touching_doublet_axial_drag_is_stimson_jeffery_within_rotne_prager_error():
    axial, _ = _drag_ratios()
    exact = 2 * stimson_jeffery(0.005)  # 1.2903 single-sphere drags (free draining: 2)
    assert axial == pytest.approx(exact, rel=0.06)
    assert axial == pytest.approx(96 / 13 / 6, rel=1e-12)  # the Rotne-Prager value by hand, 1.2308


def test_touching_doublet_broadside_drag_is_the_multiblob_reference_within_rotne_prager_error():
    _, broadside = _drag_ratios()
    reference = CHAIN_DRAG.loc[(2, "broadside"), "drag_per_sphere"]  # 0.7245 (benchmarks/make_chain_drag.py)
    assert broadside == pytest.approx(2 * reference, rel=0.05)
    assert broadside == pytest.approx(96 / 11.5 / 6, rel=1e-12)  # by hand, 1.3913


def test_single_sphere_is_stokes_and_the_tensor_rotates_with_the_body():
    mxx, mxy, myy, mrr, cx, cy = hydro.cluster_mobility(np.array([1e-6]), np.array([2e-6]), np.array([3e-7]), MU)
    assert (mxx, mxy, myy) == pytest.approx((1 / (6 * math.pi * MU * 3e-7), 0.0, 1 / (6 * math.pi * MU * 3e-7)))
    assert mrr == pytest.approx(1 / (8 * math.pi * MU * 3e-7**3)) and (cx, cy) == pytest.approx((1e-6, 2e-6))
    # an asymmetric three-member cluster: rotating the body rotates M and its centre
    x, y, a = np.array([0.0, 1.6e-6, 1.6e-6]), np.array([0.0, 0.0, 1.3e-6]), np.array([5e-7, 1.1e-6, 2e-7])
    m0 = hydro.cluster_mobility(x, y, a, MU)
    th = 0.7
    c, s = math.cos(th), math.sin(th)
    m1 = hydro.cluster_mobility(c * x - s * y, s * x + c * y, a, MU)
    rot = np.array([[c, -s], [s, c]])
    tt0 = np.array([[m0[0], m0[1]], [m0[1], m0[2]]])
    assert np.allclose(rot @ tt0 @ rot.T, [[m1[0], m1[1]], [m1[1], m1[2]]], rtol=1e-10, atol=1e-10 * m0[0])
    assert m1[3] == pytest.approx(m0[3], rel=1e-10)
    assert np.allclose(rot @ [m0[4], m0[5]], [m1[4], m1[5]], atol=1e-16)


def _chain_drag(n, a=0.5e-6):
    """The engine's drag per sphere over 6 pi mu a of n touching spheres in a row along x:
    end-on (along the row) and broadside (across it, in the plane)."""
    mxx, _, myy, _, _, _ = hydro.cluster_mobility(2 * a * np.arange(n), np.zeros(n), np.full(n, a), MU)
    single = 6 * math.pi * MU * a
    return {"end_on": 1 / mxx / single / n, "broadside": 1 / myy / single / n}


def _rotne_prager_pair(i, j, n):
    """Pair mobility of touching unit spheres i and j of a row of n (viscosity 1, centres
    r = 2 |i - j| apart), along and across the row, over the self mobility 1 / 6 pi: the
    Rotne-Prager closed form 6 pi / 8 pi r (2 - 4/3r^2, 1 + 2/3r^2)."""
    r = 2.0 * abs(i - j)
    return 0.75 / r * (2 - 4 / (3 * r * r)), 0.75 / r * (1 + 2 / (3 * r * r))


def _chain_model(n, pair):
    """Drag per sphere over 6 pi mu a of a row of n touching spheres, Kirkwood-Riseman with
    the pair mobility ``pair(i, j, n)`` -> (along, across) over the self mobility, by hand:
    along and across the row decouple, M f = 1 for each, drag = sum f."""
    out = {}
    for name, comp in (("end_on", 0), ("broadside", 1)):
        mob = np.eye(n)
        for i in range(n):
            for j in range(n):
                if i != j:
                    mob[i, j] = pair(i, j, n)[comp]
        out[name] = np.linalg.solve(mob, np.ones(n)).sum() / n
    return out


# Rotne-Prager's error for touching chains, model / reference - 1 (printed by
# test_rotne_prager_chain_error_is_as_printed below with -s; reference error 0.03 %):
#   N          2       3       4       5       6       7       8
#   end-on  -4.63%  -3.58%  -3.49%  -3.28%  -3.14%  -3.02%  -2.91%
#   broad.  -3.98%  -3.30%  -3.16%  -2.99%  -2.86%  -2.75%  -2.66%
# Rotne-Prager, a far-field model, misses the near field of touching spheres and
# under-predicts their drag at every N here, most for the doublet (the 4.6 % against
# Stimson-Jeffery above); the deficit shrinks slowly with N. Bound: a deficit between 2 % and
# 5 % for every N and orientation (margins 0.37 and 0.66 points, 12-22 times the reference
# error). Wrong models
# and where they leave the band (see test_wrong_chain_models_leave_the_rotne_prager_band):
#   free draining (drag 1 per sphere)          +38 % to +210 %, every row
#   Oseen (no a^2 term)                        end-on -17 % to +0.7 % (in the band only at N = 3),
#                                              broadside +0.4 % to +2.2 %, every row
#   RP with the a^2 term 3 times too large     end-on +12 % to +13 %, broadside -10 % to -12 %
#   RP, the first pair (0, 1) dropped          +6 % to +55 %, every row and orientation
#   RP, the end pair (0, N - 1) dropped        end-on +0.2 % to +55 %, every row; broadside -1.4 % at N = 8
#   RP cut off beyond next neighbours (r > 4a) N >= 4: +2.8 % to +29 % (N = 2, 3 unchanged)
RP_DEFICIT = (0.02, 0.05)


def _deficits(model):
    """model(n) -> {"end_on": .., "broadside": ..}: its drag over the reference's, minus 1."""
    return {(n, o): model(n)[o] / CHAIN_DRAG.loc[(n, o), "drag_per_sphere"] - 1
            for n in range(2, 9) for o in ("end_on", "broadside")}


def _in_band(deficits):
    return all(-RP_DEFICIT[1] <= d <= -RP_DEFICIT[0] for d in deficits.values())


def test_reference_chain_table_is_converged_and_its_doublet_is_stimson_jeffery():
    assert set(CHAIN_DRAG.index) == {(n, o) for n in range(2, 9) for o in ("end_on", "broadside")}
    assert (CHAIN_DRAG["error"] / CHAIN_DRAG["drag_per_sphere"] < 5e-4).all()  # converged to < 0.05 %
    row = CHAIN_DRAG.loc[(2, "end_on")]
    assert abs(row["drag_per_sphere"] - stimson_jeffery(0.005)) <= row["error"]  # 0.645258 +- 1.7e-4 vs 0.645143
    # the drag per sphere falls with N, and broadside stays above end-on
    for o in ("end_on", "broadside"):
        assert (np.diff(CHAIN_DRAG.xs(o, level="orientation")["drag_per_sphere"]) < 0).all()
    drag = CHAIN_DRAG["drag_per_sphere"]
    assert (drag.xs("broadside", level=1) > drag.xs("end_on", level=1)).all()


def test_rotne_prager_chain_error_is_as_printed():
    deficits = _deficits(_chain_drag)
    for o in ("end_on", "broadside"):
        print(o, " ".join(f"{deficits[n, o]:+.2%}" for n in range(2, 9)))
    assert _chain_model(2, _rotne_prager_pair)["end_on"] == pytest.approx(96 / 13 / 12, rel=1e-12)
    assert deficits[2, "end_on"] == pytest.approx(-0.0463, abs=5e-5)
    assert deficits[8, "broadside"] == pytest.approx(-0.0266, abs=5e-5)


def test_kirkwood_riseman_chains_are_within_the_rotne_prager_band_of_the_reference():
    assert _in_band(_deficits(_chain_drag))
    # the engine's chains are the by-hand Rotne-Prager model (_chain_model), so each wrong
    # model of the next test differs from the engine in the one way it names
    for n in range(2, 9):
        hand = _chain_model(n, _rotne_prager_pair)
        assert _chain_drag(n) == pytest.approx(hand, rel=1e-12)


def _scaled_a2(i, j, n):  # the a^2 / r^2 terms three times too large
    r = 2.0 * abs(i - j)
    return 0.75 / r * (2 - 4 / (r * r)), 0.75 / r * (1 + 2 / (r * r))


WRONG_CHAIN_MODELS = {
    "free draining": lambda i, j, n: (0.0, 0.0),
    "Oseen (no a^2 term)": lambda i, j, n: (0.75 / abs(i - j), 0.375 / abs(i - j)),
    "a^2 term 3 times too large": _scaled_a2,
    "first pair dropped": lambda i, j, n: (0.0, 0.0) if {i, j} == {0, 1} else _rotne_prager_pair(i, j, n),
    "end pair dropped": lambda i, j, n: (0.0, 0.0) if {i, j} == {0, n - 1} else _rotne_prager_pair(i, j, n),
    "cut off beyond next neighbours": lambda i, j, n: _rotne_prager_pair(i, j, n) if abs(i - j) <= 2 else (0.0, 0.0),
}


@pytest.mark.parametrize("name", WRONG_CHAIN_MODELS)
def test_wrong_chain_models_leave_the_rotne_prager_band(name):
    deficits = _deficits(lambda n: _chain_model(n, WRONG_CHAIN_MODELS[name]))
    print(name, {k: f"{v:+.2%}" for k, v in deficits.items() if not -RP_DEFICIT[1] <= v <= -RP_DEFICIT[0]})
    assert not _in_band(deficits)


def _rp_two_sphere(a, r):
    """Rotne-Prager self and pair mobilities of two equal spheres r apart, along and
    across their line of centres (closed form)."""
    self_m = 1 / (6 * math.pi * MU * a)
    along = 1 / (8 * math.pi * MU * r) * (2 - 4 * a**2 / (3 * r**2))
    across = 1 / (8 * math.pi * MU * r) * (1 + 2 * a**2 / (3 * r**2))
    return self_m, along, across


def _doublets(tmp_path, k, d, width, height, angle=0.0):
    """k doublets of touching d spheres (0.7 nm apart, bonded at the first step by a strong
    van der Waals attraction as in tests/test_brownian.py), on a grid, axes at ``angle``."""
    xc = (np.arange(k) % 20 + 0.5) * width / 20
    yc = 20e-6 + (np.arange(k) // 20) * 20e-6
    half = 0.5 * d + 0.35e-9
    x = np.column_stack([xc - half * math.cos(angle), xc + half * math.cos(angle)]).ravel()
    y = np.column_stack([yc - half * math.sin(angle), yc + half * math.sin(angle)]).ravel()
    path = tmp_path / "doublets.csv"
    pd.DataFrame({"x": x, "y": y, "diameter": np.full(2 * k, d)}).to_csv(path, index=False)
    return {"physics": {"double_layer_model": "none", "hamaker_constant": 1e-18, "born_stiffness": 1e4,
                        "cluster_hydrodynamics": "kirkwood_riseman"},
            "particles": {"num_particles": 2 * k, "diameter_min": d, "diameter_max": d, "min_initial_gap": 0.0,
                          "initial_state_csv": str(path)},
            "domain": {"box_width": width, "box_height": height}}


def test_horizontal_doublet_settles_with_its_broadside_mobility(tmp_path):
    # deterministic mode: a horizontal touching doublet falls broadside at 2 W M_perp,
    # M_perp = (mu_11 + mu_12,perp) / 2 (equal forces on equal spheres), not W / zeta
    d = 1e-6
    raw = _doublets(tmp_path, 1, d, 200e-6, 60e-6)
    raw["numerics"] = {"duration": 0.5, "frame_interval": 0.1}
    traj = simulate(load_config(raw), progress=False)
    assert traj.aggregate_id[-1].tolist() == [0, 0]
    gap = math.hypot(traj.x[-1, 1] - traj.x[-1, 0], traj.y[-1, 1] - traj.y[-1, 0])
    self_m, _, across = _rp_two_sphere(0.5 * d, gap)
    weight = (constants.KAOLINITE_DENSITY - constants.WATER_DENSITY) * constants.STANDARD_GRAVITY * math.pi * d**3 / 6
    expected = weight * (self_m + across)  # 2 W (mu_11 + mu_12) / 2
    speed = -(traj.y[-1] - traj.y[1]).mean() / (traj.times[-1] - traj.times[1])
    assert speed == pytest.approx(expected, rel=1e-6)
    assert speed / (weight / (3 * math.pi * MU * d)) == pytest.approx(2 / 1.391, rel=0.01)  # 44 % faster than free draining


def test_brownian_doublets_diffuse_with_their_kirkwood_riseman_mobility(tmp_path):
    # 200 touching 1 um doublets in Brownian mode: the in-plane MSD of a member-midpoint is
    # 2 kT tr(M_tt) t, the orientation angle's 2 kT M_rr t, with M from the two-sphere
    # Rotne-Prager tensor by hand (fluctuation-dissipation with the same tensor)
    d, k, width = 1e-6, 200, 400e-6
    raw = _doublets(tmp_path, k, d, width, 300e-6)
    raw["physics"].update({"brownian": True, "gravity": 0.0})
    raw["numerics"] = {"brownian_time_step": 1e-5, "duration": 0.2, "frame_interval": 2e-3}
    traj = simulate(load_config(raw), progress=False)
    assert (traj.aggregate_id[1] == np.repeat(np.arange(0, 2 * k, 2), 2)).all()
    dx = traj.x[:, 1::2] - traj.x[:, ::2]
    dx -= width * np.round(dx / width)
    dy = traj.y[:, 1::2] - traj.y[:, ::2]
    a, r = 0.5 * d, float(np.hypot(dx[1], dy[1]).mean())
    self_m, along, across = _rp_two_sphere(a, r)
    trace = 0.5 * (self_m + along) + 0.5 * (self_m + across)
    rot_resistance = 2 * (0.5 * r) ** 2 / (self_m - across) + 2 * math.pi * MU * d**3
    lag, tau = 10, 10 * 2e-3
    theta = np.unwrap(np.arctan2(dy, dx), axis=0)[1:]
    per = ((theta[lag:] - theta[:-lag]) ** 2).mean(axis=0) / (2 * KT / rot_resistance * tau)
    ratio, sem = per.mean(), per.std() / np.sqrt(k)
    assert sem < 0.03 and abs(ratio - 1) < 4 * sem, (ratio, sem)
    mx = traj.x[:, ::2] + 0.5 * dx  # the midpoint: the centre of mobility of a symmetric doublet
    step = np.diff(mx, axis=0)
    step -= width * np.round(step / width)
    mx = mx[0] + np.concatenate([np.zeros((1, k)), np.cumsum(step, axis=0)])
    my = traj.y[:, ::2] + 0.5 * dy
    sq = (mx[1 + lag:] - mx[1:-lag]) ** 2 + (my[1 + lag:] - my[1:-lag]) ** 2
    per = sq.mean(axis=0) / (2 * KT * trace * tau)
    ratio, sem = per.mean(), per.std() / np.sqrt(k)
    assert sem < 0.03 and abs(ratio - 1) < 4 * sem, (ratio, sem)


HYDRO = {"lubrication": "honig", "cluster_hydrodynamics": "kirkwood_riseman"}


@pytest.mark.parametrize("brownian", [False, True])
def test_hydrodynamics_runs_are_bit_identical_for_any_chunking_and_after_resume(tmp_path, monkeypatch, brownian):
    # 300 particles of the paper's sizes at 1 M (clusters form within the run), both
    # options on: the lubrication sweep and the tensors are serial and recomputed at each
    # integrator call, so 1 and 3 row chunks, and a run killed between frames and resumed,
    # give the same bits
    from claysed.engine import brownian as brownian_mode
    from claysed.engine import heun, pairs, run

    monkeypatch.setattr(run, "force_chunks", lambda n, threads: pairs.chunk_bounds(n, threads))
    cfg = load_config({"physics": {"brownian": brownian, "ionic_strength": 1.0, **HYDRO},
                       "particles": {"num_particles": 300},
                       "numerics": {"duration": 0.05 if brownian else 0.25, "frame_interval": 0.01 if brownian else 0.05,
                                    "checkpoint_interval": 1e-6}})
    whole = simulate(cfg, progress=False, threads=1)
    assert whole.counters["primary_bonds"] > 0 and np.unique(whole.aggregate_id[-1]).size < 300
    runs = [simulate(cfg, progress=False, threads=3)]
    module = brownian_mode if brownian else heun
    runs.append(killed_and_resumed(cfg, tmp_path / "run.checkpoint.npz", monkeypatch, module))
    for other in runs:
        for name in ("x", "y", "aggregate_id", "bond_time"):
            assert np.array_equal(getattr(whole, name), getattr(other, name), equal_nan=True), name
        assert other.counters == whole.counters


def test_member_mobility_bounds_follow_the_body_as_it_turns(tmp_path):
    # Each member's mobility bound (the stiffness bound, the pair loop and the Brownian
    # bridge read it) is the largest g^T M g over in-plane directions n, g = (n, rho x n),
    # rho the member's centre from the centre of mobility.  The engine computes it when a
    # cluster's tensor is stored and keeps it while the rigid body turns (the bound is the
    # same in every frame).  Here it is recomputed from scratch at the turned positions: M
    # from cluster_mobility there, the maximum over 7,200 directions (grid error ~1e-7).
    from claysed.engine import clusters, run
    from claysed.engine.initial import make_initial_state

    radii = np.array([150e-9, 250e-9, 100e-9])
    x = 10e-6 + np.array([0.0, 400.7e-9, -20e-9])
    y = 10e-6 + np.array([0.0, 0.0, 250.7e-9])
    path = tmp_path / "trimer.csv"
    pd.DataFrame({"x": x, "y": y, "diameter": 2 * radii}).to_csv(path, index=False)
    cfg = load_config({"physics": {"cluster_hydrodynamics": "kirkwood_riseman"},
                       "particles": {"num_particles": 3, "diameter_min": 200e-9, "diameter_max": 500e-9,
                                     "min_initial_gap": 0.0, "initial_state_csv": str(path)},
                       "domain": {"box_width": 40e-6, "box_height": 40e-6}})
    initial = make_initial_state(cfg)
    p, b, w, _ = run._setup(cfg, initial, x.copy(), y.copy(), np.zeros(3, np.int64), np.ones(3, np.bool_),
                            np.full(3, np.nan))
    hydro.begin(w, p)
    r = w.rig
    clusters.cluster_geometry(b, b.x, b.y, r, False)  # stores the tensor in this frame
    stored = r.hbody[0].copy()
    theta = np.linspace(0.0, 2 * np.pi, 7200, endpoint=False)
    n = np.stack([np.cos(theta), np.sin(theta)])
    for angle in (0.0, 0.7, 2.9, -1.3):
        c, s = math.cos(angle), math.sin(angle)
        b.x[:] = x[0] + c * (x - x[0]) - s * (y - y[0])
        b.y[:] = y[0] + s * (x - x[0]) + c * (y - y[0])
        clusters.cluster_geometry(b, b.x, b.y, r, False)
        np.testing.assert_array_equal(r.hbody[0], stored)  # turned, not stored again
        mxx, mxy, myy, mrr, cx, cy = hydro.cluster_mobility(b.x.copy(), b.y.copy(), radii, MU)
        for k in range(3):
            rx, ry = b.x[k] - cx, b.y[k] - cy
            cross = rx * n[1] - ry * n[0]
            bound = (mxx * n[0] ** 2 + 2 * mxy * n[0] * n[1] + myy * n[1] ** 2 + mrr * cross**2).max()
            assert r.mobility[k] == pytest.approx(bound, rel=1e-6), (angle, k)
