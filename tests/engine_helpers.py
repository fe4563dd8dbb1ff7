"""Helpers for the engine tests: tiny runs from explicit particle lists."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from claysed.engine import load_config, simulate


def run_particles(tmp_path: Path, x, y, diameter, *, box=(20e-6, 40e-6), physics=None, numerics=None,
                  domain=None, seed=1):
    """Simulate the given particles (SI units) and return the Trajectory."""
    csv = tmp_path / "initial.csv"
    pd.DataFrame({"x": np.atleast_1d(x), "y": np.atleast_1d(y), "diameter": np.atleast_1d(diameter)}).to_csv(
        csv, index=False)
    raw = {
        "physics": physics or {},
        "particles": {"num_particles": int(np.size(x)), "initial_state_csv": str(csv),
                      "diameter_min": float(np.min(diameter)), "diameter_max": float(np.max(diameter))},
        "domain": {"box_width": box[0], "box_height": box[1], **(domain or {})},
        "numerics": numerics or {},
        "seed": seed,
    }
    return simulate(load_config(raw), progress=False)


def gaps(traj, i, j):
    """Surface gap (m) of particles i and j in every frame (minimum image in x)."""
    width = traj.initial.box_width
    dx = traj.x[:, j] - traj.x[:, i]
    if traj.config.domain.side_boundary == "periodic":
        dx -= width * np.round(dx / width)
    dy = traj.y[:, j] - traj.y[:, i]
    return np.hypot(dx, dy) - traj.initial.radius[i] - traj.initial.radius[j]


def killed_and_resumed(cfg, checkpoint: Path, monkeypatch, module, kill_at: int = 4):
    """Run ``cfg`` with checkpoints into ``checkpoint``, killed (KeyboardInterrupt) at the
    ``kill_at``-th call of ``module.advance`` (between frames kill_at - 1 and kill_at),
    then resumed from the checkpoint; returns the resumed trajectory.  ``cfg`` needs a
    tiny ``numerics.checkpoint_interval`` so that a checkpoint exists before the kill."""
    import pytest

    real, calls = module.advance, {"n": 0}

    def crashing(*args):
        calls["n"] += 1
        if calls["n"] == kill_at:
            raise KeyboardInterrupt
        return real(*args)

    monkeypatch.setattr(module, "advance", crashing)
    with pytest.raises(KeyboardInterrupt):
        simulate(cfg, progress=False, checkpoint=checkpoint)
    monkeypatch.setattr(module, "advance", real)
    assert checkpoint.exists()
    return simulate(cfg, progress=False, checkpoint=checkpoint, resume=True)
