"""Many-particle engine runs: conservation, overlap, determinism, resume, convergence,
and refusal of bad input.

The convergence reference is the engine itself at halved tolerances, compared against the
scatter between seeds (docs/engine.md has the full study: benchmarks/convergence_study.py).
"""

import os
import subprocess
import sys

import numpy as np
import pytest
import xarray as xr

from claysed.engine import load_config, simulate
from claysed.engine.output import to_dataset, write_netcdf
from claysed.errors import ConfigError

SMALL = {
    "physics": {"ionic_strength": 1.0, "surface_potential": 0.05},
    "particles": {"num_particles": 200},
    "numerics": {"duration": 2.0, "frame_interval": 0.5},
}


def config(seed=1, **numerics):
    raw = {k: dict(v) for k, v in SMALL.items()}
    raw["numerics"].update(numerics)
    raw["seed"] = seed
    return load_config(raw)


def cluster_sizes(traj, frame=-1):
    sizes = np.bincount(traj.aggregate_id[frame])
    return np.sort(sizes[sizes > 0])


@pytest.fixture(scope="module")
def reference_runs():
    return {seed: simulate(config(seed), progress=False) for seed in (1, 2, 3)}


def pair_gaps(traj, frame):
    from scipy.spatial import cKDTree

    x, y, r = traj.x[frame], traj.y[frame], traj.initial.radius
    width = traj.initial.box_width
    tree = cKDTree(np.column_stack([x, y]), boxsize=[width, 1e9])
    pairs = tree.query_pairs(2 * r.max() + 1e-8, output_type="ndarray")
    i, j = pairs[:, 0], pairs[:, 1]
    dx = x[j] - x[i]
    dx -= width * np.round(dx / width)
    return np.hypot(dx, y[j] - y[i]) - r[i] - r[j]


def test_particles_conserved_and_no_overlap(reference_runs):
    traj = reference_runs[1]
    n = traj.config.particles.num_particles
    assert traj.x.shape == (traj.times.size, n)
    assert np.all(np.isfinite(traj.x)) and np.all(np.isfinite(traj.y))
    assert traj.counters["primary_bonds"] > 10  # 1 M, 50 mV aggregates
    # number of clusters = particles - bonds (every bond joins two clusters)
    bonds = traj.counters["primary_bonds"] + traj.counters["secondary_bonds"]
    assert np.unique(traj.aggregate_id[-1]).size == n - bonds
    penetration_floor = traj.config.physics.born_gap - traj.config.numerics.max_born_penetration
    for frame in range(traj.times.size):
        assert pair_gaps(traj, frame).min() > penetration_floor
        assert np.all(traj.y[frame] - traj.initial.radius >= 0.0)


def test_same_seed_is_bit_identical(reference_runs):
    again = simulate(config(1), progress=False)
    ref = reference_runs[1]
    assert np.array_equal(again.x, ref.x) and np.array_equal(again.y, ref.y)
    assert np.array_equal(again.aggregate_id, ref.aggregate_id)
    assert again.counters == ref.counters


def test_chemistry_does_not_change_initial_positions():
    a = simulate(config(5, duration=0.5), progress=False)
    raw = {k: dict(v) for k, v in SMALL.items()}
    raw["physics"] = {"ionic_strength": 0.001, "surface_potential": 0.2}
    raw["numerics"]["duration"] = 0.5
    raw["seed"] = 5
    b = simulate(load_config(raw), progress=False)
    assert np.array_equal(a.x[0], b.x[0]) and np.array_equal(a.initial.radius, b.initial.radius)


def test_halving_tolerances_and_capture_gap_leaves_sizes_within_seed_scatter(reference_runs):
    """Halve stiffness_factor, displacement_fraction and the capture gap's excess over the
    Born gap: the final cluster-size distribution must move less than it does between seeds."""
    base = config(1).numerics
    fine = {"stiffness_factor": base.stiffness_factor / 2, "displacement_fraction": base.displacement_fraction / 2,
            "capture_gap": config(1).physics.born_gap + (base.capture_gap - config(1).physics.born_gap) / 2}
    bonds = {s: r.counters["primary_bonds"] for s, r in reference_runs.items()}
    scatter = max(bonds.values()) - min(bonds.values())
    for seed in (1, 2):
        halved = simulate(config(seed, **fine), progress=False)
        assert abs(halved.counters["primary_bonds"] - bonds[seed]) <= max(scatter, 1)
        assert abs(cluster_sizes(halved).mean() - cluster_sizes(reference_runs[seed]).mean()) <= 0.05


