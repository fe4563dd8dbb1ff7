"""``claysed export``: GSD, extended XYZ and AMBER NetCDF files read back by gsd.hoomd,
MDAnalysis and OVITO, frame by frame; bonds; image flags; bad input; atomic outputs."""

from __future__ import annotations

import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest
import yaml
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components, minimum_spanning_tree

from claysed import export as ex
from claysed.analysis.clusters import labels_from_ids, minimum_image
from claysed.errors import ConfigError

CLAYSED = [sys.executable, "-m", "claysed.cli"]
# 80 particles at 1 mol/L bond into clusters within the first second (periodic sides)
RUN = {"particles": {"num_particles": 80}, "numerics": {"duration": 1.0, "frame_interval": 0.1},
       "physics": {"ionic_strength": 1.0}}
A = ex.ANGSTROM


def _simulate(directory: Path, raw: dict) -> Path:
    (directory / "run.yaml").write_text(yaml.safe_dump(raw))
    done = subprocess.run([*CLAYSED, "simulate", str(directory / "run.yaml"), "-o", str(directory / "t.nc"),
                           "--quiet"], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return directory / "t.nc"


@pytest.fixture(scope="module")
def trajectory(tmp_path_factory) -> Path:
    return _simulate(tmp_path_factory.mktemp("export"), RUN)


@pytest.fixture(scope="module")
def walled(tmp_path_factory) -> Path:
    raw = {**RUN, "domain": {"side_boundary": "wall"}, "numerics": {"duration": 0.3, "frame_interval": 0.1}}
    return _simulate(tmp_path_factory.mktemp("walled"), raw)


@pytest.fixture(scope="module")
def frames(trajectory):
    return ex.read_frames(trajectory)


@pytest.fixture(scope="module")
def exported(trajectory, tmp_path_factory):
    d = tmp_path_factory.mktemp("out")
    paths = {fmt: d / f"t.{suffix}" for fmt, suffix in (("gsd", "gsd"), ("xyz", "xyz"), ("amber", "ncdf"))}
    for fmt, path in paths.items():
        done = subprocess.run([*CLAYSED, "export", str(trajectory), "-o", str(path)], capture_output=True, text=True)
        assert done.returncode == 0, done.stderr
        assert f"({fmt})" in done.stdout
    return paths


def test_fixture_has_clusters(frames):
    sizes = [np.bincount(labels_from_ids(ids)).max() for ids in frames.aggregate_id]
    assert sizes[0] == 1 and sizes[-1] >= 3  # the bonds below are not empty


def test_gsd_reads_back_frame_by_frame(exported, frames):
    import gsd.hoomd

    lx, ly = frames.box
    with gsd.hoomd.open(str(exported["gsd"]), "r") as handle:
        assert len(handle) == frames.num_frames
        for k, frame in enumerate(handle):
            assert frame.configuration.dimensions == 2
            np.testing.assert_allclose(frame.configuration.box[:2], [lx / A, ly / A], rtol=1e-6)
            assert frame.particles.N == frames.num_particles
            assert frame.particles.types == ["kaolinite"]
            pos = frame.particles.position
            # centred on the box: x - box_width/2, y - (top of the column)/2
            np.testing.assert_allclose(pos[:, 0], (frames.x[k] - frames.box_width / 2) / A, atol=0.05)
            np.testing.assert_allclose(pos[:, 1], (frames.y[k] - ly / 4) / A, atol=0.05)
            assert np.all(pos[:, 2] == 0)
            assert np.all(np.abs(pos[:, :2]) <= np.array([lx, ly]) / 2 / A)
            np.testing.assert_allclose(frame.particles.diameter, 2 * frames.radius / A, rtol=1e-6)
            np.testing.assert_array_equal(frame.particles.image[:, 0], frames.image_x[k])
            np.testing.assert_array_equal(frame.log["particles/aggregate_id"], frames.aggregate_id[k])
            assert frame.log["time"][0] == frames.time[k]
            # bonds: a spanning tree of each engine cluster (N - K bonds, joining exactly the clusters)
            group = frame.bonds.group.astype(np.int64)
            labels = labels_from_ids(frames.aggregate_id[k])
            assert frame.bonds.N == frames.num_particles - labels.max() - 1 == len(group)
            graph = coo_matrix((np.ones(len(group)), (group[:, 0], group[:, 1])), shape=(frames.num_particles,) * 2)
            _, components = connected_components(graph, directed=False)
            np.testing.assert_array_equal(labels_from_ids(components), labels)


def test_mdanalysis_reads_each_format(exported, frames):
    import MDAnalysis as mda  # the test extra has it: a failed import fails the test

    warnings.simplefilter("ignore")  # MDAnalysis warns that "kaolinite" is no element
    lx, ly = frames.box
    gsd = mda.Universe(str(exported["gsd"]))
    np.testing.assert_allclose(gsd.atoms.radii, frames.radius / A, rtol=1e-6)
    xyz = mda.Universe(str(exported["xyz"]))
    amber = mda.Universe(str(exported["gsd"]), str(exported["amber"]), format="NCDF")
    for u in (gsd, xyz, amber):
        assert u.trajectory.n_frames == frames.num_frames and len(u.atoms) == frames.num_particles
    for k in range(frames.num_frames):
        gsd.trajectory[k]
        xyz.trajectory[k]
        amber.trajectory[k]
        expect = np.column_stack([frames.x[k] / A, frames.y[k] / A, np.zeros(frames.num_particles)])
        np.testing.assert_allclose(xyz.atoms.positions, expect, atol=0.05)
        np.testing.assert_allclose(amber.atoms.positions, expect, atol=0.05)
        np.testing.assert_allclose(gsd.atoms.positions, expect - [frames.box_width / 2 / A, ly / 4 / A, 0], atol=0.05)
        np.testing.assert_allclose(amber.dimensions, [lx / A, ly / A, 2 * frames.radius.max() / A, 90, 90, 90],
                                   rtol=1e-6)
        assert amber.trajectory.ts.time == pytest.approx(frames.time[k] / ex.PICOSECOND, rel=1e-6)


def test_amber_file_follows_the_convention(exported, frames):
    import netCDF4

    with netCDF4.Dataset(str(exported["amber"])) as nc:
        assert nc.file_format == "NETCDF3_64BIT_OFFSET"
        assert (nc.Conventions, nc.ConventionVersion) == ("AMBER", "1.0")
        assert nc["coordinates"].dimensions == ("frame", "atom", "spatial") and nc["coordinates"].units == "angstrom"
        assert nc["time"].units == "picosecond" and nc.dimensions["frame"].isunlimited()
        assert b"".join(nc["spatial"][:].tolist()) == b"xyz"
        np.testing.assert_allclose(nc["radius"][:], np.broadcast_to(frames.radius / A, frames.x.shape), rtol=1e-6)
        np.testing.assert_array_equal(nc["aggregate_id"][:], frames.aggregate_id)
        np.testing.assert_array_equal(nc["image_x"][:], frames.image_x)


def test_xyz_columns_hold_radius_and_aggregate_id(exported, frames):
    lines = exported["xyz"].read_text().splitlines()
    n = frames.num_particles
    assert len(lines) == frames.num_frames * (n + 2)
    for k in range(frames.num_frames):
        block = lines[k * (n + 2): (k + 1) * (n + 2)]
        assert block[0] == str(n) and f"Time={frames.time[k]:.12g}" in block[1] and 'pbc="T F F"' in block[1]
        cols = np.array([line.split()[1:] for line in block[2:]], float)
        np.testing.assert_allclose(cols[:, 3], frames.radius / A, rtol=1e-9)
        np.testing.assert_array_equal(cols[:, 4], frames.aggregate_id[k])
        np.testing.assert_array_equal(cols[:, 5], frames.image_x[k])


def test_ovito_opens_each_format(exported, frames):
    # the test extra has ovito; .ci/run installs the system libraries it loads
    from ovito.io import import_file

    for fmt, path in exported.items():
        pipeline = import_file(str(path))
        assert pipeline.source.num_frames == frames.num_frames, fmt
        for k in (0, frames.num_frames - 1):
            data = pipeline.compute(k)
            assert data.particles.count == frames.num_particles, fmt
            np.testing.assert_allclose(np.asarray(data.particles["Radius"]), frames.radius / A, rtol=1e-6,
                                       err_msg=fmt)
            np.testing.assert_array_equal(np.asarray(data.particles["aggregate_id"]), frames.aggregate_id[k],
                                          err_msg=fmt)
        if fmt == "gsd":
            assert data.particles.bonds.count == len(ex.frame_bonds(frames, k))


def test_walled_box_is_padded_and_has_no_images(walled, tmp_path):
    frames = ex.read_frames(walled)
    assert not frames.periodic and np.all(frames.image_x == 0)
    lx, ly = frames.box
    assert lx == 2 * frames.box_width and ly >= 2 * frames.box_height
    ex.export(walled, tmp_path / "w.xyz")
    assert 'pbc="F F F"' in (tmp_path / "w.xyz").read_text().splitlines()[1]


def test_image_flags_unwrap_x(frames):
    """The stored images are the engine's: wrapped x + image * width stays in one piece
    per rigid cluster, and matches the continuity rule used for files without images."""
    w = frames.box_width
    unwrapped = frames.x + frames.image_x * w
    assert np.all(np.abs(np.diff(unwrapped, axis=0)) < w / 4)
    np.testing.assert_array_equal(ex.image_from_continuity(frames.x, w) - ex.image_from_continuity(frames.x, w)[0],
                                  frames.image_x - frames.image_x[0])


def _dense_tree_weight(x, y, radius, members, width, periodic):
    xm, ym, rm = x[members], y[members], radius[members]
    gap = np.hypot(minimum_image(xm[:, None] - xm[None, :], width, periodic), ym[:, None] - ym[None, :])
    gap = np.maximum(gap - rm[:, None] - rm[None, :], 0.0)
    # sparse, in nm: a dense graph takes weights below 1e-8 for missing edges; + 1e-12 nm
    # because a stored zero is a missing edge too
    i, j = np.triu_indices(members.size, k=1)
    graph = coo_matrix((gap[i, j] * 1e9 + 1e-12, (i, j)), shape=gap.shape)
    return (minimum_spanning_tree(graph).sum() - 1e-12 * (members.size - 1)) * 1e-9


def test_spanning_bonds_are_minimum_trees_of_each_cluster(frames):
    """Against a dense minimum spanning tree of all pairs of each cluster (brute force)."""
    k = frames.num_frames - 1
    x, y, r, w = frames.x[k], frames.y[k], frames.radius, frames.box_width
    bonds = ex.frame_bonds(frames, k)
    gap = np.hypot(minimum_image(x[bonds[:, 1]] - x[bonds[:, 0]], w, True), y[bonds[:, 1]] - y[bonds[:, 0]])
    gap = np.maximum(gap - r[bonds[:, 0]] - r[bonds[:, 1]], 0.0)
    labels = frames.aggregate_id[k]
    for label in np.unique(labels):
        members = np.flatnonzero(labels == label)
        inside = np.isin(bonds[:, 0], members)
        assert np.all(np.isin(bonds[inside, 1], members))
        assert inside.sum() == members.size - 1
        assert gap[inside].sum() == pytest.approx(_dense_tree_weight(x, y, r, members, w, True), rel=1e-9, abs=1e-20)


def test_spanning_bonds_join_a_cluster_beyond_the_cutoff():
    # particles 0 and 2 share a label 5 µm apart (beyond 2 r + reach): the dense fallback bonds them
    x, y, r = np.array([1e-6, 2.1e-6, 6e-6]), np.array([1e-6, 1e-6, 1e-6]), np.full(3, 5e-7)
    bonds = ex.spanning_bonds(x, y, r, np.array([0, 1, 0]), 1e-5, False, 1e-8)
    np.testing.assert_array_equal(bonds, [[0, 2]])


@pytest.mark.parametrize("damage", ["truncated", "foreign"])
def test_bad_input_is_one_line_naming_the_file_and_keeps_the_output(trajectory, tmp_path, damage):
    bad = tmp_path / "bad.nc"
    if damage == "truncated":
        bad.write_bytes(trajectory.read_bytes()[:4000])
    else:
        bad.write_text("x,y,radius\n1,2,3\n")
    out = tmp_path / "out.gsd"
    out.write_bytes(b"an earlier export")
    done = subprocess.run([*CLAYSED, "export", str(bad), "-o", str(out)], capture_output=True, text=True)
    assert done.returncode == 2
    assert len(done.stderr.strip().splitlines()) == 1 and str(bad) in done.stderr
    assert out.read_bytes() == b"an earlier export"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.nc", "out.gsd"]


def test_a_failing_writer_leaves_the_old_output_and_no_temporary(trajectory, tmp_path, monkeypatch):
    out = tmp_path / "t.xyz"
    out.write_text("old")

    def broken(frames, path):
        Path(path).write_text("half")
        raise OSError("disk full")

    monkeypatch.setattr(ex, "write_xyz", broken)
    with pytest.raises(OSError):
        ex.export(trajectory, out)
    assert out.read_text() == "old" and [p.name for p in tmp_path.iterdir()] == ["t.xyz"]


def test_unknown_suffix_needs_format(trajectory, tmp_path):
    with pytest.raises(ConfigError, match="--format"):
        ex.export(trajectory, tmp_path / "t.dat")
    assert ex.export(trajectory, tmp_path / "t.dat", "xyz").read_text().startswith("80\n")


def test_image_flags_keep_a_cluster_across_the_seam_in_one_piece(tmp_path):
    """A large particle settles onto a small one across the periodic seam: the engine keeps
    the pair's unwrapped x in one piece, and image_x is what recovers it from the wrapped x."""
    sys.path.insert(0, str(Path(__file__).parent))
    from engine_helpers import run_particles

    width = 20e-6
    traj = run_particles(tmp_path, [0.2e-6, width - 0.6e-6], [11.05e-6, 10e-6], [1.4e-6, 0.6e-6],
                         physics={"ionic_strength": 1.0}, numerics={"duration": 1.0, "frame_interval": 0.1})
    assert traj.aggregate_id[-1].tolist() == [0, 0] and traj.counters["primary_bonds"] == 1
    assert np.all((traj.x >= 0) & (traj.x < width))
    assert traj.image_x[-1].tolist() == [0, -1]
    unwrapped = traj.x[-1] + traj.image_x[-1] * width
    gap = np.hypot(*np.diff([unwrapped, traj.y[-1]], axis=1).ravel()) - 1.0e-6
    assert abs(gap) < traj.config.numerics.capture_gap  # in contact, not a box width apart
    assert abs(traj.x[-1, 1] - traj.x[-1, 0]) > width / 2  # while the wrapped x are far apart
