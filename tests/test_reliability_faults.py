"""Run-time faults: each of the engine's fault detectors, provoked through the public config
(an initial-state CSV and extreme but accepted parameters), stops the run with a one-line
diagnostic (simulated time, particle ids, the offending quantity) and leaves no trajectory.

Every run goes through the ``claysed simulate`` command (in-process, ``claysed.cli.main``),
which is what a user runs.  The faults that no valid config reaches are provoked behind
validation's back: a non-finite force (a NaN potential handed to the driver) and Born-wall
penetration (``load_config`` refuses a Born wall too soft for the largest pair since issue
20, so the check is taken out for those two tests; ``test_soft_born_wall_is_refused``
checks the refusal).
"""

from __future__ import annotations

import re

import numpy as np
import pandas as pd
import pytest
import yaml

from claysed import cli
from claysed.engine import initial, run

NUMBER = r"[-+]?\d+(?:\.\d*)?(?:e[-+]?\d+)?"

# two 1 um particles side by side, 20 nm apart, in a 20 um x 40 um box
PAIR = {"x": [5e-6, 6.02e-6], "y": [10e-6, 10e-6], "diameter": [1e-6, 1e-6]}


def simulate_cli(tmp_path, particles, *, physics=None, numerics=None, box=(20e-6, 40e-6)):
    """Write the CSV and config, run ``claysed simulate``; return (status, output path)."""
    csv = tmp_path / "initial.csv"
    pd.DataFrame(particles).to_csv(csv, index=False)
    diameters = np.asarray(particles["diameter"], float)
    raw = {
        "physics": physics or {},
        "particles": {"num_particles": len(diameters), "initial_state_csv": str(csv),
                      "diameter_min": float(diameters.min()), "diameter_max": float(diameters.max())},
        "domain": {"box_width": box[0], "box_height": box[1]},
        "numerics": {"duration": 0.1, "frame_interval": 0.1, **(numerics or {})},
    }
    cfg = tmp_path / "run.yaml"
    cfg.write_text(yaml.safe_dump(raw))
    out = tmp_path / "trajectory.nc"
    status = cli.main(["simulate", str(cfg), "-o", str(out), "--quiet"])
    return status, out


def diagnostic(capsys) -> str:
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "Traceback" not in err, err
    assert err.startswith("claysed: error: simulation stopped at t = "), err
    return err


def assert_no_output(out):
    assert not out.exists()
    assert not list(out.parent.glob(f".{out.name}.tmp*"))  # no half-written file either


def simulated_time(message: str) -> float:
    return float(re.search(rf"at t = ({NUMBER}) s", message)[1])


def test_step_collapse_names_time_pair_step_and_gap(tmp_path, capsys):
    # van der Waals alone pulls the pair together; the step the approach needs (~1e-6 s)
    # is below a raised floor of 1e-4 s
    status, out = simulate_cli(tmp_path, PAIR, physics={"double_layer_model": "none"},
                               numerics={"min_time_step": 1e-4})
    message = diagnostic(capsys)
    assert status == 2
    assert "time step collapsed below numerics.min_time_step" in message
    assert "particles 0 and 1" in message
    dt = float(re.search(rf"dt = ({NUMBER}) s", message)[1])
    gap = float(re.search(rf"limiting gap ({NUMBER}) m", message)[1])
    assert 0 < dt < 1e-4
    assert gap == pytest.approx(2e-8, rel=1e-6)  # the initial gap: it stops at the first step
    assert simulated_time(message) == 0.0
    assert_no_output(out)


# a Hamaker constant at the top of its range against a Born wall 1e5 times softer than the
# default: nothing holds the pair above born_gap - max_born_penetration = 0.5 nm
SOFT_WALL = {"double_layer_model": "none", "hamaker_constant": 1e-18, "born_stiffness": 1e-3}


def test_soft_born_wall_is_refused(tmp_path, capsys):
    status, out = simulate_cli(tmp_path, PAIR, physics=SOFT_WALL)
    err = capsys.readouterr().err.strip()
    assert status == 2 and "\n" not in err and "Traceback" not in err
    assert err.startswith("claysed: error: physics.born_stiffness = 0.001 N/m cannot hold two particles of "
                          "particles.diameter_max = 1e-06 m"), err
    assert_no_output(out)


