"""Which particles belong together: the gap rule, on positions, radii and the box alone.

Two particles are *bonded* when their surface-to-surface gap
``d_ij = |p_i - p_j| - r_i - r_j`` is below ``gap_threshold`` (10 Å by default: Lu et al.
2008, SIMULATION RESULTS, "closest distance between the adjacent particles is less than
10 Å").  An aggregate is a connected component of the bond graph (bonds are transitive).
With periodic sides the horizontal separation is the minimum image.

The gap rule is the default and the paper's definition.  :func:`labels_from_ids` is the
other source of aggregates (``analysis.aggregate_source: engine``): any per-particle
cluster label, such as the ``aggregate_id`` a trajectory file may carry (the engine's rigid
clusters, which include pairs bonded in a secondary minimum at gaps of ~1.5-80 nm, beyond
the 10 Å rule).  The third source, the well rule (pair energy below -n kT), lives in
:mod:`claysed.analysis.energy`; it reuses :func:`pair_gaps` and :func:`components`.  Such members need not be connected by gaps below ``gap_threshold``;
:func:`connecting_gap` gives the gap that does connect them, for unwrapping.
"""

from __future__ import annotations

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import breadth_first_order, connected_components, minimum_spanning_tree
from scipy.spatial import cKDTree

from claysed.errors import ConfigError

DEFAULT_GAP_THRESHOLD = 1e-9  # m (10 Å, Lu et al. 2008)
AGGREGATE_SOURCES = ("gap", "engine", "energy")
DEFAULT_AGGREGATE_SOURCE = "gap"


def check_aggregate_source(source: str) -> str:
    if source not in AGGREGATE_SOURCES:
        raise ConfigError(
            f"aggregate_source must be one of {', '.join(AGGREGATE_SOURCES)}; got {source!r}"
        )
    return source


def _check_arrays(x, y, radius):
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    radius = np.asarray(radius, dtype=float)
    if not (x.ndim == y.ndim == radius.ndim == 1) or not (x.shape == y.shape == radius.shape):
        raise ConfigError(
            f"x, y and radius must be 1-D arrays of one length; got shapes "
            f"{x.shape}, {y.shape}, {radius.shape}"
        )
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(y)) and np.all(np.isfinite(radius))):
        raise ConfigError("x, y and radius must be finite")
    if np.any(radius <= 0):
        raise ConfigError("radius must be positive")
    return x, y, radius


def describe_source(source: str, gap_threshold: float = DEFAULT_GAP_THRESHOLD,
                    well_depth_kT: float = 10.0) -> str:
    """One line naming an aggregate definition, for every figure and table that uses it:
    ``"gap rule: gap < 10 Å"``, ``"well rule: U < −10 kT"``, ``"engine clusters"``."""
    check_aggregate_source(source)
    if source == "gap":
        return f"gap rule: gap < {gap_threshold * 1e10:.3g} Å"
    if source == "energy":
        return f"well rule: U < −{well_depth_kT:g} kT"
    return "engine clusters (aggregate_id)"


def minimum_image(dx, box_width: float, periodic_x: bool):
    """Horizontal separation ``dx`` [m] folded to [-box_width/2, box_width/2) if periodic."""
    dx = np.asarray(dx, dtype=float)
    if not periodic_x:
        return dx
    return dx - box_width * np.round(dx / box_width)


def pair_gaps(x, y, radius, box_width: float, periodic_x: bool, max_gap: float):
    """Pairs ``(i, j)``, ``i < j``, whose surface gap is below ``max_gap``, and those gaps.

    Parameters as :func:`bonded_pairs` (``max_gap`` [m] in place of ``gap_threshold``).

    Returns
    -------
    pairs : array (M, 2) of int
        Sorted by ``i``, then ``j``.
    gaps : array (M,)
        Surface gaps ``|p_i - p_j| - r_i - r_j`` [m] (minimum image in x when periodic;
        negative for overlapping discs).
    """
    x, y, radius = _check_arrays(x, y, radius)
    if max_gap < 0 or not np.isfinite(max_gap):
        raise ConfigError(f"gap_threshold must be a finite non-negative length; got {max_gap}")
    n = x.size
    if n < 2:
        return np.empty((0, 2), dtype=np.int64), np.empty(0)
    cutoff = 2.0 * float(np.max(radius)) + max_gap
    if periodic_x:
        if box_width <= 0:
            raise ConfigError(f"box_width must be positive; got {box_width}")
        xw = np.mod(x, box_width)
        xw[xw >= box_width] = 0.0  # mod can round up to box_width
        # y is not periodic: give the tree a period far larger than any separation.
        ymin = float(np.min(y))
        span = float(np.max(y) - ymin)
        points = np.column_stack([xw, y - ymin])
        boxsize = [box_width, 2.0 * span + 4.0 * cutoff + 1.0]
        tree = cKDTree(points, boxsize=boxsize)
    else:
        tree = cKDTree(np.column_stack([x, y]))
    pairs = tree.query_pairs(cutoff, output_type="ndarray")
    if pairs.size == 0:
        return np.empty((0, 2), dtype=np.int64), np.empty(0)
    i, j = np.minimum(pairs[:, 0], pairs[:, 1]), np.maximum(pairs[:, 0], pairs[:, 1])
    dx = minimum_image(x[j] - x[i], box_width, periodic_x)
    gap = np.hypot(dx, y[j] - y[i]) - radius[i] - radius[j]
    keep = gap < max_gap
    out, gap = np.column_stack([i, j])[keep], gap[keep]
    order = np.lexsort((out[:, 1], out[:, 0]))
    return out[order].astype(np.int64), gap[order]


