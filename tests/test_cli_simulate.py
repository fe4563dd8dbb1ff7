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
    with pytest.raises(ConfigError, match=r"physics.ionic_strength must be a number in the allowed range \(0, 5\] mol/L"):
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


ROOT = __import__("pathlib").Path(__file__).resolve().parents[1]


def test_print_config_is_the_complete_default_run_config():
    done = subprocess.run([*CLI, "--print-config"], capture_output=True, text=True, check=True)
    printed = yaml.safe_load(done.stdout)
    from claysed.engine import RunConfig

    assert printed == RunConfig().to_dict()  # every key, the engine's own defaults
    assert load_config(printed) == RunConfig()


def test_print_config_applies_the_file_and_set(tmp_path):
    cfg = tmp_path / "run.yaml"
    cfg.write_text("physics: {ionic_strength: 0.01}\n")
    done = subprocess.run([*CLI, str(cfg), "--set", "seed=4", "--print-config"],
                          capture_output=True, text=True, check=True)
    printed = yaml.safe_load(done.stdout)
    assert printed["physics"]["ionic_strength"] == 0.01 and printed["seed"] == 4
    assert printed["numerics"]["duration"] == 7.0  # the rest: defaults


def test_example_run_config_holds_the_defaults_and_runs(tmp_path):
    from claysed.engine import RunConfig

    example = ROOT / "config/run.yaml"
    assert load_config(example) == RunConfig()  # the commented example stays in step
    out = tmp_path / "t.nc"
    done = subprocess.run([*CLI, str(example), "-o", str(out), "--quiet",
                           "--set", "particles.num_particles=20", "--set", "numerics.duration=0.2"],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    import xarray as xr

    with xr.open_dataset(out, decode_times=False) as ds:
        assert ds.sizes["particle"] == 20 and float(ds["time"][-1]) == pytest.approx(0.2)


def test_study_config_is_refused_with_a_pointer_to_a_run_config(tmp_path):
    done = subprocess.run([*CLI, str(ROOT / "config/config.yaml"), "-o", str(tmp_path / "t.nc")],
                          capture_output=True, text=True)
    assert done.returncode == 2 and "Traceback" not in done.stderr
    assert "is a study config for snakemake" in done.stderr and "config/run.yaml" in done.stderr


def test_missing_output_is_refused():
    done = subprocess.run([*CLI, str(ROOT / "config/run.yaml")], capture_output=True, text=True)
    assert done.returncode == 2 and "-o OUTPUT" in done.stderr