@pytest.fixture
def no_born_wall_check(monkeypatch):
    """Let a Born wall too soft for its pairs through validation (see the module docstring)."""
    from claysed.engine import config

    monkeypatch.setattr(config, "_check_born_wall", lambda cfg: None)


@pytest.mark.usefixtures("no_born_wall_check")
def test_born_penetration_without_bonding_names_pair_and_gap(tmp_path, capsys):
    status, out = simulate_cli(tmp_path, PAIR, physics=SOFT_WALL, numerics={"bonding": False})
    message = diagnostic(capsys)
    assert status == 2
    assert "Born-wall penetration beyond numerics.max_born_penetration" in message
    assert "particles 0 and 1" in message
    gap = float(re.search(rf"gap = ({NUMBER}) m", message)[1])
    assert 0 < gap < 6e-10 - 1e-10  # below the allowed floor
    assert 0 < simulated_time(message) < 1e-3
    assert_no_output(out)


@pytest.mark.usefixtures("no_born_wall_check")
def test_born_penetration_at_capture_names_pair_and_floor(tmp_path, capsys):
    # with bonding, the pair is captured at capture_gap; its primary minimum lies below the
    # allowed floor, so the bond is refused rather than placed inside the wall
    status, out = simulate_cli(tmp_path, PAIR, physics=SOFT_WALL)
    message = diagnostic(capsys)
    assert status == 2
    assert "Born-wall penetration beyond numerics.max_born_penetration" in message
    assert "particles 0 and 1" in message
    assert float(re.search(rf"gap = ({NUMBER}) m", message)[1]) == pytest.approx(5e-10)
    assert_no_output(out)


# one 10 um particle lighter than the liquid (500 vs 2000 kg/m3, g = 1000 m/s2) rises out of
# an open-topped 20 um box at ~1 cm/s and passes 100 box heights (2 mm) at t ~ 0.2 s
BUOYANT = {"solid_density": 500.0, "water_density": 2000.0, "gravity": 1000.0}
RISER = {"x": [10e-6], "y": [10e-6], "diameter": [10e-6]}


def test_particle_leaving_the_domain_names_particle_and_time(tmp_path, capsys):
    status, out = simulate_cli(tmp_path, RISER, physics=BUOYANT, box=(20e-6, 20e-6),
                               numerics={"duration": 1.0, "frame_interval": 0.5})
    message = diagnostic(capsys)
    assert status == 2
    assert "particle left the domain; particle 0" in message
    assert 0.1 < simulated_time(message) < 0.5
    height = float(re.search(rf"\by = ({NUMBER}) m\b", message)[1])
    assert height > 100 * 20e-6
    assert_no_output(out)


def test_particle_leaving_the_domain_names_the_height_with_units(tmp_path, capsys):
    simulate_cli(tmp_path, RISER, physics=BUOYANT, box=(20e-6, 20e-6),
                 numerics={"duration": 1.0, "frame_interval": 0.5})
    message = diagnostic(capsys)
    assert re.search(rf"\by = {NUMBER} m\b", message) and "np.float64" not in message, message


def test_non_finite_force_names_particle_and_value(tmp_path, capsys, monkeypatch):
    # No valid config gives a non-finite force (the CSV reader refuses non-finite and
    # out-of-range potentials); hand the driver a state with a NaN surface potential
    # behind validation's back, so that the detector itself is tested.
    def poisoned(config):
        state = initial.make_initial_state(config)
        state.surface_potential[1] = np.nan
        return state

    monkeypatch.setattr(run, "make_initial_state", poisoned)
    far = {"x": [5e-6, 6.1e-6], "y": [10e-6, 10e-6], "diameter": [1e-6, 1e-6]}  # 100 nm: no capture
    status, out = simulate_cli(tmp_path, far)
    message = diagnostic(capsys)
    assert status == 2
    assert "non-finite force" in message and re.search(r"particle [01];", message)
    assert message.endswith("force value = nan N"), message
    assert simulated_time(message) == 0.0
    assert_no_output(out)
