"""The neighbour list: one-pass and two-pass builds agree, the rebuild test, and a Brownian
trajectory that does not depend on the skin (the list's contents and rebuild times)."""

from __future__ import annotations

import numpy as np
import pytest

from claysed.engine import load_config, neighbours, simulate


def _system(n=400, seed=3):
    rng = np.random.default_rng(seed)
    box = 30e-6
    x = rng.uniform(0.0, box, n)
    y = rng.uniform(0.0, 2 * box, n)
    radius = rng.uniform(0.025e-6, 0.5e-6, n)
    label = np.arange(n)
    label[1::7] = label[0::7][: label[1::7].size]  # some pairs share a group: never listed
    return x, y, radius, label, box


@pytest.mark.parametrize("periodic", [True, False])
def test_one_pass_build_equals_the_two_pass_build(periodic):
    x, y, radius, label, box = _system()
    reach = 1.6e-6
    start, idx = neighbours.build_neighbours(x, y, radius, label, box, periodic, reach)
    assert idx.size > 0
    # two passes, the buffer exactly full, larger, and too small (the two-pass fallback)
    for capacity in (0, idx.size, 2 * idx.size + 7, idx.size // 3, 1):
        s1, i1 = neighbours.build_neighbours(x, y, radius, label, box, periodic, reach, 1.0, False, capacity)
        np.testing.assert_array_equal(s1, start)
        np.testing.assert_array_equal(i1, idx)
        # in parallel row chunks (odd and uneven bounds too), appended or counted and filled
        for bounds in ([0, 200, 400], [0, 1, 133, 399, 400], [0, 57, 58, 301, 400]):
            s2, i2 = neighbours.build_neighbours(x, y, radius, label, box, periodic, reach, 1.0, False, capacity,
                                                 np.array(bounds))
            np.testing.assert_array_equal(s2, start)
            np.testing.assert_array_equal(i2, idx)
    # and the list is what a brute-force search over all pairs gives
    dx = x[None, :] - x[:, None]
    if periodic:
        dx -= box * np.floor(dx / box + 0.5)
    gap = np.hypot(dx, y[None, :] - y[:, None]) - radius[:, None] - radius[None, :]
    want = {(i, j) for i, j in zip(*np.nonzero(np.triu(gap < reach, 1))) if label[i] != label[j]}
    got = {(i, int(j)) for i in range(x.size) for j in idx[start[i]:start[i + 1]]}
    assert got == want


def _brute_force(x, y, radius, label, box_w, periodic, reach, box_h, periodic_y):
    dx = x[None, :] - x[:, None]
    if periodic:
        dx -= box_w * np.floor(dx / box_w + 0.5)
    dy = y[None, :] - y[:, None]
    if periodic_y:
        dy -= box_h * np.floor(dy / box_h + 0.5)
    gap = np.hypot(dx, dy) - radius[:, None] - radius[None, :]
    return {(i, j) for i, j in zip(*np.nonzero(np.triu(gap < reach, 1))) if label[i] != label[j]}


# Boxes from one to many columns and bands wide: the half stencil's wrapped windows, a
# window that would overlap itself (the whole band once), one or two periodic bands
# (whose next band is itself or the other), and unwrapped images outside the box.
@pytest.mark.parametrize("periodic, periodic_y", [(True, False), (False, False), (True, True), (False, True)])
@pytest.mark.parametrize("box_w, box_h", [(1.5e-6, 12e-6), (4e-6, 3e-6), (7e-6, 5e-6), (11e-6, 2.5e-6),
                                          (25e-6, 9e-6)])
def test_list_is_the_brute_force_list_in_narrow_and_periodic_boxes(periodic, periodic_y, box_w, box_h):
    rng = np.random.default_rng(11)
    n = 220
    x, y = rng.uniform(0, box_w, n), rng.uniform(0, box_h, n)
    x[:10] += box_w * rng.integers(-2, 3, 10)  # images of the periodic axes, or outside the walls
    y[10:20] += box_h * rng.integers(-2, 3, 10)
    radius = rng.uniform(0.025e-6, 0.5e-6, n)
    label = np.arange(n)
    label[1::9] = label[0::9][: label[1::9].size]
    reach = 1.2e-6
    want = _brute_force(x, y, radius, label, box_w, periodic, reach, box_h, periodic_y)
    assert len(want) > 50
    for bounds in (None, np.array([0, n]), np.array([0, 1, 97, 219, 220])):
        for capacity in (0, 1, 10 * n):
            start, idx = neighbours.build_neighbours(x, y, radius, label, box_w, periodic, reach, box_h, periodic_y,
                                                     capacity, bounds)
            assert np.all(np.diff(start) >= 0) and start[-1] == idx.size
            rows = [idx[start[i]:start[i + 1]] for i in range(n)]
            assert all(np.all(np.diff(r) > 0) and np.all(r > i) for i, r in enumerate(rows))  # sorted, j > i
            assert {(i, int(j)) for i, r in enumerate(rows) for j in r} == want


def test_largest_closing_is_the_sum_of_the_two_largest_displacements():
    rng = np.random.default_rng(5)
    x0, y0 = rng.normal(size=300), rng.normal(size=300)
    x, y = x0 + rng.normal(scale=1e-3, size=300), y0 + rng.normal(scale=1e-3, size=300)
    d = np.sort(np.hypot(x - x0, y - y0))
    assert neighbours.largest_closing(x, y, x0, y0) == pytest.approx(d[-1] + d[-2], rel=1e-14)


def test_brownian_trajectory_does_not_depend_on_the_skin():
    # 10 mM: trap bonds form and break about once a step, so the list (grouped by
    # permanent cores), the barrier candidates (prefiltered by the gaps of the force pass)
    # and the rebuild test all act; the skin changes the list's contents and when it is
    # rebuilt, never the trajectory.
    runs = []
    for skin in (2e-7, 6e-7, 1.2e-6):
        cfg = load_config({"physics": {"brownian": True, "ionic_strength": 0.01}, "particles": {"num_particles": 300},
                           "numerics": {"duration": 0.03, "frame_interval": 0.01, "neighbour_skin": skin}})
        runs.append(simulate(cfg, progress=False))
    first = runs[0]
    assert first.counters["trap_bonds"] > 100 and first.counters["barrier_escapes"] > 100
    assert len({r.counters["neighbour_rebuilds"] for r in runs}) == 3
    for other in runs[1:]:
        np.testing.assert_array_equal(other.x, first.x)
        np.testing.assert_array_equal(other.y, first.y)
        np.testing.assert_array_equal(other.aggregate_id, first.aggregate_id)
        for key, value in first.counters.items():
            if key != "neighbour_rebuilds":
                assert other.counters[key] == value, key


def test_transpose_lists_each_column_in_increasing_rows():
    x, y, radius, label, box = _system()
    start, idx = neighbours.build_neighbours(x, y, radius, label, box, True, 1.6e-6)
    tstart, tpair, towner = neighbours.transpose_neighbours(start, idx)
    row_of = np.repeat(np.arange(x.size), np.diff(start))
    for j in range(x.size):
        entries = tpair[tstart[j]:tstart[j + 1]]
        # column j: every listed pair (i, j), by increasing i, each entry naming its j
        np.testing.assert_array_equal(entries, np.flatnonzero(idx == j))
        assert np.all(np.diff(row_of[entries]) > 0)
        assert np.all(towner[tstart[j]:tstart[j + 1]] == j)
    assert tstart[-1] == idx.size


@pytest.mark.parametrize("bounds", [[0, 400], [0, 1, 133, 399, 400]])
def test_barrier_candidates_are_the_pairs_whose_gap_ends_below_the_reach(bounds):
    from claysed.engine.brownian import _candidates

    x0, y0, radius, label, box = _system()
    reach = 0.4e-6
    start, idx = neighbours.build_neighbours(x0, y0, radius, label, box, True, 1.6e-6)
    row_of = np.repeat(np.arange(x0.size), np.diff(start))

    def gaps(x, y):
        dx = x[idx] - x[row_of]
        dx -= box * np.floor(dx / box + 0.5)
        return np.hypot(dx, y[idx] - y[row_of]) - radius[row_of] - radius[idx]

    rng = np.random.default_rng(11)
    x, y = x0 + rng.normal(scale=0.1e-6, size=x0.size), y0 + rng.normal(scale=0.1e-6, size=x0.size)
    mobile = np.ones(x0.size, np.bool_)
    mobile[label[::5]] = False  # some clusters deposited: a pair of two of them is no candidate
    gap0 = gaps(x0, y0)
    gap0[::9] = np.inf  # as the force pass leaves the pairs it skipped
    gap1 = gaps(x, y)
    moved = 2.0 * np.hypot(x - x0, y - y0).max()
    want = np.flatnonzero((gap1 < reach) & (gap0 < reach + moved) & (label[row_of] != label[idx])
                          & (mobile[label[row_of]] | mobile[label[idx]]))
    assert 20 < want.size < idx.size // 4
    got = _candidates(x, y, radius, label, mobile, start, idx, reach, box, True, 1.0, False, gap0, moved,
                      np.array(bounds))
    np.testing.assert_array_equal(got[:, 0], want)
    np.testing.assert_array_equal(got[:, 1], row_of[want])


def test_pairs_at_the_reach_are_listed_by_the_gap_test():
    """The build compares squared distances and takes the square root only within 10^-12
    of the edge: pairs placed at gaps within a few 10^-13 of the reach (the band where the
    two tests could disagree) are listed exactly when the gap, computed as every pass over
    the list computes it (sqrt(dx^2 + dy^2) - r_lo - r_hi, dx = x_hi - x_lo), is below it."""
    import math

    rng = np.random.default_rng(5)
    reach, pairs = 1.2e-6, 400
    r = rng.uniform(0.025e-6, 0.5e-6, (pairs, 2))
    theta = rng.uniform(0.0, 2.0 * np.pi, pairs)
    # the distance's relative offset from r1 + r2 + reach: within rounding of the edge for
    # half of the pairs (where a bare squared-distance test misjudges some), 3e-13 for the rest
    rel = rng.uniform(-1.0, 1.0, pairs) * np.where(np.arange(pairs) % 2 == 0, 1e-15, 3e-13)
    x, y, radius = np.empty(2 * pairs), np.empty(2 * pairs), r.ravel()
    for k in range(pairs):  # each pair alone in its own 20 um square
        x[2 * k], y[2 * k] = 20e-6 * (k % 20) + 5e-6, 20e-6 * (k // 20) + 5e-6
        dist = r[k, 0] + r[k, 1] + reach * (1.0 + rel[k])
        x[2 * k + 1], y[2 * k + 1] = x[2 * k] + dist * math.cos(theta[k]), y[2 * k] + dist * math.sin(theta[k])
    start, idx = neighbours.build_neighbours(x, y, radius, np.arange(2 * pairs), 400e-6, False, reach, 400e-6, False)
    got = {(i, int(j)) for i in range(x.size) for j in idx[start[i]:start[i + 1]]}
    want, band, bare = set(), 0, 0
    for k in range(pairs):
        lo, hi = 2 * k, 2 * k + 1
        dx, dy = x[hi] - x[lo], y[hi] - y[lo]
        near = math.sqrt(dx * dx + dy * dy) - radius[lo] - radius[hi] < reach
        if near:
            want.add((lo, hi))
        outer = radius[lo] + radius[hi] + reach
        band += abs(dx * dx + dy * dy - outer * outer) <= 1e-12 * outer * outer
        bare += (dx * dx + dy * dy < outer * outer) != near
    assert pairs // 4 < len(want) < 3 * pairs // 4  # both sides of the edge
    assert band > pairs // 4  # the square-root fallback decides these
    assert bare > 0  # and without it some would be misjudged
    assert got == want
