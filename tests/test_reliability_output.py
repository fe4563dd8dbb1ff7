"""Trajectory files: CF compliance (IOOS compliance-checker, CF suite, offline), atomic
writes, and a clear error naming the file from every reader of a truncated trajectory.
"""

from __future__ import annotations

import json
import socket
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from claysed.engine.output import CONVENTIONS

ROOT = Path(__file__).resolve().parents[1]
CLAYSED = [sys.executable, "-m", "claysed.cli"]
CF_SUITE = "cf:" + CONVENTIONS.removeprefix("CF-")  # the version the file declares

TINY_RUN = {"particles": {"num_particles": 20}, "numerics": {"duration": 0.2, "frame_interval": 0.1},
            "physics": {"ionic_strength": 1.0}}


@pytest.fixture(scope="module")
def trajectory(tmp_path_factory) -> Path:
    """A small trajectory written by ``claysed simulate``, as a user makes one."""
    d = tmp_path_factory.mktemp("traj")
    (d / "run.yaml").write_text(yaml.safe_dump(TINY_RUN))
    done = subprocess.run([*CLAYSED, "simulate", str(d / "run.yaml"), "-o", str(d / "t.nc"), "--quiet"],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return d / "t.nc"


@pytest.fixture
def no_network(monkeypatch):
    """Any attempt to open a network connection fails the test (CI has only pip's index)."""
    def refuse(*args, **kwargs):
        raise AssertionError(f"network access attempted: {args!r}")

    monkeypatch.setattr(socket.socket, "connect", refuse)
    monkeypatch.setattr(socket, "create_connection", refuse)


def test_trajectory_passes_the_cf_checker_with_no_errors(trajectory, tmp_path, no_network, recwarn):
    from compliance_checker.runner import CheckSuite, ComplianceChecker

    CheckSuite.load_all_available_checkers()
    report = tmp_path / "cf.json"
    # "lenient" fails only on high-priority results, the checker's errors
    passed, errors = ComplianceChecker.run_checker(str(trajectory), [CF_SUITE], 0, "lenient",
                                                   output_filename=str(report), output_format="json")
    result = json.loads(report.read_text())[CF_SUITE]
    failed_high = [r["name"] for r in result["high_priorities"] if r["value"][0] < r["value"][1]]
    assert failed_high == [] and result["high_count"] == 0
    assert passed and not errors
    assert result["possible_points"] > 50  # the suite really ran
    # the packaged standard-name table was used: nothing was (or tried to be) downloaded
    assert not [w for w in recwarn if "standard name table" in str(w.message)]


def test_cf_checker_command_line_exits_zero(trajectory):
    """What CI and users run: the console script, lenient criteria (errors only)."""
    done = subprocess.run([str(Path(sys.executable).parent / "compliance-checker"), f"--test={CF_SUITE}",
                           "--criteria", "lenient", str(trajectory)], capture_output=True, text=True)
    assert done.returncode == 0, done.stdout[-3000:]
    assert "Errors" not in done.stdout and "Using downloaded" not in done.stdout + done.stderr


def test_time_is_elapsed_seconds_for_the_readers(trajectory):
    """The CF time units name a nominal date; claysed's reader keeps plain seconds."""
    from claysed.analysis import read_trajectory

    ds = read_trajectory(trajectory)
    assert ds.attrs["Conventions"] == CONVENTIONS
    assert ds["time"].attrs["units"].startswith("seconds since ")
    assert ds["time"].dtype == np.float64
    np.testing.assert_array_equal(ds["time"].to_numpy(), [0.0, 0.1, 0.2])
    assert "_FillValue" not in ds["time"].encoding or ds["time"].encoding["_FillValue"] is None


def truncated_copy(trajectory: Path, dest: Path) -> Path:
    data = trajectory.read_bytes()
    dest.write_bytes(data[: len(data) // 2])
    return dest


def test_truncated_trajectory_is_refused_by_the_reader_naming_the_file(trajectory, tmp_path):
    from claysed.analysis import analyse_trajectory, read_trajectory
    from claysed.errors import ConfigError

    bad = truncated_copy(trajectory, tmp_path / "cut.nc")
    for reader in (read_trajectory, analyse_trajectory):
        with pytest.raises(ConfigError, match=r"cut\.nc: not a readable netCDF trajectory"):
            reader(bad)


def test_truncated_trajectory_is_refused_by_claysed_aggregates(trajectory, tmp_path):
    bad = truncated_copy(trajectory, tmp_path / "cut.nc")
    done = subprocess.run([*CLAYSED, "aggregates", str(bad), "-o", str(tmp_path / "tables")],
                          capture_output=True, text=True)
    assert done.returncode == 2
    assert "Traceback" not in done.stderr
    assert done.stderr.strip().count("\n") == 0
    assert f"{bad}: not a readable netCDF trajectory" in done.stderr
    assert not (tmp_path / "tables").exists()


def test_writer_leaves_no_file_when_writing_fails(trajectory, tmp_path, monkeypatch):
    """Atomic write: an error while writing leaves neither the target nor a temporary."""
    import xarray as xr

    from claysed.analysis import read_trajectory
    from claysed.engine.output import write_netcdf

    ds = read_trajectory(trajectory)

    def fail(self, path, **kwargs):
        Path(path).write_bytes(b"CDF\x01 half")  # what a crash mid-write leaves
        raise OSError("disk full")

    monkeypatch.setattr(xr.Dataset, "to_netcdf", fail)
    with pytest.raises(OSError, match="disk full"):
        write_netcdf(ds, tmp_path / "out.nc")
    assert list(tmp_path.iterdir()) == []


def test_truncated_trajectory_fails_the_analyse_job_naming_the_file(trajectory, tmp_path):
    """The workflow's readers (analyse, figure5, reproduction) all use read_trajectory; the
    analyse job on a truncated file fails, its log naming the file, and writes no table."""
    from test_workflow import RUN, copy_workflow, snakemake

    cwd = copy_workflow(tmp_path / "wf")
    run = RUN.format("0.001", "0.05", 1)
    (cwd / run).mkdir(parents=True)
    truncated_copy(trajectory, cwd / run / "trajectory.nc")
    out = snakemake(cwd, f"{run}/aggregates.csv", "--cores", "1", "--configfile", ".test/config/config.yaml",
                    "--rerun-triggers", "mtime", check=False)
    assert "Error in rule analyse" in out and "rule simulate" not in out, out[-3000:]
    log = (cwd / "results/logs/analyse/ionic_strength=0.001/surface_potential=0.05/seed=1.log").read_text()
    assert f"{run}/trajectory.nc: not a readable netCDF trajectory" in log, log[-2000:]
    assert not (cwd / run / "aggregates.csv").exists()


def test_rerun_gives_identical_data_variables(trajectory, tmp_path):
    """Determinism across processes: the same config and seed, run again by the command,
    write the same data variables bit for bit (attributes such as wall_time differ)."""
    from claysed.analysis import read_trajectory

    (tmp_path / "run.yaml").write_text(yaml.safe_dump(TINY_RUN))
    done = subprocess.run([*CLAYSED, "simulate", str(tmp_path / "run.yaml"), "-o", str(tmp_path / "again.nc"),
                           "--quiet"], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    first, again = read_trajectory(trajectory), read_trajectory(tmp_path / "again.nc")
    assert set(first.variables) == set(again.variables) and len(first.variables) >= 8
    for name in first.variables:
        assert np.array_equal(first[name].values, again[name].values, equal_nan=True), name
        assert first[name].dtype == again[name].dtype, name


def test_truncated_checkpoint_is_a_clear_error(tmp_path):
    (tmp_path / "run.yaml").write_text(yaml.safe_dump(TINY_RUN))
    checkpoint = tmp_path / "run.checkpoint.npz"
    np.savez(checkpoint, x=np.arange(1000.0))
    data = checkpoint.read_bytes()
    checkpoint.write_bytes(data[: len(data) // 2])  # what a full disk leaves
    done = subprocess.run([*CLAYSED, "simulate", str(tmp_path / "run.yaml"), "-o", str(tmp_path / "t.nc"),
                           "--checkpoint", str(checkpoint), "--resume", "--quiet"], capture_output=True, text=True)
    assert done.returncode == 2 and "Traceback" not in done.stderr, done.stderr
    assert f"checkpoint {str(checkpoint)!r} cannot be read" in done.stderr
