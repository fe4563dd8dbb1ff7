"""A claysed trajectory in the formats other particle tools open: GSD, extended XYZ, AMBER NetCDF.

``claysed export TRAJ -o FILE [--format gsd|xyz|amber]`` calls :func:`export`.  Every format
holds, per frame: positions (z = 0), radii, the aggregate id (the engine's ``aggregate_id``)
and the periodic image in x.  GSD also holds the bonds.  docs/export.md describes each
layout and the conventions shared by all three:

- **Lengths in ångström.** The AMBER convention requires it, and the other two files use
  the same unit so that they agree.
- **One padded box.** The box is ``box_width`` wide when the sides are periodic and twice
  that with side walls.  It is twice the top of the particle column high (the larger of
  ``box_height`` and the highest particle top over all frames).  A tool that takes every
  box to be periodic, as HOOMD, freud and AMBER readers do, then sees no neighbour across
  an open or walled side.
- **Bonds (GSD).** The engine keeps rigid-cluster labels, not a list of bonded pairs.  The
  bonds of a frame are a spanning tree of each cluster: its minimum spanning tree of
  surface gaps, among pairs within ``2 max(radius) + numerics.interaction_cutoff``.  A
  cluster the cut-off does not connect falls back to the tree of all its pairs.

Every file is written to a temporary name beside the output and renamed onto it.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components, minimum_spanning_tree
from scipy.spatial import cKDTree

from claysed import __version__
from claysed.analysis.clusters import find_aggregates, minimum_image
from claysed.analysis.io import read_trajectory
from claysed.errors import ConfigError

FORMATS = ("gsd", "xyz", "amber")
SUFFIXES = {".gsd": "gsd", ".xyz": "xyz", ".extxyz": "xyz", ".nc": "amber", ".ncdf": "amber"}
ANGSTROM = 1e-10  # m
PICOSECOND = 1e-12  # s
PARTICLE_TYPE = "kaolinite"
BOND_TYPE = "contact"
# Pairs farther apart than this (surface gap, m) are not bond candidates when the trajectory
# does not record the engine's numerics.interaction_cutoff.
DEFAULT_BOND_REACH = 1e-7


@dataclass
class Frames:
    """A trajectory as the exporters read it (SI units).

    time : (F,) s; x : (F, N) m, in [0, box_width) when periodic; y : (F, N) m above the
    floor; radius : (N,) m; aggregate_id : (F, N) int; image_x : (F, N) int, unwrapped
    x = x + image_x * box_width; aggregate_source : "engine" (the file's aggregate_id) or
    "gap" (the 10 Å rule, for files without one); periodic_y, image_y : a box periodic in y
    too (``domain.top_boundary: periodic``), y in [0, box_height), unwrapped y = y +
    image_y * box_height.
    """

    path: Path
    time: np.ndarray
    x: np.ndarray
    y: np.ndarray
    radius: np.ndarray
    aggregate_id: np.ndarray
    image_x: np.ndarray
    box_width: float
    box_height: float
    periodic: bool
    bond_reach: float
    aggregate_source: str
    periodic_y: bool = False
    image_y: np.ndarray | None = None

    @property
    def num_frames(self) -> int:
        return self.time.size

    @property
    def num_particles(self) -> int:
        return self.radius.size

    @property
    def box(self) -> tuple[float, float]:
        """The padded box ``(Lx, Ly)`` [m] that every export uses (module docstring)."""
        top = max(self.box_height, float(np.max(self.y + self.radius))) if self.y.size else self.box_height
        return (self.box_width if self.periodic else 2.0 * self.box_width), (
            self.box_height if self.periodic_y else 2.0 * top)


def image_from_continuity(x, box_width: float) -> np.ndarray:
    """Periodic images of wrapped x (F, N) for files that do not store ``image_x``: a jump of
    more than half a box between two frames is a crossing of the seam (image 0 at frame 0)."""
    x = np.asarray(x, float)
    if x.shape[0] < 2:
        return np.zeros(x.shape, np.int32)
    jumps = -np.round(np.diff(x, axis=0) / box_width)
    return np.vstack([np.zeros((1, x.shape[1])), np.cumsum(jumps, axis=0)]).astype(np.int32)


def read_frames(path) -> Frames:
    """Read a trajectory for export, or raise ConfigError naming the file."""
    path = Path(path)
    ds = read_trajectory(path)
    x = ds["x"].to_numpy().astype(float)
    y = ds["y"].to_numpy().astype(float)
    radius = ds["radius"].to_numpy().astype(float)
    width = float(np.asarray(ds.attrs["box_width"]).item())
    periodic = bool(int(np.asarray(ds.attrs["periodic_x"]).item()))
    height = float(np.asarray(ds.attrs.get("box_height", np.nan)).item())
    if not np.isfinite(height):
        height = float(np.max(y + radius[None, :])) if y.size else 0.0
    time = ds["time"].to_numpy().astype(float) if "time" in ds.coords else np.arange(x.shape[0], dtype=float)
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(y)) and np.all(radius > 0) and width > 0):
        raise ConfigError(f"{path}: positions must be finite, radii and box_width positive")
    if "aggregate_id" in ds:
        ids, source = ds["aggregate_id"].to_numpy().astype(np.int64), "engine"
    else:
        ids = np.stack([find_aggregates(x[k], y[k], radius, width, periodic) for k in range(x.shape[0])])
        source = "gap"
    if "image_x" in ds:
        image = ds["image_x"].to_numpy().astype(np.int32)
    else:
        image = image_from_continuity(x, width) if periodic else np.zeros(x.shape, np.int32)
    reach = float(np.asarray(ds.attrs.get("numerics.interaction_cutoff", DEFAULT_BOND_REACH)).item())
    periodic_y = bool(int(np.asarray(ds.attrs.get("periodic_y", 0)).item()))
    image_y = ds["image_y"].to_numpy().astype(np.int32) if "image_y" in ds else np.zeros(x.shape, np.int32)
    return Frames(path, time, x, y, radius, ids, image, width, height, periodic, reach, source, periodic_y, image_y)


def spanning_bonds(x, y, radius, labels, box_width: float, periodic: bool, reach: float,
                   box_height: float = 0.0, periodic_y: bool = False) -> np.ndarray:
    """Bonds ``(M, 2)`` (i < j) of one frame: a minimum spanning tree of surface gaps of each
    cluster of ``labels`` (K clusters of N particles give N - K bonds).

    Candidates are the same-label pairs within ``2 max(radius) + reach`` (k-d tree, minimum
    image in x when periodic, in y when ``periodic_y`` with period ``box_height``); a
    cluster they leave disconnected takes the tree of all its pairs instead.
    """
    x, y, radius = (np.asarray(a, float) for a in (x, y, radius))
    labels = np.asarray(labels)
    n = x.size
    if n < 2:
        return np.empty((0, 2), np.int64)
    cutoff = 2.0 * float(np.max(radius)) + reach
    if periodic or periodic_y:
        points, sizes = [], []
        for values, period, wrap in ((x, box_width, periodic), (y, box_height, periodic_y)):
            if wrap:
                folded = np.mod(values, period)
                folded[folded >= period] = 0.0
                points.append(folded)
                sizes.append(period)
            else:  # an open axis: a period far beyond any separation
                span = float(np.ptp(values)) + 4.0 * cutoff + 1.0
                points.append(values - np.min(values))
                sizes.append(2.0 * span)
        tree = cKDTree(np.column_stack(points), boxsize=sizes)
    else:
        tree = cKDTree(np.column_stack([x, y]))
    pairs = tree.query_pairs(cutoff, output_type="ndarray").reshape(-1, 2)
    pairs = pairs[labels[pairs[:, 0]] == labels[pairs[:, 1]]]
    i, j = pairs[:, 0], pairs[:, 1]
    gap = np.hypot(minimum_image(x[j] - x[i], box_width, periodic),
                   minimum_image(y[j] - y[i], box_height, periodic_y)) - radius[i] - radius[j]
    graph = coo_matrix((_weights(gap), (i, j)), shape=(n, n)).tocsr()
    tree_graph = minimum_spanning_tree(graph).tocoo()
    bonds = [np.column_stack([tree_graph.row, tree_graph.col])]
    _, component = connected_components(tree_graph, directed=False)
    for label in np.unique(labels):
        members = np.flatnonzero(labels == label)
        if members.size > 1 and np.unique(component[members]).size > 1:
            # too far apart for the cut-off: replace its partial trees by the dense tree
            bonds = [b[~np.isin(b[:, 0], members)] for b in bonds]
            bonds.append(_dense_tree(x, y, radius, members, box_width, periodic, box_height, periodic_y))
    out = np.vstack(bonds).astype(np.int64)
    out = np.column_stack([out.min(axis=1), out.max(axis=1)])
    return out[np.lexsort((out[:, 1], out[:, 0]))]


def _weights(gap):
    """Edge weights of the trees: the surface gap, overlaps counted as zero, plus 1e-30 m
    (minimum_spanning_tree takes a zero weight for a missing edge; 1e-30 m changes no gap)."""
    return np.maximum(gap, 0.0) + 1e-30


def _dense_tree(x, y, radius, members, box_width, periodic, box_height=0.0, periodic_y=False) -> np.ndarray:
    xm, ym, rm = x[members], y[members], radius[members]
    gap = np.hypot(minimum_image(xm[:, None] - xm[None, :], box_width, periodic),
                   minimum_image(ym[:, None] - ym[None, :], box_height, periodic_y)) - rm[:, None] - rm[None, :]
    # a sparse graph: the dense input would take weights below 1e-8 for missing edges
    i, j = np.triu_indices(members.size, k=1)
    graph = coo_matrix((_weights(gap[i, j]), (i, j)), shape=gap.shape).tocsr()
    tree = minimum_spanning_tree(graph).tocoo()
    return np.column_stack([members[tree.row], members[tree.col]])


def frame_bonds(frames: Frames, k: int) -> np.ndarray:
    """:func:`spanning_bonds` of frame ``k``."""
    return spanning_bonds(frames.x[k], frames.y[k], frames.radius, frames.aggregate_id[k],
                          frames.box_width, frames.periodic, frames.bond_reach, frames.box_height, frames.periodic_y)


def format_of(path, fmt: str | None = None) -> str:
    """The export format: ``fmt`` if given, else from the output's suffix."""
    if fmt is not None:
        if fmt not in FORMATS:
            raise ConfigError(f"--format must be one of {', '.join(FORMATS)}; got {fmt!r}")
        return fmt
    suffix = Path(path).suffix.lower()
    if suffix not in SUFFIXES:
        raise ConfigError(f"cannot tell the format of {str(path)!r} from its suffix; give --format "
                          f"({', '.join(FORMATS)}) or use one of {', '.join(SUFFIXES)}")
    return SUFFIXES[suffix]


def export(trajectory, output, fmt: str | None = None) -> Path:
    """Write ``trajectory`` (a claysed netCDF file) to ``output`` in format ``fmt``
    (``gsd``, ``xyz`` or ``amber``; default from the suffix).  Returns the path written."""
    output = Path(output)
    fmt = format_of(output, fmt)
    if output.resolve() == Path(trajectory).resolve():
        raise ConfigError(f"the output {str(output)!r} is the trajectory itself")
    frames = read_frames(trajectory)
    writer = {"gsd": write_gsd, "xyz": write_xyz, "amber": write_amber}[fmt]
    return _atomic(output, lambda tmp: writer(frames, tmp))


def _atomic(path: Path, write) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}{path.suffix}")
    try:
        write(tmp)
        umask = os.umask(0)  # the gsd library creates its files 0640: give the usual mode
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()
    return path