def bonded_pairs(x, y, radius, box_width: float, periodic_x: bool,
                 gap_threshold: float = DEFAULT_GAP_THRESHOLD) -> np.ndarray:
    """Pairs ``(i, j)``, ``i < j``, whose surface gap is below ``gap_threshold``.

    Parameters
    ----------
    x, y : array (N,)
        Centre positions [m]; ``x`` in [0, box_width) when ``periodic_x``.
    radius : array (N,)
        Particle radii [m].
    box_width : float
        Width of the box [m].
    periodic_x : bool
        Periodic side walls (minimum image in x).
    gap_threshold : float
        Surface gap [m] below which two particles are bonded.

    Returns
    -------
    array (M, 2) of int
        Candidate pairs come from a k-d tree query within ``2 max(radius) + gap_threshold``
        (``boxsize`` makes the tree periodic in x), then are filtered by the true gap.
    """
    return pair_gaps(x, y, radius, box_width, periodic_x, gap_threshold)[0]


def components(num_particles: int, pairs) -> np.ndarray:
    """Canonical labels 0..K-1 of the connected components of the graph of ``pairs``
    (numbered in order of each component's lowest particle index; singletons included)."""
    pairs = np.asarray(pairs, dtype=np.int64).reshape(-1, 2)
    n = int(num_particles)
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    _, labels = connected_components(graph, directed=False)
    return labels_from_ids(labels)


def find_aggregates(x, y, radius, box_width: float, periodic_x: bool,
                    gap_threshold: float = DEFAULT_GAP_THRESHOLD) -> np.ndarray:
    """Aggregate label of every particle: connected components of the gap-bond graph.

    Returns
    -------
    array (N,) of int
        Labels 0..K-1, numbered in order of each component's lowest particle index, so
        that the same partition always gives the same labels.  Singletons get their own
        label (the minimum particle count for an "aggregate" is applied by the tables).
    """
    x, y, radius = _check_arrays(x, y, radius)
    return components(x.size, bonded_pairs(x, y, radius, box_width, periodic_x, gap_threshold))


def unwrap_aggregate(x, y, radius, members, box_width: float, periodic_x: bool,
                     gap_threshold: float = DEFAULT_GAP_THRESHOLD):
    """Unwrapped x of one aggregate's members, and whether it spans the periodic box.

    The members' bond graph is walked breadth-first from the first member; each particle
    is placed at its parent's unwrapped position plus the minimum-image separation.  If
    some bond then disagrees with the minimum image, the aggregate wraps all the way round
    the periodic box (it percolates) and its size is not defined.

    Returns
    -------
    xu : array (len(members),)
        Unwrapped horizontal positions [m] (equal to ``x[members]`` without periodic sides).
    spans_box : bool
    """
    members = np.asarray(members, dtype=np.int64)
    xm = np.asarray(x, dtype=float)[members]
    if not periodic_x or members.size < 2:
        return xm.copy(), False
    ym = np.asarray(y, dtype=float)[members]
    rm = np.asarray(radius, dtype=float)[members]
    pairs = bonded_pairs(xm, ym, rm, box_width, True, gap_threshold)
    m = members.size
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(m, m))
    order, pred = breadth_first_order(graph, 0, directed=False, return_predecessors=True)
    if order.size != m:
        raise ConfigError("unwrap_aggregate: the members given are not one connected aggregate")
    xu = np.empty(m)
    xu[0] = xm[0]
    for k in order[1:]:
        p = pred[k]
        xu[k] = xu[p] + minimum_image(xm[k] - xm[p], box_width, True)
    spans = False
    if len(pairs):
        d_unwrapped = xu[pairs[:, 1]] - xu[pairs[:, 0]]
        d_image = minimum_image(xm[pairs[:, 1]] - xm[pairs[:, 0]], box_width, True)
        spans = bool(np.any(np.abs(d_unwrapped - d_image) > 0.25 * box_width))
    return xu, spans


