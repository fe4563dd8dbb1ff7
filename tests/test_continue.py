"""``claysed simulate --continue-from TRAJ --set numerics.duration=...`` extends a finished
run; ``--resume`` with nothing to resume stops with an error instead of starting afresh.

What holds exactly: the continuation starts from the last frame's stored state (x + image_x
* box_width, y, aggregate_id, deposited, bond_time, counters).  The engine carries nothing
else from one frame to the next (each frame's integration starts afresh), so where that
stored state is the engine's state to the bit, the continued run equals an uninterrupted
run bit for bit.  That is so with side walls (x is stored unwrapped) and, with periodic
sides, when no particle of the last frame has a negative image (np.mod and the sum back
are exact for images 0, 1, 2); a negative image costs at most one rounding of box_width.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml

from claysed.analysis import read_trajectory

CLAYSED = [sys.executable, "-m", "claysed.cli"]
HALF = {"particles": {"num_particles": 80}, "numerics": {"duration": 0.5, "frame_interval": 0.1},
        "physics": {"ionic_strength": 1.0}}
DATA = ("x", "y", "aggregate_id", "deposited", "image_x", "bond_time", "radius", "surface_potential")


def _run(*args, cwd=None):
    return subprocess.run([*CLAYSED, "simulate", *map(str, args)], capture_output=True, text=True, cwd=cwd)


def _simulate(directory: Path, raw: dict, name: str) -> Path:
    (directory / f"{name}.yaml").write_text(yaml.safe_dump(raw))
    done = _run(directory / f"{name}.yaml", "-o", directory / f"{name}.nc", "--quiet")
    assert done.returncode == 0, done.stderr
    return directory / f"{name}.nc"


@pytest.fixture(scope="module", params=["periodic", "wall"])
def runs(request, tmp_path_factory):
    """A 0.5 s run, its continuation to 1.0 s, and the same config run for 1.0 s at once."""
    d = tmp_path_factory.mktemp(f"continue-{request.param}")
    raw = {**HALF, "domain": {"side_boundary": request.param}}
    half = _simulate(d, raw, "half")
    whole = _simulate(d, {**raw, "numerics": {**raw["numerics"], "duration": 1.0}}, "whole")
    done = _run("--continue-from", half, "--set", "numerics.duration=1.0", "-o", d / "continued.nc", "--quiet")
    assert done.returncode == 0, done.stderr
    return {name: xr.load_dataset(d / f"{name}.nc", decode_times=False) for name in ("half", "continued", "whole")}


@pytest.fixture(scope="module")
def half_run(tmp_path_factory) -> Path:
    """A finished 0.5 s run that the tests below leave as it is."""
    return _simulate(tmp_path_factory.mktemp("half"), HALF, "half")


def test_first_part_is_the_original_run(runs):
    half, continued = runs["half"], runs["continued"]
    k = half.sizes["time"]
    assert continued.sizes["time"] == 11 and np.allclose(continued["time"], 0.1 * np.arange(11), rtol=1e-12)
    np.testing.assert_array_equal(continued["time"][:k], half["time"])
    for name in ("x", "y", "aggregate_id", "deposited", "image_x"):
        np.testing.assert_array_equal(continued[name][:k], half[name], err_msg=name)
    for name in ("radius", "surface_potential"):
        np.testing.assert_array_equal(continued[name], half[name], err_msg=name)
    # bond_time (per particle) keeps every earlier bond; later ones are checked below


def test_continued_run_equals_the_uninterrupted_run(runs):
    """Bit for bit, where the stored last frame is the engine's state (module docstring)."""
    half, continued, whole = runs["half"], runs["continued"], runs["whole"]
    assert int(half["image_x"][-1].min()) >= 0  # the condition for periodic sides holds here
    for name in DATA:
        np.testing.assert_array_equal(continued[name], whole[name], err_msg=name)
    for key in whole.attrs:
        if key.startswith("counter."):
            assert continued.attrs[key] == whole.attrs[key], key
    assert continued.attrs["numerics.duration"] == 1.0


def test_continued_physics_is_sane(runs):
    half, continued = runs["half"], runs["continued"]
    k = half.sizes["time"] - 1
    ids = continued["aggregate_id"].to_numpy()
    dep = continued["deposited"].to_numpy()
    # clusters only grow: each cluster of the last original frame stays within one cluster
    for t in range(k, ids.shape[0]):
        for label in np.unique(ids[k]):
            assert np.unique(ids[t][ids[k] == label]).size == 1
    assert all(np.unique(ids[t]).size <= np.unique(ids[t - 1]).size for t in range(k + 1, ids.shape[0]))
    assert np.all(dep[k:] >= dep[k])  # deposited stays deposited, and stays put
    y = continued["y"].to_numpy()
    np.testing.assert_array_equal(y[-1][dep[k] == 1], y[k][dep[k] == 1])
    # the free particles go on settling: the mean height of the mobile ones falls
    free = dep[-1] == 0
    assert y[-1][free].mean() < y[k][free].mean()
    bonded = np.isfinite(half["bond_time"].to_numpy())
    np.testing.assert_array_equal(continued["bond_time"].to_numpy()[bonded], half["bond_time"].to_numpy()[bonded])
    for key in half.attrs:
        if key.startswith("counter."):
            assert continued.attrs[key] >= half.attrs[key], key
    assert continued.attrs["counter.steps"] > half.attrs["counter.steps"]
    assert "--continue-from" in continued.attrs["history"]