def write_gsd(frames: Frames, path) -> None:
    """GSD, HOOMD schema: ``configuration`` (2-D, padded box, step = frame index),
    ``particles`` (position centred on the box, z = 0; diameter; one type ``kaolinite``;
    image), ``bonds`` (type ``contact``, :func:`frame_bonds`) and ``log`` (``time`` [s],
    ``particles/aggregate_id``)."""
    import gsd.hoomd

    lx, ly = frames.box
    top = ly / 2.0
    n = frames.num_particles
    diameter = (2.0 * frames.radius / ANGSTROM).astype(np.float32)
    with gsd.hoomd.open(str(path), "w") as handle:
        for k in range(frames.num_frames):
            frame = gsd.hoomd.Frame()
            frame.configuration.step = k
            frame.configuration.dimensions = 2
            frame.configuration.box = [lx / ANGSTROM, ly / ANGSTROM, 0.0, 0.0, 0.0, 0.0]
            position = np.zeros((n, 3), np.float32)
            position[:, 0] = (frames.x[k] - frames.box_width / 2.0) / ANGSTROM
            # open top: the column centred in a box twice its height; periodic y: the box
            position[:, 1] = (frames.y[k] - (ly / 2.0 if frames.periodic_y else top / 2.0)) / ANGSTROM
            image = np.zeros((n, 3), np.int32)
            image[:, 0] = frames.image_x[k]
            if frames.periodic_y:
                image[:, 1] = frames.image_y[k]
            frame.particles.N = n
            frame.particles.types = [PARTICLE_TYPE]
            frame.particles.typeid = np.zeros(n, np.uint32)
            frame.particles.position = position
            frame.particles.diameter = diameter
            frame.particles.image = image
            bonds = frame_bonds(frames, k)
            frame.bonds.N = len(bonds)
            frame.bonds.types = [BOND_TYPE]
            frame.bonds.typeid = np.zeros(len(bonds), np.uint32)
            frame.bonds.group = bonds.astype(np.uint32).reshape(-1, 2)
            frame.log["time"] = np.array([frames.time[k]], np.float64)
            frame.log["particles/aggregate_id"] = frames.aggregate_id[k].astype(np.int32)
            handle.append(frame)