def unwrap_components(x, labels, bonds, box_width: float, periodic_x: bool):
    """Unwrapped x of every particle and which components span the box, in one pass.

    ``bonds`` (M, 2) must connect the members of each component of ``labels``.  One
    breadth-first walk from a virtual node joined to the lowest member of each component
    places each particle at its parent plus the minimum-image separation (the lowest member
    keeps its x), as :func:`unwrap_aggregate` does one aggregate at a time; a component
    spans the box when one of its bonds then disagrees with the minimum image.

    Returns
    -------
    xu : array (N,)
    spans : array (K,) of bool, per label
    """
    x = np.asarray(x, float)
    labels = np.asarray(labels, np.int64)
    bonds = np.asarray(bonds, np.int64).reshape(-1, 2)
    n = x.size
    num = int(labels.max()) + 1 if n else 0
    spans = np.zeros(num, bool)
    if not periodic_x or n == 0:
        return x.copy(), spans
    _, first = np.unique(labels, return_index=True)
    rows = np.concatenate([bonds[:, 0], np.full(first.size, n)])
    cols = np.concatenate([bonds[:, 1], first])
    graph = coo_matrix((np.ones(rows.size), (rows, cols)), shape=(n + 1, n + 1))
    order, pred = breadth_first_order(graph, n, directed=False, return_predecessors=True)
    if order.size != n + 1:
        raise ConfigError("unwrap_components: the bonds do not connect every component")
    xu = x.copy()
    for k in order[1:]:
        parent = pred[k]
        if parent != n:
            xu[k] = xu[parent] + minimum_image(x[k] - x[parent], box_width, True)
    if len(bonds):
        i, j = bonds[:, 0], bonds[:, 1]
        bad = np.abs((xu[j] - xu[i]) - minimum_image(x[j] - x[i], box_width, True)) > 0.25 * box_width
        spans[np.unique(labels[i[bad]])] = True
    return xu, spans


def labels_from_ids(ids) -> np.ndarray:
    """Canonical labels 0..K-1 (numbered by each group's lowest particle index, as
    :func:`find_aggregates` numbers them) from any per-particle group ids, e.g. a
    trajectory's ``aggregate_id`` of one frame.

    Parameters
    ----------
    ids : array (N,) of int
        Particles with equal ids belong to one aggregate.
    """
    ids = np.asarray(ids)
    if ids.ndim != 1:
        raise ConfigError(f"aggregate ids must be a 1-D array; got shape {ids.shape}")
    _, first, inverse = np.unique(ids, return_index=True, return_inverse=True)
    order = np.argsort(first)
    remap = np.empty_like(order)
    remap[order] = np.arange(order.size)
    return remap[inverse.ravel()].astype(np.int64)


def connecting_gap(x, y, radius, members, box_width: float, periodic_x: bool) -> float:
    """Smallest gap threshold [m] under which ``members`` form one gap-rule component.

    The largest edge of the minimum spanning tree of the members' surface gaps (minimum
    image in x when periodic; negative gaps count as zero).  Walking bonds below it
    connects every member, so :func:`unwrap_aggregate` can unwrap an aggregate whose
    members are held together at larger gaps than ``gap_threshold``.  0 for one member.
    Dense in the members (O(m²) memory), meant for one aggregate at a time.
    """
    members = np.asarray(members, dtype=np.int64)
    if members.size < 2:
        return 0.0
    xm = np.asarray(x, float)[members]
    ym = np.asarray(y, float)[members]
    rm = np.asarray(radius, float)[members]
    dx = minimum_image(xm[:, None] - xm[None, :], box_width, periodic_x)
    dy = ym[:, None] - ym[None, :]
    gap = np.hypot(dx, dy) - rm[:, None] - rm[None, :]
    # the tree treats 0 as "no edge": shift every gap by one positive constant
    shift = 1.0 + float(np.max(np.abs(gap)))
    weights = np.triu(np.maximum(gap, 0.0) + shift, k=1)
    tree = minimum_spanning_tree(weights)
    return float(max(tree.data.max() - shift, 0.0))
