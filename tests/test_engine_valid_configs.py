"""Valid configs that once crashed the engine now run to their end (issues 13 and 20).

* **The Heun corrector** moved pairs further than the displacement bound allows; with a
  short interaction cutoff (5e-8 m) at 1 M or 0.01 M and 50 mV, seed 1, a pair overshot the
  Born wall by 0.40 um at t = 0.41 s.  The corrector's move is now held to the same bound
  (docs/engine.md, "Time step").
* **A hard floor** (``bonding: false``) is a constraint, like the walls; it used to bound
  the step by the particle's gap to the floor, so a particle resting on it collapsed dt
  (t = 0.025-0.029 s, "particle -1").
"""

import numpy as np
import pytest

from claysed.engine import load_config, simulate
from claysed.errors import SimulationError
from claysed.engine import run


def _min_gap_all_frames(traj):
    from scipy.spatial import cKDTree

    r, width, worst = traj.initial.radius, traj.initial.box_width, np.inf
    for frame in range(traj.times.size):
        x, y = traj.x[frame], traj.y[frame]
        tree = cKDTree(np.column_stack([x, y]), boxsize=[width, 1e9])
        pairs = tree.query_pairs(2 * r.max() + 1e-8, output_type="ndarray")
        i, j = pairs[:, 0], pairs[:, 1]
        dx = x[j] - x[i]
        dx -= width * np.round(dx / width)
        worst = min(worst, float((np.hypot(dx, y[j] - y[i]) - r[i] - r[j]).min()))
    return worst


@pytest.mark.parametrize("ionic_strength", [1.0, 0.01])
def test_short_cutoff_run_passes_the_corrector_fault_time(ionic_strength):
    # the paper run with the settings, past t = 0.41 s where it used to stop
    cfg = load_config({"physics": {"ionic_strength": ionic_strength, "surface_potential": 0.05},
                       "numerics": {"interaction_cutoff": 5.0e-8, "duration": 0.5}, "seed": 1})
    traj = simulate(cfg, progress=False)
    assert traj.times[-1] == pytest.approx(0.5)
    # no pair anywhere deeper than the Born wall allows
    assert _min_gap_all_frames(traj) >= cfg.physics.born_gap - cfg.numerics.max_born_penetration
    # the guard acted: some corrector moves were refused and retried with a smaller step
    assert traj.counters["corrector_rejections"] > 0


FLOOR = {
    "physics": {"double_layer_model": "none", "van_der_waals_model": "none"},
    "particles": {"num_particles": 400, "diameter_min": 1.0e-6, "diameter_max": 1.0e-6},
    "domain": {"box_width": 4.0e-3, "box_height": 5.0e-6, "top_boundary": "wall"},
    "numerics": {"bonding": False, "duration": 1.0, "frame_interval": 0.25},
}


@pytest.mark.parametrize("placement", ["jittered_lattice", "random"])
def test_hard_floor_without_pair_forces_runs_to_its_end(placement):
    raw = {k: dict(v) for k, v in FLOOR.items()}
    raw["particles"]["placement"] = placement
    traj = simulate(load_config(raw), progress=False)
    assert traj.times[-1] == 1.0
    r = traj.initial.radius
    lowest = traj.y[-1] - r
    assert lowest.min() >= 0.0  # the floor holds (a constraint: exactly on it, never below)
    # 1 um kaolinite settles at 1.0e-6 m/s (Stokes): in 1 s, particles that started more
    # than 1 um above the floor have fallen 1 s x v_Stokes (within 1 %)
    v_stokes = (2650 - 997) * 9.80665 * (1e-6) ** 2 / (18 * 0.89e-3)
    high = (traj.y[0] - r) > 1.5e-6
    fallen = traj.y[0][high] - traj.y[-1][high]
    assert np.median(fallen) == pytest.approx(v_stokes * 1.0, rel=0.01)
    assert (traj.y[-1] - r)[(traj.y[0] - r) < 0.5 * v_stokes].max() == pytest.approx(0.0, abs=1e-15)


def test_step_collapse_at_the_floor_names_the_floor():
    # a sticky floor still bounds the step by the gap to it: with a step floor far above
    # what a 1 um particle's approach needs, the fault names the particle and the floor
    with pytest.raises(SimulationError, match=r"particle 0 and the floor; dt = .* s, limiting gap .* m"):
        cfg = load_config({"physics": {"double_layer_model": "none", "van_der_waals_model": "none"},
                           "particles": {"num_particles": 1, "diameter_min": 1e-6, "diameter_max": 1e-6},
                           "domain": {"box_width": 5e-6, "box_height": 5e-6},
                           "numerics": {"duration": 4.0, "frame_interval": 1.0, "min_time_step": 1e-3}})
        simulate(cfg, progress=False)


def test_fault_parties_are_named_in_words():
    assert run._who(3, -2) == "particle 3 and the floor"
    assert run._who(3, 7) == "particles 3 and 7"
    assert run._who(3, -1) == "particle 3"