def write_xyz(frames: Frames, path) -> None:
    """Extended XYZ: per frame a count line, a comment line with ``Lattice`` (the padded box),
    ``Properties=species:S:1:pos:R:3:Radius:R:1:aggregate_id:I:1:image_x:I:1``, ``Time``
    [s] and ``pbc``; then one line per particle."""
    lx, ly = frames.box
    lz = 2.0 * float(np.max(frames.radius))  # nominal: the system is 2-D
    pbc = f"{'T' if frames.periodic else 'F'} {'T' if frames.periodic_y else 'F'} F"
    columns = "image_x:I:1:image_y:I:1" if frames.periodic_y else "image_x:I:1"
    radius = frames.radius / ANGSTROM
    with open(path, "w") as handle:
        for k in range(frames.num_frames):
            handle.write(f"{frames.num_particles}\n")
            handle.write(
                f'Lattice="{lx / ANGSTROM:.10g} 0 0 0 {ly / ANGSTROM:.10g} 0 0 0 {lz / ANGSTROM:.10g}" '
                f"Properties=species:S:1:pos:R:3:Radius:R:1:aggregate_id:I:1:{columns} "
                f'Time={frames.time[k]:.12g} pbc="{pbc}" aggregates={frames.aggregate_source} '
                f'source="claysed {__version__} export"\n')
            x, y = frames.x[k] / ANGSTROM, frames.y[k] / ANGSTROM
            ids, image = frames.aggregate_id[k], frames.image_x[k]
            tail = [f" {v}" for v in frames.image_y[k]] if frames.periodic_y else [""] * frames.num_particles
            handle.writelines(f"{PARTICLE_TYPE} {x[i]:.10g} {y[i]:.10g} 0 {radius[i]:.10g} {ids[i]} {image[i]}{tail[i]}\n"
                              for i in range(frames.num_particles))


