"""The freud recipe of docs/analysis.md ("The gap rule with freud") gives claysed's
aggregates, frame by frame, on a real trajectory.  The test runs the code block of the
docs as it is written there."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from claysed.analysis import read_trajectory
from claysed.analysis.clusters import find_aggregates, labels_from_ids

ROOT = Path(__file__).resolve().parents[1]
CLAYSED = [sys.executable, "-m", "claysed.cli"]
# 80 particles at 1 mol/L: pairs and triplets bond in the primary minimum within 1 s
RUN = {"particles": {"num_particles": 80}, "numerics": {"duration": 1.0, "frame_interval": 0.1},
       "physics": {"ionic_strength": 1.0}}


def recipe():
    text = (ROOT / "docs/analysis.md").read_text()
    block = re.search(r"<!-- freud-recipe:[^>]*-->\s*```python\n(.*?)```", text, re.S)
    assert block, "docs/analysis.md has no freud recipe block"
    namespace: dict = {}
    exec(compile(block.group(1), "docs/analysis.md (freud recipe)", "exec"), namespace)
    return namespace["freud_clusters"]


@pytest.fixture(scope="module", params=["periodic", "wall"])
def trajectory(request, tmp_path_factory):
    d = tmp_path_factory.mktemp(f"freud-{request.param}")
    raw = {**RUN, "domain": {"side_boundary": request.param}}
    (d / "run.yaml").write_text(yaml.safe_dump(raw))
    done = subprocess.run([*CLAYSED, "simulate", str(d / "run.yaml"), "-o", str(d / "t.nc"), "--quiet"],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return read_trajectory(d / "t.nc")


@pytest.mark.parametrize("gap_threshold", [1e-9, 1e-7])
def test_freud_recipe_equals_the_gap_rule(trajectory, gap_threshold):
    freud_clusters = recipe()
    ds = trajectory
    width, periodic = float(ds.attrs["box_width"]), bool(int(ds.attrs["periodic_x"]))
    radius = ds["radius"].to_numpy()
    multi = 0
    for k in range(ds.sizes["time"]):
        x, y = ds["x"][k].to_numpy(), ds["y"][k].to_numpy()
        ours = find_aggregates(x, y, radius, width, periodic, gap_threshold)
        theirs = labels_from_ids(np.asarray(freud_clusters(x, y, radius, width, periodic, gap_threshold)))
        np.testing.assert_array_equal(theirs, ours, err_msg=f"frame {k}")
        multi += int(np.sum(np.bincount(ours) > 1))
    assert multi > 0  # the comparison included clusters, not only free particles


@pytest.mark.parametrize("periodic", [True, False])
def test_freud_recipe_at_the_seam_the_walls_the_floor_and_the_top(periodic):
    """Placements where a wrong box goes wrong: a pair 0.5 nm apart across the periodic seam
    (bonded only with periodic sides), a pair touching the two side walls (2 r apart through
    the seam: bonded only if the seam were periodic), and particles on the floor and at the
    top of the column (never bonded through the open top)."""
    freud_clusters = recipe()
    r, width = 0.5e-6, 10e-6
    x = np.array([0.3e-6, width - 0.7e-6 - 0.5e-9, r, width - r, 5e-6, 5e-6])
    y = np.array([3e-6, 3e-6, 6e-6, 6e-6, r, 9e-6])
    radius = np.full(6, r)
    if not periodic:  # the first pair sits inside the walls there
        x[0], x[1] = r, width - r - 1e-6
    ours = find_aggregates(x, y, radius, width, periodic)
    # surface gaps: pair (0, 1) 0.5 nm through the seam; pair (2, 3) 0 through the seam
    expected = [0, 0, 1, 1, 2, 3] if periodic else [0, 1, 2, 3, 4, 5]
    np.testing.assert_array_equal(ours, expected)
    np.testing.assert_array_equal(labels_from_ids(np.asarray(freud_clusters(x, y, radius, width, periodic))), ours)