def test_continuing_into_the_same_file_and_the_readers(tmp_path):
    half = _simulate(tmp_path, HALF, "half")
    original = xr.load_dataset(half, decode_times=False)
    done = _run("--continue-from", half, "--set", "numerics.duration=0.7", "-o", half, "--quiet")
    assert done.returncode == 0, done.stderr
    extended = read_trajectory(half)  # the analysis' reader takes it
    assert extended.sizes["time"] == 8
    np.testing.assert_array_equal(extended["x"][:6], original["x"])
    assert sorted(p.name for p in tmp_path.iterdir()) == ["half.nc", "half.yaml"]  # no checkpoint left


@pytest.mark.parametrize("args, message", [
    (["--set", "numerics.duration=0.4"], "must exceed the last frame"),
    (["--set", "numerics.duration=1", "--set", "physics.ionic_strength=0.1"], "not physics.ionic_strength"),
    (["--set", "numerics.duration=1", "--set", "numerics.frame_interval=0.05"], "not numerics.frame_interval"),
])
def test_continuation_refuses_what_would_break_the_run(half_run, tmp_path, args, message):
    half = half_run
    done = _run("--continue-from", half, *args, "-o", tmp_path / "c.nc")
    assert done.returncode == 2 and message in done.stderr and len(done.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "c.nc").exists()


def test_continuation_of_a_damaged_file_names_it(half_run, tmp_path):
    half = half_run
    bad = tmp_path / "bad.nc"
    bad.write_bytes(half.read_bytes()[:5000])
    done = _run("--continue-from", bad, "--set", "numerics.duration=1", "-o", tmp_path / "c.nc")
    assert done.returncode == 2 and str(bad) in done.stderr and len(done.stderr.strip().splitlines()) == 1
    done = _run(half.with_suffix(".yaml"), "--continue-from", half, "-o", tmp_path / "c.nc")
    assert done.returncode == 2 and "not both" in done.stderr


def test_resume_with_nothing_to_resume_stops(half_run, tmp_path):
    half = half_run
    before = half.read_bytes()
    done = _run(half.with_suffix(".yaml"), "-o", half, "--resume", "--set", "numerics.duration=1")
    assert done.returncode == 2
    assert "no checkpoint" in done.stderr and f"--continue-from {half}" in done.stderr
    assert half.read_bytes() == before  # not restarted from t = 0, not overwritten
    done = _run(half.with_suffix(".yaml"), "-o", tmp_path / "new.nc", "--resume")
    assert done.returncode == 2 and "run without --resume" in done.stderr
    assert not (tmp_path / "new.nc").exists()


def test_a_negative_image_costs_at_most_one_rounding_of_the_box_width(tmp_path):
    """The limit of the exactness (module docstring): a particle with image -1 at the frame
    continued from is stored as np.mod(x, box_width), which rounds.  Library level."""
    import dataclasses

    sys.path.insert(0, str(Path(__file__).parent))
    from engine_helpers import run_particles

    from claysed.engine import simulate
    from claysed.engine.output import read_continuation, to_dataset, write_netcdf

    width = 20e-6  # a large particle settles onto a small one across the seam (test_export)
    whole = run_particles(tmp_path, [0.2e-6, width - 0.6e-6], [11.05e-6, 10e-6], [1.4e-6, 0.6e-6],
                          physics={"ionic_strength": 1.0}, numerics={"duration": 1.0, "frame_interval": 0.1})
    numerics = dataclasses.replace(whole.config.numerics, duration=0.5)
    half = simulate(dataclasses.replace(whole.config, numerics=numerics), progress=False)
    assert half.image_x[-1].tolist() == [0, -1]
    _, initial, _ = read_continuation(write_netcdf(to_dataset(half), tmp_path / "half.nc"))
    continued = simulate(whole.config, progress=False, initial=initial)
    for name in ("aggregate_id", "deposited", "image_x", "bond_time"):
        np.testing.assert_array_equal(getattr(continued, name), getattr(whole, name), err_msg=name)
    np.testing.assert_array_equal(continued.x[:6], whole.x[:6])
    np.testing.assert_array_equal(continued.y[:6], whole.y[:6])
    # one rounding of the box width in x, carried on by round-off only: a few ulps of the
    # coordinates (1e-20 m against 1e-5 m), in x and in y
    assert np.max(np.abs(continued.x - whole.x)) <= 4 * np.spacing(width)
    assert np.max(np.abs(continued.y - whole.y)) <= 4 * np.spacing(20e-6)
