"""The run-config space of the property-based search (issue 20), as hypothesis strategies.

Used by ``tests/test_config_search.py`` (a bounded, derandomised search in the suite) and
``benchmarks/config_search.py`` (thousands of draws).  The guarantee they check is stated in
docs/guarantees.md: a config that :func:`claysed.engine.load_config` accepts either runs to
its end or is refused before the first step by a ``ConfigError`` naming a ``section.key``.

How a run config is drawn
-------------------------
Every key of every section of :class:`claysed.engine.config.RunConfig` is visited, so the
search follows the schema as it grows: a key in ``config._CHOICES`` draws one of its
choices, a key in ``config._RANGES`` a number from its range, a boolean ``True``/``False``,
and each key keeps its dataclass default with probability ~1/2 (hypothesis shrinks towards
the default, so a shrunk reproducer lists only the keys that matter).  A key with a default
of ``None`` (``domain.box_width``, ``numerics.fixed_time_step``) is either left unset or
drawn from its range.  Keys of another kind (a new integer or string) keep their default.

Where the full range would only produce trivially refused or hours-long runs, the draw uses
a sub-range of the allowed one, or ties a key to another (``_SUBRANGES`` and
:func:`run_configs` below); each such choice is listed here:

* ``particles.num_particles`` 1-100 and ``numerics.duration`` 1e-4-10 s, log-uniform, in
  1-4 frames: a draw runs in about a second.  ``max_steps_per_frame`` (``MAX_STEPS``) is the
  wall-clock guard: a draw that would need more steps stops with "step limit reached" and is
  counted as *too slow*, not as a fault.
* Numbers spanning decades (sizes, gaps, rates, steps, stiffness) are log-uniform over a
  sub-range whose lower end is where the physics stops meaning anything (a 1 nm particle,
  a 1e-4 N/m Born wall, a 1e-4 mol/L electrolyte); a range that includes 0 also draws 0.
* ``particles.diameter_min`` is ``diameter_max`` times 1e-3-1; ``numerics.capture_gap`` is
  ``physics.born_gap`` (2e-10-3e-9 m) times 1.05-20 and ``numerics.interaction_cutoff``
  ``capture_gap`` times 1.2-1e4 (a draw that leaves one of them at its default can still be
  refused for the order of the two); ``domain.box_width`` and ``box_height`` are mostly
  drawn together (alone: refused).
  Without these ties most draws would be refused by the consistency checks.
* ``numerics.min_time_step`` and ``numerics.max_born_penetration`` are fault thresholds:
  the run is *asked* to stop when the step falls below the first or a pair sinks deeper than
  the second into the Born wall.  They are drawn at or looser than their defaults (1e-20 to
  1e-14 s; from 1e-10 m to a little beyond ``physics.born_gap``, where it is refused); a
  threshold tighter than its default stops a run by request, which
  ``tests/test_reliability_faults.py`` checks.
* ``numerics.fixed_time_step`` is drawn (1e-12-1e-3 s), but a fault in that diagnostic
  mode is counted apart (``fixed_step_fault``), not as broken: plain explicit Euler at a
  given step cannot be held to any bound.  A crash in that mode still breaks the guarantee.
* ``particles.initial_state_csv`` stays unset (a file of particles is checked by the CSV
  reader, docs/guarantees.md); ``numerics.checkpoint_interval`` is drawn but no checkpoint
  is written.
"""

from __future__ import annotations

import dataclasses
import math
import re
from typing import Any

from hypothesis import strategies as st

from claysed.engine import config as cfg
from claysed.errors import ConfigError, SimulationError

# Steps allowed per stored frame: the wall-clock guard of one draw (~1 s at 100 particles).
MAX_STEPS = 20_000
MAX_PARTICLES = 100
MAX_FRAMES = 4

# key -> (low, high): a log-uniform sub-range of the allowed range (see the module docstring)
_SUBRANGES: dict[str, tuple[float, float]] = {
    "physics.ionic_strength": (1e-4, 10.0),
    "physics.hamaker_constant": (1e-22, 1e-18),
    "physics.viscosity": (1e-5, 1.0),
    "physics.gravity": (1e-2, 1e3),
    "physics.born_gap": (2e-10, 3e-9),
    "physics.born_stiffness": (1e-4, 1e6),
    "physics.double_layer_prefactor_scale": (1e-3, 1.0),
    "particles.diameter_max": (1e-9, 1e-4),
    "particles.min_initial_gap": (1e-10, 1e-5),
    "domain.area_fraction": (1e-3, 0.6),
    "domain.aspect_ratio": (0.01, 100.0),
    "domain.box_width": (1e-7, 1.0),
    "domain.box_height": (1e-7, 1.0),
    "numerics.duration": (1e-4, 10.0),
    "numerics.interaction_cutoff": (1e-9, 1e-5),
    "numerics.neighbour_skin": (1e-10, 1e-5),
    "numerics.secondary_bond_rate": (1e-3, 1e15),
    "numerics.stiffness_factor": (1e-3, 1.0),
    "numerics.displacement_fraction": (1e-3, 0.5),
    "numerics.max_time_step": (1e-8, 1e3),
    "numerics.min_time_step": (1e-20, 1e-14),
    "numerics.checkpoint_interval": (1.0, 1e6),
    "numerics.fixed_time_step": (1e-12, 1e-3),
}
# keys drawn by run_configs itself, tied to another key
_TIED = {"particles.num_particles", "particles.diameter_min", "numerics.frame_interval", "numerics.capture_gap",
         "numerics.interaction_cutoff", "numerics.max_born_penetration", "particles.initial_state_csv"}

