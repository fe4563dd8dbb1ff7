"""benchmarks/hydro_benchmark.py's --same-states branches start from complete copies.

The benchmark times both option sets from copies of a run's state (``_clone``).  If a copy
shared an array with the run, advancing one would move the other, and each branch would
start from a state the run never had.  Checked here on a small lubricated Brownian run
(Kirkwood-Riseman on, bonds formed): the copy and the run, advanced over the same interval
one after the other, end with the same bits, and the copy made before is untouched by the
run's advance.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np

from claysed.engine import brownian, state
from claysed.engine.run import force_chunks

BENCHMARK = Path(__file__).resolve().parents[1] / "benchmarks" / "hydro_benchmark.py"


def _benchmark():
    spec = importlib.util.spec_from_file_location("hydro_benchmark", BENCHMARK)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _arrays(record):
    """Every array of a record, depth first."""
    if isinstance(record, np.ndarray):
        return [record]
    return [a for field in record for a in _arrays(field)]


def test_branch_copies_are_complete_and_independent():
    bench = _benchmark()
    p, b, w = bench._records(bench._config(1.0, 0.02, True, bench.OPTIONS["on"], particles=80))
    counters, fault, bounds = np.zeros(state.NUM_COUNTERS, np.int64), np.zeros(5), force_chunks(b.x.size, 1)
    status, _ = brownian.advance(b, p, w, 0.0, 0.01, 2_000_000_000, counters, fault, bounds)
    assert status == 0 and counters[state.C_PRIMARY] > 0  # clusters, so the rigid-body arrays are in use

    b2, w2, c2 = bench._clone(b), bench._clone(w), counters.copy()
    before = [a.copy() for a in _arrays(b2) + _arrays(w2)]
    assert not any(np.shares_memory(a, c) for a, c in zip(_arrays(b) + _arrays(w), _arrays(b2) + _arrays(w2)))

    status, _ = brownian.advance(b, p, w, 0.01, 0.02, 2_000_000_000, counters, fault, bounds)
    assert status == 0
    for kept, now in zip(before, _arrays(b2) + _arrays(w2)):
        np.testing.assert_array_equal(kept, now)  # the run's advance left the copy alone

    status, _ = brownian.advance(b2, p, w2, 0.01, 0.02, 2_000_000_000, c2, np.zeros(5), bounds)
    assert status == 0
    np.testing.assert_array_equal(c2, counters)
    np.testing.assert_array_equal(b2.x, b.x)
    np.testing.assert_array_equal(b2.y, b.y)
    np.testing.assert_array_equal(b2.label, b.label)