def write_amber(frames: Frames, path) -> None:
    """AMBER NetCDF trajectory convention 1.0 (64-bit offset netCDF-3): ``time`` [ps],
    ``coordinates`` [Å] (z = 0), ``cell_lengths`` (the padded box; c is nominal) and
    ``cell_angles`` (90°); beside them, per frame and atom, ``radius`` [Å],
    ``aggregate_id`` and ``image_x``."""
    import netCDF4

    lx, ly = frames.box
    n = frames.num_particles
    with netCDF4.Dataset(str(path), "w", format="NETCDF3_64BIT_OFFSET") as nc:
        nc.Conventions = "AMBER"
        nc.ConventionVersion = "1.0"
        nc.program = "claysed"
        nc.programVersion = __version__
        nc.title = f"claysed trajectory {frames.path.name}, lengths in angstrom, time in picoseconds"
        nc.createDimension("frame", None)
        nc.createDimension("spatial", 3)
        nc.createDimension("atom", n)
        nc.createDimension("cell_spatial", 3)
        nc.createDimension("cell_angular", 3)
        nc.createDimension("label", 5)
        nc.createVariable("spatial", "S1", ("spatial",))[:] = np.array(list("xyz"), "S1")
        nc.createVariable("cell_spatial", "S1", ("cell_spatial",))[:] = np.array(list("abc"), "S1")
        angular = nc.createVariable("cell_angular", "S1", ("cell_angular", "label"))
        angular[:] = np.array([list(name.ljust(5)) for name in ("alpha", "beta", "gamma")], "S1")
        time = nc.createVariable("time", "f4", ("frame",))
        time.units = "picosecond"
        coords = nc.createVariable("coordinates", "f4", ("frame", "atom", "spatial"))
        coords.units = "angstrom"
        lengths = nc.createVariable("cell_lengths", "f8", ("frame", "cell_spatial"))
        lengths.units = "angstrom"
        angles = nc.createVariable("cell_angles", "f8", ("frame", "cell_angular"))
        angles.units = "degree"
        radius = nc.createVariable("radius", "f4", ("frame", "atom"))
        radius.units = "angstrom"
        ids = nc.createVariable("aggregate_id", "i4", ("frame", "atom"))
        ids.long_name = "rigid cluster label (lowest member index)"
        image = nc.createVariable("image_x", "i4", ("frame", "atom"))
        image.long_name = "periodic image of x: unwrapped x = x + image_x * cell a"
        if frames.periodic_y:
            image_y = nc.createVariable("image_y", "i4", ("frame", "atom"))
            image_y.long_name = "periodic image of y: unwrapped y = y + image_y * cell b"
        lz = 2.0 * float(np.max(frames.radius)) / ANGSTROM  # nominal: the system is 2-D
        for k in range(frames.num_frames):
            time[k] = frames.time[k] / PICOSECOND
            xyz = np.zeros((n, 3), np.float32)
            xyz[:, 0], xyz[:, 1] = frames.x[k] / ANGSTROM, frames.y[k] / ANGSTROM
            coords[k] = xyz
            lengths[k] = [lx / ANGSTROM, ly / ANGSTROM, lz]
            angles[k] = [90.0, 90.0, 90.0]
            radius[k] = frames.radius / ANGSTROM
            ids[k] = frames.aggregate_id[k]
            image[k] = frames.image_x[k]
            if frames.periodic_y:
                image_y[k] = frames.image_y[k]
