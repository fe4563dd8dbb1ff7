"""A long property-based search of the run-config space (issue 20); prints what it found.

Draws run configs from the engine's own ranges and choices (``tests/config_space.py``
says how), runs each to its end with a step limit as the wall-clock guard, and counts the
outcomes: finished, refused before the run (by the ``section.key`` its message names), too
slow (the step limit), and anything that breaks the guarantee of docs/guarantees.md: a
fault, a crash or a refusal naming no key.  Each broken class (same kind, same message with
the numbers taken out) is then reduced to a minimal reproducer, printed as YAML: keys are put
back to their defaults one at a time, and the particle count and duration halved, as long as
the outcome stays in its class (a greedy reduction of the first config seen; the suite's
``tests/test_config_search.py`` has hypothesis shrink a failure itself).

    nice -n 10 .venv/bin/python benchmarks/config_search.py [--draws 2000] [--seed 20]

The draws are deterministic for a given ``--seed``.  This script prints and never asserts;
the suite's bounded version is ``tests/test_config_search.py``.
"""

from __future__ import annotations

import argparse
import collections
import re
import sys
import time
from pathlib import Path

import yaml
from hypothesis import HealthCheck, Phase, given, seed, settings

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from config_space import BROKEN, MAX_STEPS, outcome, run_configs  # noqa: E402

_NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:e[-+]?\d+)?", re.IGNORECASE)


def signature(kind: str, detail: str) -> str:
    """A broken outcome's class: its kind and message with every number replaced by #."""
    return f"{kind}: {_NUMBER.sub('#', detail)}"


def _copy(raw: dict) -> dict:
    return {s: dict(v) if isinstance(v, dict) else v for s, v in raw.items()}


def _without(raw: dict, section: str, key: str) -> dict:
    out = _copy(raw)
    if section == "seed":
        del out["seed"]
    else:
        del out[section][key]
    return out


def reduce(raw: dict, same) -> dict:
    """Greedy reduction: drop keys (back to their defaults) one at a time, then halve the
    particle count and the duration (keeping the frame count), while ``same(config)`` holds."""
    changed = True
    while changed:
        changed = False
        keys = [("seed", None)] if "seed" in raw else []
        keys += [(s, k) for s, v in raw.items() if isinstance(v, dict) for k in v
                 if (s, k) not in {("particles", "num_particles"), ("numerics", "duration"),
                                   ("numerics", "frame_interval")}]
        for section, key in keys:
            candidate = _without(raw, section, key)
            if same(candidate):
                raw, changed = candidate, True
        n = raw["particles"]["num_particles"]
        if n > 1:
            candidate = _copy(raw)
            candidate["particles"]["num_particles"] = max(1, n // 2)
            if same(candidate):
                raw, changed = candidate, True
        num = raw["numerics"]
        frames = round(num["duration"] / num["frame_interval"])
        candidate = _copy(raw)
        candidate["numerics"]["duration"] = num["duration"] / 2
        candidate["numerics"]["frame_interval"] = num["duration"] / 2 / frames
        if num["duration"] / 2 > 1e-6 and same(candidate):
            raw, changed = candidate, True
    return raw


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--draws", type=int, default=2000)
    parser.add_argument("--seed", type=int, default=20)
    args = parser.parse_args(argv)

    counts: collections.Counter[str] = collections.Counter()
    refused_by: collections.Counter[str] = collections.Counter()
    broken: dict[str, tuple[dict, str]] = {}
    started = time.perf_counter()

    @seed(args.seed)
    @settings(max_examples=args.draws, phases=(Phase.generate,), database=None, deadline=None,
              suppress_health_check=list(HealthCheck))
    @given(run_configs())
    def search(raw):
        kind, detail = outcome(raw)
        counts[kind] += 1
        if kind == "refused":
            refused_by[detail] += 1
        elif kind in BROKEN:
            broken.setdefault(signature(kind, detail), (raw, detail))
        done = sum(counts.values())
        if done % 250 == 0:
            print(f"  {done} draws, {time.perf_counter() - started:.0f} s: {dict(counts)}", file=sys.stderr, flush=True)

    search()
    elapsed = time.perf_counter() - started
    total = sum(counts.values())
    print(f"config search: {total} draws (seed {args.seed}, at most {MAX_STEPS} steps per frame) in {elapsed:.0f} s")
    for kind in ("finished", "refused", "too_slow", "fixed_step_fault", *BROKEN):
        print(f"  {kind:16s} {counts[kind]:6d}")
    print("refused before the run, by the key the message names first:")
    for key, count in refused_by.most_common():
        print(f"  {count:6d}  {key}")
    print(f"broken classes: {len(broken)}")
    for number, (cls, (raw, detail)) in enumerate(sorted(broken.items()), 1):
        print(f"\n[{number}] {cls}\n  first seen: {detail}")
        shrunk = reduce(raw, lambda r, cls=cls: signature(*outcome(r)) == cls)
        print("  minimal config:\n" + "\n".join("    " + line for line in yaml.safe_dump(shrunk).splitlines()))
        print(f"  outcome: {outcome(shrunk)[1]}")


if __name__ == "__main__":
    main()