def test_checkpoint_resume_is_identical(tmp_path, reference_runs):
    """Kill a run (SIGKILL) after its first checkpoint, resume, compare with an
    uninterrupted run frame by frame."""
    import yaml

    raw = {k: dict(v) for k, v in SMALL.items()}
    # long enough that the run is still going when its first checkpoint appears (a run takes
    # ~0.1 s of wall time per simulated second here)
    raw["numerics"].update({"duration": 8.0, "frame_interval": 0.05, "checkpoint_interval": 1e-9})
    cfg_path = tmp_path / "run.yaml"
    cfg_path.write_text(yaml.safe_dump(raw))
    out = tmp_path / "traj.nc"
    checkpoint = tmp_path / "traj.checkpoint.npz"
    cmd = [sys.executable, "-m", "claysed.cli", "simulate", str(cfg_path), "-o", str(out), "--quiet",
           "--checkpoint", str(checkpoint)]
    proc = subprocess.Popen(cmd, env={**os.environ, "PYTHONUNBUFFERED": "1"})
    try:
        import time

        deadline = time.monotonic() + 120
        while not checkpoint.exists() and time.monotonic() < deadline and proc.poll() is None:
            time.sleep(0.01)
        if proc.poll() is not None:
            pytest.skip("run finished before a checkpoint could be interrupted")
        time.sleep(0.02)  # a checkpoint or two later: the kill lands mid-run
        proc.kill()
        proc.wait()
    finally:
        if proc.poll() is None:
            proc.kill()
    assert checkpoint.exists()
    assert not out.exists()  # nothing that looks complete
    done = subprocess.run(cmd + ["--resume"], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    resumed = xr.load_dataset(out)
    uninterrupted = simulate(load_config(raw), progress=False)
    assert np.array_equal(resumed["x"].values, uninterrupted.x)
    assert np.array_equal(resumed["y"].values, uninterrupted.y)
    assert np.array_equal(resumed["aggregate_id"].values, uninterrupted.aggregate_id)
    assert not checkpoint.exists()


def test_trajectory_file_is_self_describing(tmp_path, reference_runs):
    path = write_netcdf(to_dataset(reference_runs[1]), tmp_path / "t.nc")
    ds = xr.load_dataset(path)
    assert set(ds.dims) == {"time", "particle"}
    for name in ("x", "y", "radius", "surface_potential", "aggregate_id", "bond_time"):
        assert "units" in ds[name].attrs and "long_name" in ds[name].attrs
    assert ds.attrs["physics.ionic_strength"] == 1.0 and ds.attrs["seed"] == 1
    assert ds.attrs["method"] and ds.attrs["claysed_version"]
    assert ds["x"].encoding.get("zlib") is True
    assert not list(tmp_path.glob(".*tmp*"))  # the temporary file is gone


@pytest.mark.parametrize(
    ("section", "key", "value", "message"),
    [
        ("numerics", "max_time_step", 0.0, "numerics.max_time_step"),
        ("numerics", "stiffness_factor", -1, "numerics.stiffness_factor"),
        ("numerics", "displacement_fraction", "x", "numerics.displacement_fraction"),
        ("domain", "side_boundary", "sticky", "domain.side_boundary"),
        ("domain", "top_boundary", 3, "domain.top_boundary"),
        ("physics", "ionic_strength", 0, "physics.ionic_strength"),
        ("physics", "ionic_strength", -0.1, "physics.ionic_strength"),
        ("physics", "surface_potential", 250, "physics.surface_potential"),
        ("particles", "diameter_max", -1e-6, "particles.diameter_max"),
        ("particles", "num_particles", 0, "particles.num_particles"),
        ("particles", "colour", "red", "colour"),
    ],
)
def test_bad_values_are_refused_naming_the_key(section, key, value, message):
    with pytest.raises(ConfigError, match=message.replace(".", r"\.")):
        load_config({section: {key: value}})


def test_diameter_range_outside_box_is_refused():
    with pytest.raises(ConfigError, match="diameter_max"):
        load_config({"domain": {"box_width": 1e-6, "box_height": 1e-6}, "particles": {"diameter_max": 2e-6}})


def test_overlapping_and_outside_initial_particles_are_refused(tmp_path):
    from engine_helpers import run_particles

    with pytest.raises(ConfigError, match="overlap"):
        run_particles(tmp_path, [5e-6, 5.5e-6], [10e-6, 10e-6], [1e-6, 1e-6])
    with pytest.raises(ConfigError, match="outside the box"):
        run_particles(tmp_path, [5e-6], [0.2e-6], [1e-6])


def test_cli_refuses_bad_config_without_traceback(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("numerics:\n  max_time_step: -1\n")
    done = subprocess.run([sys.executable, "-m", "claysed.cli", "simulate", str(bad), "-o", str(tmp_path / "o.nc")],
                          capture_output=True, text=True)
    assert done.returncode == 2
    assert "numerics.max_time_step" in done.stderr and "Traceback" not in done.stderr


def test_secondary_bonds_are_engine_clusters_not_gap_rule_aggregates(tmp_path):
    """At 0.1 M and 50 mV every bond is in the secondary minimum (a few nm): the engine's
    clusters hold them, the paper's 10 Angstrom rule does not (docs/engine.md)."""
    import pandas as pd

    raw = {k: dict(v) for k, v in SMALL.items()}
    raw["physics"]["ionic_strength"] = 0.1
    traj = simulate(load_config(raw), progress=False)
    assert traj.counters["secondary_bonds"] > 10 and traj.counters["primary_bonds"] == 0
    path = write_netcdf(to_dataset(traj), tmp_path / "t.nc")
    counts = {}
    for source in ("gap", "engine"):
        done = subprocess.run([sys.executable, "-m", "claysed.cli", "aggregates", str(path), "-o",
                               str(tmp_path / source), "--aggregate-source", source],
                              capture_output=True, text=True)
        assert done.returncode == 0, done.stderr
        counts[source] = pd.read_csv(tmp_path / source / "timeseries.csv")["num_aggregated_particles"].iloc[-1]
    bonded = np.unique(traj.aggregate_id[-1], return_counts=True)[1]
    assert counts["gap"] == 0
    assert counts["engine"] == bonded[bonded > 1].sum()
