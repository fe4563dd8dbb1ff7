"""Figure 5 follows the run: rows from the grid, times from the duration, unless the config
sets them; times beyond the run, or two times showing one frame, are refused."""

from __future__ import annotations

import pytest

from claysed.errors import ConfigError
from claysed.figures.fig5 import default_rows, snapshot_times

PAPER_GRID = [(0.001, 0.05), (0.01, 0.05), (0.1, 0.05), (1.0, 0.05), (1.0, 0.1), (1.0, 0.15),
              (1.0, 0.2), (1.0, 0.25)]


def test_rows_of_the_paper_grid_are_low_middle_high_of_the_ionic_sweep():
    assert default_rows(PAPER_GRID) == (0.05, [0.001, 0.1, 1.0])


def test_rows_of_a_cross_grid_take_the_lowest_potential():
    cross = [(i, p) for i in (0.01, 0.1) for p in (0.1, 0.05)]
    assert default_rows(cross) == (0.05, [0.01, 0.1])


def test_default_times_are_start_seventh_half_end_of_the_run():
    assert snapshot_times(None, 7.0, 0.1) == [0.0, 1.0, 3.5, 7.0]
    # a short run: each frame once, the end included
    assert snapshot_times(None, 0.3, 0.1) == [0.0, 0.1, 0.3]
    assert snapshot_times(None, 2.0, 0.5) == [0.0, 0.5, 1.0, 2.0]


def test_given_times_snap_to_stored_frames():
    assert snapshot_times([0.0, 0.26, 2.0], 2.0, 0.1) == [0.0, 0.3, 2.0]


@pytest.mark.parametrize("times, message", [
    ([0.0, 1.0, 3.5, 7.0], r"3.5 s is beyond the run \(simulation.numerics.duration = 2 s\)"),
    ([0.0, 1.0, 1.02], r"1.02 s and another time both show the frame at 1 s \(frames every 0.1 s\)"),
])
def test_times_that_would_not_show_what_was_asked_are_refused(times, message):
    with pytest.raises(ConfigError, match=message):
        snapshot_times(times, 2.0, 0.1)
