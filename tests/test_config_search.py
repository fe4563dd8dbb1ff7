"""Every valid run config finishes, or is refused before the run naming the key (issue 20).

``test_every_drawn_config_finishes_or_is_refused_naming_a_key`` is a property-based search
of the run-config space (``tests/config_space.py`` says how configs are drawn): a bounded,
derandomised number of draws, so CI is deterministic.  A fault, a crash or a refusal that
names no key fails it, and hypothesis shrinks the config to a minimal reproducer.
``benchmarks/config_search.py`` runs thousands of draws.

The other tests hold what the searches found (docs/guarantees.md lists them): each config is
the reduced one the search printed, and each refusal is checked against the run it prevents
(with the check taken out, the same config stops at the fault the refusal names in advance).
"""

from __future__ import annotations

import re

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings

from claysed.engine import config as config_module
from claysed.engine import initial, load_config, neighbours, run, simulate
from claysed.errors import ConfigError, SimulationError

from config_space import BROKEN, KEY, outcome, run_configs
from engine_helpers import run_particles

# 150 derandomised draws take ~10 s on the 2-core machine (most are refused or short)
SEARCH_EXAMPLES = 150


@settings(max_examples=SEARCH_EXAMPLES, derandomize=True, database=None, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(run_configs())
def test_every_drawn_config_finishes_or_is_refused_naming_a_key(raw):
    kind, detail = outcome(raw)
    assert kind not in BROKEN, f"{kind}: {detail}"


def test_the_search_space_reaches_runs_and_refusals():
    # the strategy is not vacuous: derandomised draws include finished runs and refusals
    # by the consistency checks (the long search's counts are in docs/guarantees.md)
    from hypothesis import Phase, seed

    kinds: list[str] = []

    @seed(0)
    @settings(max_examples=60, phases=(Phase.generate,), database=None, deadline=None,
              suppress_health_check=list(HealthCheck))
    @given(run_configs())
    def draw(raw):
        kinds.append(outcome(raw)[0])

    draw()
    assert kinds.count("finished") >= 5 and kinds.count("refused") >= 5, kinds


def _refusal(raw) -> str:
    with pytest.raises(ConfigError) as error:
        simulate(load_config(raw), progress=False)
    return str(error.value)


# -- a Born wall too soft for the largest pair ------------------------------------------
# Found: default physics with particles.diameter_max = 67 um (the default wall, 100 N/m,
# holds pairs up to ~3 um); also soft walls (born_stiffness 1e-3 N/m) against strong van der
# Waals.  It stopped at the first primary bond: "Born-wall penetration ... gap = 5e-10 m".
# Here: two 20 um particles 20 nm apart, which van der Waals (no double layer) pulls into
# contact at once.
def _big_pair(tmp_path, born_stiffness=100.0):
    return run_particles(tmp_path, [30e-6, 50.02e-6], [30e-6, 30e-6], [20e-6, 20e-6], box=(100e-6, 100e-6),
                         physics={"double_layer_model": "none", "born_stiffness": born_stiffness},
                         numerics={"duration": 0.01, "frame_interval": 0.01})


def test_born_wall_too_soft_for_the_largest_pair_is_refused(tmp_path, monkeypatch):
    with pytest.raises(ConfigError) as error:
        _big_pair(tmp_path)
    message = str(error.value)
    assert message.startswith("physics.born_stiffness = 100 N/m cannot hold two particles of "
                              "particles.diameter_max = 2e-05 m"), message
    need = float(re.search(r"must exceed ([0-9.e+-]+) N/m", message)[1])
    # the refusal is the run's own fault, found before the run
    monkeypatch.setattr(config_module, "_check_born_wall", lambda config: None)
    with pytest.raises(SimulationError, match="Born-wall penetration beyond numerics.max_born_penetration; "
                                              "particles 0 and 1; gap = 5e-10 m"):
        _big_pair(tmp_path)
    monkeypatch.undo()
    # and a wall 2 % stiffer than the stated minimum holds the bond: the run finishes
    traj = _big_pair(tmp_path, born_stiffness=1.02 * need)
    assert traj.times[-1] == pytest.approx(0.01)
    assert traj.counters["primary_bonds"] == 1


def test_soft_born_wall_without_bonding_counts_the_weight_above():
    # without bonding nothing holds a resting particle rigidly: the wall carries the
    # buoyant weight of the other particles too, and the message says so
    raw = {"physics": {"double_layer_model": "none", "van_der_waals_model": "none", "born_stiffness": 1e-4,
                       "gravity": 1000.0, "solid_density": 10000.0},
           "particles": {"num_particles": 100, "diameter_min": 1e-5, "diameter_max": 1e-5},
           "numerics": {"bonding": False, "duration": 0.01, "frame_interval": 0.01}}
    message = _refusal(raw)
    assert "and the buoyant weight of the other particles" in message and "physics.born_stiffness" in message


# -- numerics.max_born_penetration beyond physics.born_gap ------------------------------
# Found: a threshold of 4.2 nm below a 0.6 nm wall lets pairs overlap; the step collapsed
# at a 0.04 nm gap ("time step collapsed below numerics.min_time_step").
DEEP = {"physics": {"born_stiffness": 0.018322103400082033, "double_layer_prefactor_scale": 0.011622146406813765},
        "particles": {"num_particles": 10},
        "numerics": {"max_born_penetration": 4.211922482338505e-09, "bonding": False,
                     "duration": 0.016282279022346843, "frame_interval": 0.005427426340782281}}


def test_penetration_threshold_beyond_the_wall_is_refused(monkeypatch):
    message = _refusal(DEEP)
    assert message == ("numerics.max_born_penetration = 4.21192e-09 m must be smaller than physics.born_gap = "
                       "6e-10 m (deeper, particles would overlap)")
    monkeypatch.setattr(config_module, "_check_born_wall", lambda config: None)
    with pytest.raises(SimulationError, match="time step collapsed"):
        simulate(load_config(DEEP), progress=False)


# -- a pair that starts deeper in the wall than the threshold ---------------------------
# Found: 1 nm particles in a viscous liquid with particles.min_initial_gap = 0.1 nm stopped
# at t = 0.
CLOSE = {"physics": {"viscosity": 1.0},
         "particles": {"num_particles": 50, "diameter_min": 1e-9, "diameter_max": 1e-9, "min_initial_gap": 1e-10},
         "numerics": {"duration": 1e-6, "frame_interval": 1e-6}}


def test_initial_pair_deeper_than_the_threshold_is_refused(monkeypatch):
    message = _refusal(CLOSE)
    assert re.fullmatch(r"particles.min_initial_gap: initial particles \d+ and \d+ start [0-9.e+-]+ m apart, deeper in the Born wall than "
                        r"physics.born_gap - numerics.max_born_penetration = 5e-10 m allows; raise "
                        r"particles.min_initial_gap to at least that \(\d+ such pair\(s\) in all\)", message), message
    original = initial.check_initial_state
    monkeypatch.setattr(run, "check_initial_state", lambda state, periodic, deepest=0.0, periodic_y=False: original(state, periodic))
    with pytest.raises(SimulationError, match=r"at t = 0 s: Born-wall penetration"):
        simulate(load_config(CLOSE), progress=False)


# -- particles too mobile for the Born wall ---------------------------------------------
# Found: 4 pm - 1 nm particles starting 0.1 nm apart (inside the wall) collapsed the step at
# t = 0 ("dt = 2.64e-15 s"); without bonding, 0.01-1 nm particles once in contact.
TINY = {"particles": {"num_particles": 12, "diameter_min": 4.242543301702488e-12, "diameter_max": 1e-9,
                      "min_initial_gap": 1e-10},
        "numerics": {"duration": 1.8894143818731796e-06, "frame_interval": 1.8894143818731796e-06,
                     "max_born_penetration": 2.781425169520605e-10}}


def test_particles_too_mobile_for_the_born_wall_are_refused(monkeypatch):
    message = _refusal(TINY)
    assert message.startswith("particles.diameter_min = 4.24254e-12 m is too mobile for the Born wall: two such "
                              "particles in contact need steps of "), message
    monkeypatch.setattr(config_module, "_check_born_wall", lambda config: None)
    with pytest.raises(SimulationError, match="time step collapsed below numerics.min_time_step"):
        simulate(load_config(TINY), progress=False)


# -- a box far larger than its particles ------------------------------------------------
# Found: the cell list allocated (box / cell)^2 cells: 10 nm particles in a 1 m box raised
# MemoryError.  Cells are now at most ~4 per particle.
def test_huge_box_of_tiny_particles_runs():
    raw = {"particles": {"num_particles": 10, "diameter_min": 1e-8, "diameter_max": 1e-8},
           "domain": {"box_width": 1.0, "box_height": 1.0}, "numerics": {"duration": 0.01, "frame_interval": 0.01}}
    traj = simulate(load_config(raw), progress=False)
    assert traj.times[-1] == 0.01


@pytest.mark.parametrize("periodic", [True, False])
def test_capped_cell_list_finds_every_pair(periodic):
    # the neighbour list of a sparse box (cells enlarged by the cap) equals brute force
    rng = np.random.default_rng(3)
    n, box, reach = 60, 1e-3, 2e-5
    x, y = rng.uniform(0, box, n), rng.uniform(0, box, n)
    x[:20], y[:20] = 5e-4 + rng.uniform(0, 5e-5, 20), 5e-4 + rng.uniform(0, 5e-5, 20)  # a dense patch
    radius = np.full(n, 1e-6)
    start, idx = neighbours.build_neighbours(x, y, radius, np.arange(n), box, periodic, reach)
    found = {(i, int(j)) for i in range(n) for j in idx[start[i]:start[i + 1]]}
    dx = x[None, :] - x[:, None]
    if periodic:
        dx -= box * np.round(dx / box)
    gap = np.hypot(dx, y[None, :] - y[:, None]) - 2e-6
    expected = {(i, j) for i in range(n) for j in range(i + 1, n) if gap[i, j] < reach}
    assert found == expected and len(expected) > 20


# -- a particle settling through one it had not listed ----------------------------------
# Found: 1.5 um particles of 7.9 g/cm3 at g = 77 m/s2 settle 0.75 um in a 10 ms step, past
# the 0.26 um reach (cutoff + skin) of the list: one fell through a deposited particle
# ("Born-wall penetration ... gap = -1.84e-07 m").  The step now bounds unlisted pairs too.
FAST = {"physics": {"ionic_strength": 1.0, "surface_potential": -0.34797968560020454,
                    "water_density": 955.0594278127423, "solid_density": 7907.839959445735,
                    "gravity": 77.35158558130189},
        "particles": {"diameter_max": 1.497200736567929e-06, "placement": "lattice",
                      "min_initial_gap": 4.2297906486956914e-08, "num_particles": 38,
                      "diameter_min": 1.497200736567929e-06},
        "domain": {"aspect_ratio": 1.0023052380778996, "top_boundary": "wall"},
        "numerics": {"duration": 0.14175192303052483, "displacement_fraction": 0.10556837625645041,
                     "frame_interval": 0.07087596151526242, "interaction_cutoff": 6.354625877794251e-08},
        "seed": 1756574}


def test_fast_settling_past_the_list_reach_runs_without_overlap():
    traj = simulate(load_config(FAST), progress=False)
    assert traj.times[-1] == pytest.approx(FAST["numerics"]["duration"])
    cfg, r = traj.config, traj.initial.radius
    for frame in range(traj.times.size):
        x, y = traj.x[frame], traj.y[frame]
        dx = x[None, :] - x[:, None]
        dx -= traj.initial.box_width * np.round(dx / traj.initial.box_width)
        gap = np.hypot(dx, y[None, :] - y[:, None]) - r[:, None] - r[None, :]
        np.fill_diagonal(gap, np.inf)
        assert gap.min() >= cfg.physics.born_gap - cfg.numerics.max_born_penetration


def test_key_pattern_names_sections_and_seed():
    assert KEY.search("physics.born_stiffness = 1 N/m ...")[0] == "physics.born_stiffness"
    assert KEY.search("seed must be a whole number")[0] == "seed"
    assert KEY.search("initial particles outside the box") is None
