"""Threads and the fixed-step pass.

* The pair-force loop runs in row chunks, one per thread (``claysed.engine.run.force_chunks``).
  Each particle's force is summed by one thread in a fixed order, so a trajectory must be
  bit-identical for every chunking, in the production method (bonds, captures, deposition)
  and in the fixed-step mode.
* The fixed-step benchmark mode moves single particles in one fused pass
  (``claysed.engine.euler.euler_singletons``).  It must be the explicit Euler step of the same force
  laws: checked against an independent NumPy implementation (all pairs by brute force,
  no neighbour list, forces from the public ``claysed.forces`` API).
"""

from __future__ import annotations

import numpy as np
import pytest

from claysed import electrolyte, forces
from claysed.engine import load_config, pairs, run, simulate


def _same(a, b):
    assert a.counters["steps"] == b.counters["steps"]
    for name in ("x", "y", "aggregate_id", "deposited"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)
    np.testing.assert_array_equal(a.bond_time, b.bond_time)
    assert a.counters == b.counters


@pytest.mark.parametrize("ionic_strength", [1.0, 0.001])
def test_production_run_is_bit_identical_for_any_chunking(monkeypatch, ionic_strength):
    # chunk even this small system, into as many chunks as asked (more than the cores too)
    monkeypatch.setattr(run, "force_chunks", lambda n, threads: pairs.chunk_bounds(n, threads))
    cfg = load_config({"physics": {"ionic_strength": ionic_strength}, "particles": {"num_particles": 300},
                       "numerics": {"duration": 1.5, "frame_interval": 0.5}})
    serial = simulate(cfg, progress=False, threads=1)
    for threads in (2, 3, 7):
        _same(serial, simulate(cfg, progress=False, threads=threads))
    # the run exercised what the chunks must agree on: bonds and depositions
    assert serial.counters["primary_bonds"] + serial.counters["secondary_bonds"] > 10
    assert serial.counters["depositions"] > 0


def _fixed_step_config(dt, steps):
    return load_config({
        "physics": {"ionic_strength": 1.0},
        "particles": {"num_particles": 40, "placement": "random"},
        "domain": {"area_fraction": 0.2},
        "numerics": {"duration": steps * dt, "frame_interval": steps * dt, "fixed_time_step": dt,
                     "bonding": False, "max_time_step": 1e-6},
    })


def test_fixed_step_run_is_bit_identical_for_any_chunking(monkeypatch):
    monkeypatch.setattr(run, "force_chunks", lambda n, threads: pairs.chunk_bounds(n, threads))
    cfg = _fixed_step_config(1e-7, 50)
    _same(simulate(cfg, progress=False, threads=1), simulate(cfg, progress=False, threads=3))


def _numpy_euler(cfg, x, y, radius, psi, box_w, dt, steps):
    """Explicit Euler of overdamped single spheres: all pairs (minimum image in x) within
    the cutoff, weight, a hard floor; written from the public force API only."""
    ph, nu = cfg.physics, cfg.numerics
    debye = electrolyte.debye_length(ph.ionic_strength, ph.temperature, ph.relative_permittivity)
    zeta = forces.stokes_drag_coefficient(2 * radius, ph.viscosity)
    weight = forces.buoyant_weight(2 * radius, ph.solid_density, ph.water_density, ph.gravity)
    i, j = np.triu_indices(radius.size, 1)
    x, y = x.copy(), y.copy()
    for _ in range(steps):
        dx = x[j] - x[i]
        dx -= box_w * np.round(dx / box_w)
        dy = y[j] - y[i]
        dist = np.hypot(dx, dy)
        gap = dist - radius[i] - radius[j]
        inside = gap < nu.interaction_cutoff
        f = np.where(inside, forces.net_force(np.maximum(gap, 1e-12), radius[i], radius[j], psi[i], psi[j], debye,
                                              ph.hamaker_constant, born_gap=ph.born_gap,
                                              born_stiffness=ph.born_stiffness,
                                              temperature=ph.temperature,
                                              relative_permittivity=ph.relative_permittivity), 0.0)
        fx = np.zeros_like(x)
        fy = -weight.copy()
        np.add.at(fx, i, -f * dx / dist)
        np.add.at(fy, i, -f * dy / dist)
        np.add.at(fx, j, f * dx / dist)
        np.add.at(fy, j, f * dy / dist)
        x += fx / zeta * dt
        y += fy / zeta * dt
        y = np.maximum(y, radius)  # the floor is a hard wall without bonding
    return x, y


def test_fixed_step_mode_is_explicit_euler_of_the_force_laws():
    dt, steps = 2.0**-23, 50  # ~1.2e-7 s; a power of two, so the step times add up exactly
    cfg = _fixed_step_config(dt, steps)
    traj = simulate(cfg, progress=False)
    assert traj.counters["steps"] == steps
    init = traj.initial
    ref_x, ref_y = _numpy_euler(cfg, init.x, init.y, init.radius, init.surface_potential, init.box_width, dt, steps)
    moved = np.hypot(ref_x - init.x, ref_y - init.y)
    # pair forces matter here: the motion is not just settling at the Stokes speed
    settle = forces.buoyant_weight(2 * init.radius) / forces.stokes_drag_coefficient(2 * init.radius) * dt * steps
    assert np.max(np.abs(moved - settle) / settle) > 0.5
    x_end = np.mod(ref_x, init.box_width)
    err = np.hypot(traj.x[-1] - x_end, traj.y[-1] - ref_y)
    # summation order differs (neighbour lists vs all pairs): rounding only
    assert np.max(err / moved) < 1e-9


def test_force_chunks_serial_below_threshold_and_capped_by_numba_threads():
    import numba

    assert run.force_chunks(run.PARALLEL_MIN_PARTICLES - 1, 8).tolist() == [0, run.PARALLEL_MIN_PARTICLES - 1]
    n = 10 * run.PARALLEL_MIN_PARTICLES
    bounds = run.force_chunks(n, 64)
    assert bounds.size - 1 == numba.get_num_threads()
    assert bounds[0] == 0 and bounds[-1] == n and np.all(np.diff(bounds) > 0)
    assert run.force_chunks(n, 1).tolist() == [0, n]


def test_cli_threads_option(tmp_path):
    import subprocess
    import sys

    import xarray as xr
    import yaml

    cfg = tmp_path / "run.yaml"
    cfg.write_text(yaml.safe_dump({"particles": {"num_particles": 20}, "numerics": {"duration": 0.2}}))
    cli = [sys.executable, "-m", "claysed.cli", "simulate", str(cfg), "--quiet"]
    bad = subprocess.run([*cli, "-o", str(tmp_path / "bad.nc"), "--threads", "0"], capture_output=True, text=True)
    assert bad.returncode == 2 and "--threads must be a whole number >= 1" in bad.stderr
    assert "Traceback" not in bad.stderr and not (tmp_path / "bad.nc").exists()
    outs = []
    for threads in ("1", "2"):
        out = tmp_path / f"t{threads}.nc"
        subprocess.run([*cli, "-o", str(out), "--threads", threads], check=True)
        with xr.open_dataset(out, decode_times=False) as ds:
            outs.append(ds[["x", "y", "aggregate_id"]].load())
    xr.testing.assert_equal(outs[0], outs[1])  # data, not the wall-time and history attributes
