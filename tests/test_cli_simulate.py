"""``claysed simulate``: output paths checked before the run; numbers in exponent form."""

from __future__ import annotations

import subprocess
import sys

import pytest
import yaml

from claysed.engine import load_config
from claysed.errors import ConfigError

CLI = [sys.executable, "-m", "claysed.cli", "simulate"]
TINY = {"particles": {"num_particles": 20}, "numerics": {"duration": 0.2}}


def test_unwritable_output_is_refused_before_the_run(tmp_path):
    cfg = tmp_path / "run.yaml"
    cfg.write_text(yaml.safe_dump(TINY))
    blocker = tmp_path / "a_file"
    blocker.write_text("not a directory")
    out = blocker / "trajectory.nc"  # its directory would have to be a file
    done = subprocess.run([*CLI, str(cfg), "-o", str(out)], capture_output=True, text=True)
    assert done.returncode == 2
    assert f"cannot write the output {str(out)!r}" in done.stderr
    assert "Traceback" not in done.stderr
    assert "wrote" not in done.stderr and "steps" not in done.stderr  # refused before simulating


def test_missing_output_directory_is_created(tmp_path):
    cfg = tmp_path / "run.yaml"
    cfg.write_text(yaml.safe_dump(TINY))
    out = tmp_path / "new" / "dir" / "trajectory.nc"
    subprocess.run([*CLI, str(cfg), "-o", str(out), "--quiet"], check=True)
    assert out.is_file()


def test_exponent_numbers_without_a_dot_are_numbers():
    # YAML 1.1 reads 1e-3 as a string; claysed reads it as the number it spells
    raw = yaml.safe_load("physics: {ionic_strength: 1e-3}\nparticles: {diameter_min: 5e-8}")
    assert raw["physics"]["ionic_strength"] == "1e-3"
    cfg = load_config(raw)
    assert cfg.physics.ionic_strength == 0.001 and cfg.particles.diameter_min == 5e-8
    with pytest.raises(ConfigError, match=r"physics.ionic_strength must be a number in the allowed range \(0, 10\]"):
        load_config({"physics": {"ionic_strength": "1e-3 M"}})


def test_cli_accepts_exponent_numbers_in_file_and_set(tmp_path):
    cfg = tmp_path / "run.yaml"
    cfg.write_text("particles: {num_particles: 20}\nnumerics: {duration: 0.2}\nphysics: {ionic_strength: 1e-3}\n")
    out = tmp_path / "t.nc"
    done = subprocess.run([*CLI, str(cfg), "-o", str(out), "--quiet", "--set", "particles.diameter_min=5e-7"],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    import xarray as xr

    with xr.open_dataset(out, decode_times=False) as ds:
        assert ds.attrs["physics.ionic_strength"] == 0.001
        assert ds.attrs["particles.diameter_min"] == 5e-7