KEY = re.compile(r"\b(?:physics|particles|domain|numerics)\.[a-z_]+\b|\bseed\b")


def _log_uniform(low: float, high: float) -> st.SearchStrategy[float]:
    return st.floats(math.log10(low), math.log10(high)).map(lambda e: min(max(10.0**e, low), high))


def _number(key: str) -> st.SearchStrategy[float]:
    """A value of a bounded float key: log-uniform over its sub-range, or uniform over its
    allowed range; 0 too where the range includes it."""
    low, high, inclusive = cfg._RANGES[key]
    if key in _SUBRANGES:
        value = _log_uniform(*_SUBRANGES[key])
    elif low > 0 and high / low > 100:
        value = _log_uniform(low, high)
    else:
        value = st.floats(low, high, exclude_min=not inclusive)
    return st.one_of(value, st.just(0.0)) if inclusive and low == 0 else value


def _value(key: str, default: Any) -> st.SearchStrategy[Any] | None:
    """The strategy of one key, or None to keep its default."""
    if key in cfg._CHOICES:
        return st.sampled_from(cfg._CHOICES[key])
    if key in cfg._RANGES:
        number = _number(key)
        return st.one_of(st.none(), number) if default is None else number
    if isinstance(default, bool):
        return st.booleans()
    return None


@st.composite
def run_configs(draw) -> dict[str, Any]:
    """A raw run config (nested dict for ``load_config``) holding only the keys whose drawn
    value differs from the default."""
    raw: dict[str, Any] = {}
    for section, cls in cfg._SECTIONS.items():
        values = {}
        for f in dataclasses.fields(cls):
            key = f"{section}.{f.name}"
            default = f.default if f.default is not dataclasses.MISSING else f.default_factory()
            strategy = None if key in _TIED else _value(key, default)
            if strategy is not None and draw(st.booleans()):
                value = draw(strategy)
                if value != default:
                    values[f.name] = value
        raw[section] = values
    physics, particles, domain, numerics = (raw[s] for s in ("physics", "particles", "domain", "numerics"))
    particles["num_particles"] = draw(st.integers(1, MAX_PARTICLES))
    if "diameter_max" in particles or draw(st.booleans()):
        dmax = particles.get("diameter_max", cfg.Particles.diameter_max)
        particles["diameter_min"] = min(dmax * draw(_log_uniform(1e-3, 1.0)), cfg._RANGES["particles.diameter_min"][1])
    for given, other in (("box_width", "box_height"), ("box_height", "box_width")):
        if given in domain and other not in domain and draw(st.sampled_from([True] * 7 + [False])):  # mostly both
            domain[other] = draw(_number(f"domain.{other}"))
    numerics.setdefault("duration", draw(_log_uniform(*_SUBRANGES["numerics.duration"])))
    numerics["frame_interval"] = numerics["duration"] / draw(st.integers(1, MAX_FRAMES))
    if "born_gap" in physics or draw(st.booleans()):
        born_gap = physics.get("born_gap", cfg.Physics.born_gap)
        numerics["capture_gap"] = min(born_gap * draw(_log_uniform(1.05, 20.0)), cfg._RANGES["numerics.capture_gap"][1])
    if draw(st.booleans()):  # a fault threshold: at or looser than the default, mostly inside the wall
        born_gap, default = physics.get("born_gap", cfg.Physics.born_gap), cfg.Numerics.max_born_penetration
        numerics["max_born_penetration"] = min(default + (born_gap - default) * draw(st.floats(0.0, 1.1)),
                                               cfg._RANGES["numerics.max_born_penetration"][1])
    if draw(st.booleans()):
        capture = numerics.get("capture_gap", cfg.Numerics.capture_gap)
        numerics["interaction_cutoff"] = min(capture * draw(_log_uniform(1.2, 1e4)),
                                             cfg._RANGES["numerics.interaction_cutoff"][1])
    if draw(st.booleans()):
        raw["seed"] = draw(st.integers(0, 2**31 - 1))
    return {k: v for k, v in raw.items() if v != {}}


def outcome(raw: dict[str, Any]) -> tuple[str, str]:
    """Run one drawn config to its end; returns (kind, detail):

    * ``finished``, ``""``;
    * ``refused``, the first ``section.key`` the ConfigError names (load_config or the
      initial state, before the first step);
    * ``too_slow``, the step-limit message (``MAX_STEPS`` steps in one frame);
    * ``fixed_step_fault``, the message of a fault in the fixed-step diagnostic mode
      (``numerics.fixed_time_step``: explicit Euler at the step the user gives, with no
      adaptivity, overshoots when that step is too long for the forces met; the fault
      says so, as docs/guarantees.md states);
    * ``unnamed_refusal`` (a ConfigError naming no key), ``fault`` (a SimulationError) or
      ``crash`` (any other exception), the message: each breaks the guarantee.
    """
    from claysed.engine import load_config, simulate

    try:
        config = load_config(raw)
        simulate(config, progress=False, max_steps_per_frame=MAX_STEPS)
    except ConfigError as error:
        key = KEY.search(str(error))
        return ("refused", key[0]) if key else ("unnamed_refusal", str(error))
    except SimulationError as error:
        if "step limit reached" in str(error):
            return "too_slow", str(error)
        if config.numerics.fixed_time_step is not None:
            return "fixed_step_fault", str(error)
        return "fault", str(error)
    except Exception as error:  # noqa: BLE001 -- a crash of any kind is what the search looks for
        return "crash", f"{type(error).__name__}: {error}"
    return "finished", ""


BROKEN = ("unnamed_refusal", "fault", "crash")  # each breaks the guarantee
