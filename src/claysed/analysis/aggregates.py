"""Per-aggregate, per-frame properties: size, mass, density, settling velocity.

Definitions (docs/analysis.md gives the derivations):

* **mass** — each disc is treated as a sphere of the particle radius for mass,
  ``m_i = ρ_s (4/3) π r_i³``; the aggregate's solid mass is ``Σ m_i``.
* **centroid** — mass-weighted mean of the member centres (unwrapped across a periodic
  seam, then folded back into [0, box_width)).
* **size** — ``aggregate_size = 2R``, the diameter of the minimal circle enclosing the
  member discs (:func:`claysed.analysis.geometry.enclosing_circle`).
* **radius of gyration** — of the member discs as uniform 2-D discs, area-weighted:
  ``R_g² = Σ a_i (|p_i - c_a|² + r_i²/2) / Σ a_i``, ``a_i = π r_i²``, ``c_a`` the
  area-weighted centroid (a lone disc has ``R_g = r/√2``).
* **solid fraction** φ under three definitions:
  ``area2d``   φ = Σ π r_i² / (π R²)   (default; docs/physics-notes.md §4)
  ``sphere3d`` φ = Σ (4/3)π r_i³ / ((4/3)π R³)
  ``gyration`` φ = Σ π r_i² / (π R_eq²) with ``R_eq = √2 R_g`` (the uniform disc with the
  same radius of gyration).
* **density** ``ρ = ρ_w + φ (ρ_s - ρ_w)`` (aggregate plus pore water).
* **settling velocity** — positive downward: for an aggregate with member set M at frame
  k, ``v = -(ȳ_M(t_k) - ȳ_M(t_{k-1})) / (t_k - t_{k-1})`` where ``ȳ_M`` is the
  mass-weighted mean height of *the same particles* M in both frames (a backward
  difference, independent of how labels are numbered).  The aggregate's predecessor
  (``parent_label``) is the label, in frame k-1, holding the largest share of M's mass.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from claysed.analysis.clusters import (
    DEFAULT_AGGREGATE_SOURCE,
    DEFAULT_GAP_THRESHOLD,
    bonded_pairs,
    check_aggregate_source,
    components,
    connecting_gap,
    describe_source,
    find_aggregates,
    labels_from_ids,
    unwrap_aggregate,
    unwrap_components,
)
from claysed.analysis.energy import DEFAULT_WELL_DEPTH_KT, check_well_depth, well_bonds
from claysed.analysis.geometry import enclosing_circle
from claysed.errors import ConfigError

DENSITY_DEFINITIONS = ("area2d", "sphere3d", "gyration")
DEFAULT_DENSITY_DEFINITION = "area2d"
DEFAULT_MIN_PARTICLES = 2

# Run-identifying columns copied from the trajectory's global attributes.
RUN_COLUMNS = ("run", "ionic_strength", "surface_potential", "seed", "method")


def check_density_definition(definition: str) -> str:
    if definition not in DENSITY_DEFINITIONS:
        raise ConfigError(
            f"density_definition must be one of {', '.join(DENSITY_DEFINITIONS)}; got {definition!r}"
        )
    return definition


def density_from_fraction(phi, solid_density: float, water_density: float):
    """Bulk density [kg/m³] of solid fraction ``phi`` plus pore water: ρ_w + φ(ρ_s − ρ_w)."""
    return water_density + np.asarray(phi, dtype=float) * (solid_density - water_density)


def solid_fractions(x, y, radius, circle_radius: float) -> dict[str, float]:
    """Solid fraction φ of one aggregate under each of :data:`DENSITY_DEFINITIONS`.

    ``x`` must be unwrapped.  Returns ``{"area2d": ..., "sphere3d": ..., "gyration": ...}``
    and the area-weighted 2-D radius of gyration under ``"radius_of_gyration"`` [m].
    """
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    r = np.asarray(radius, float)
    R = float(circle_radius)
    a = r**2
    cx, cy = np.sum(a * x) / a.sum(), np.sum(a * y) / a.sum()
    rg2 = np.sum(a * ((x - cx) ** 2 + (y - cy) ** 2 + 0.5 * r**2)) / a.sum()
    return {
        "area2d": float(np.sum(r**2) / R**2),
        "sphere3d": float(np.sum(r**3) / R**3),
        "gyration": float(np.sum(r**2) / (2.0 * rg2)),
        "radius_of_gyration": float(np.sqrt(rg2)),
    }


def frame_aggregates(x, y, radius, box_width: float, periodic_x: bool,
                     solid_density: float, water_density: float,
                     gap_threshold: float = DEFAULT_GAP_THRESHOLD,
                     min_particles: int = DEFAULT_MIN_PARTICLES,
                     density_definition: str = DEFAULT_DENSITY_DEFINITION,
                     labels=None, aggregate_ids=None, bonds=None):
    """Properties of every aggregate of one frame.

    Parameters
    ----------
    x, y, radius : array (N,)
        Centres [m] and radii [m].
    box_width : float
        [m].  periodic_x : bool.
    solid_density, water_density : float
        [kg/m³].
    gap_threshold : float
        Bond gap [m].  min_particles : int, smallest member count reported as an aggregate.
    labels : array (N,), optional
        Precomputed :func:`find_aggregates` labels.
    aggregate_ids : array (N,) of int, optional
        Aggregates from these group ids instead of the gap rule (the engine's
        ``aggregate_id``; ``aggregate_source: engine``); ``labels`` must then be None.
        Each such aggregate is unwrapped along the gaps that connect its members
        (:func:`claysed.analysis.clusters.connecting_gap`), which may exceed
        ``gap_threshold``.
    bonds : array (M, 2) of int, optional
        With ``aggregate_ids``: pairs that connect each aggregate's members (the gap rule's
        or the well rule's bonds); the aggregates are then unwrapped along them in one pass
        (:func:`claysed.analysis.clusters.unwrap_components`) instead.

    Returns
    -------
    (DataFrame, labels)
        One row per aggregate with ``num_particles >= min_particles``; columns as in
        :data:`claysed.analysis.tables.COLUMNS` (without run, frame and velocity columns).
    """
    check_density_definition(density_definition)
    if int(min_particles) < 1:
        raise ConfigError(f"min_particles must be >= 1; got {min_particles}")
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    radius = np.asarray(radius, float)
    from_ids = aggregate_ids is not None
    if from_ids:
        if labels is not None:
            raise ConfigError("give labels or aggregate_ids, not both")
        labels = labels_from_ids(aggregate_ids)
        if labels.size != radius.size:
            raise ConfigError(f"aggregate_ids has {labels.size} entries for {radius.size} particles")
    elif labels is None:
        labels = find_aggregates(x, y, radius, box_width, periodic_x, gap_threshold)
    mass = solid_density * (4.0 / 3.0) * np.pi * radius**3
    counts = np.bincount(labels)
    if bonds is not None:
        if not from_ids:
            raise ConfigError("bonds go with aggregate_ids")
        xu_all, spans_all = unwrap_components(x, labels, bonds, box_width, periodic_x)
    rows = []
    for lab in np.flatnonzero(counts >= min_particles):
        members = np.flatnonzero(labels == lab)
        if bonds is not None:
            xu, spans = xu_all[members], bool(spans_all[lab])
        else:
            walk_gap = gap_threshold
            if from_ids:  # members may be held together beyond gap_threshold
                walk_gap = max(gap_threshold, connecting_gap(x, y, radius, members, box_width,
                                                              periodic_x) * (1 + 1e-9) + 1e-15)
            xu, spans = unwrap_aggregate(x, y, radius, members, box_width, periodic_x, walk_gap)
        ym, rm, mm = y[members], radius[members], mass[members]
        cx, cy, R = enclosing_circle(xu, ym, rm)
        phi = solid_fractions(xu, ym, rm, R)
        gx = float(np.sum(mm * xu) / mm.sum())
        if periodic_x:
            gx = float(np.mod(gx, box_width))
            cx = float(np.mod(cx, box_width))
        row = {
            "aggregate_label": int(lab),
            "num_particles": int(members.size),
            "solid_mass": float(mm.sum()),
            "centroid_x": gx,
            "centroid_y": float(np.sum(mm * ym) / mm.sum()),
            "lowest_height": float(np.min(ym - rm)),
            "circle_x": float(cx),
            "circle_y": float(cy),
            "aggregate_size": 2.0 * R if not spans else np.nan,
            "radius_of_gyration": phi["radius_of_gyration"] if not spans else np.nan,
            "spans_box": bool(spans),
        }
        for d in DENSITY_DEFINITIONS:
            f = phi[d] if not spans else np.nan
            row[f"solid_fraction_{d}"] = f
            row[f"aggregate_density_{d}"] = float(density_from_fraction(f, solid_density, water_density))
        row["density_definition"] = density_definition
        row["aggregate_density"] = row[f"aggregate_density_{density_definition}"]
        rows.append(row)
    if not rows:
        empty = {c: pd.Series(dtype=_dtype(c)) for c in _FRAME_COLUMNS}
        return pd.DataFrame(empty), labels
    return pd.DataFrame(rows, columns=list(_FRAME_COLUMNS)), labels


def _dtype(column: str):
    if column in ("aggregate_label", "num_particles"):
        return "int64"
    if column == "spans_box":
        return "bool"
    if column == "density_definition":
        return "object"
    return "float64"


_FRAME_COLUMNS = (
    "aggregate_label", "num_particles", "solid_mass", "centroid_x", "centroid_y",
    "lowest_height", "circle_x", "circle_y", "aggregate_size", "radius_of_gyration",
    "spans_box",
    *(f"{p}_{d}" for d in DENSITY_DEFINITIONS for p in ("solid_fraction", "aggregate_density")),
    "density_definition", "aggregate_density",
)


def aggregate_table(x, y, radius, time, box_width: float, periodic_x: bool,
                    solid_density: float, water_density: float,
                    gap_threshold: float = DEFAULT_GAP_THRESHOLD,
                    min_particles: int = DEFAULT_MIN_PARTICLES,
                    density_definition: str = DEFAULT_DENSITY_DEFINITION,
                    run_info: dict | None = None,
                    aggregate_source: str = DEFAULT_AGGREGATE_SOURCE, aggregate_id=None,
                    pair_physics=None, surface_potential=None,
                    well_depth_kT: float = DEFAULT_WELL_DEPTH_KT):
    """Tidy per-aggregate, per-frame table and the per-frame time series of one run.

    Parameters
    ----------
    x, y : array (T, N)
        Centres [m] per frame.  radius : array (N,) [m].  time : array (T,) [s].
    run_info : dict, optional
        Values of :data:`RUN_COLUMNS` (and anything else) repeated on every row.
    aggregate_source : {"gap", "engine", "energy"}
        ``"gap"`` (default, the paper's rule); ``"engine"``: aggregates are the groups of
        ``aggregate_id`` (T, N), the engine's rigid clusters, which must then be given;
        ``"energy"``: the well rule, pairs whose energy is below ``-well_depth_kT`` kT
        (:func:`claysed.analysis.energy.well_labels`), which needs ``pair_physics``
        (:class:`claysed.analysis.energy.PairPhysics`) and ``surface_potential`` (N,) [V].

    Returns
    -------
    (aggregates, timeseries) : tuple of DataFrame
    """
    x = np.atleast_2d(np.asarray(x, float))
    y = np.atleast_2d(np.asarray(y, float))
    radius = np.asarray(radius, float)
    time = np.atleast_1d(np.asarray(time, float))
    if x.shape != y.shape or x.shape[0] != time.size or x.shape[1] != radius.size:
        raise ConfigError(
            f"x, y must be (time, particle) = ({time.size}, {radius.size}); got {x.shape}, {y.shape}"
        )
    if time.size == 0:
        raise ConfigError("trajectory has no frames")
    check_aggregate_source(aggregate_source)
    if aggregate_source == "engine":
        if aggregate_id is None:
            raise ConfigError("aggregate_source 'engine' needs the trajectory's aggregate_id")
        aggregate_id = np.atleast_2d(np.asarray(aggregate_id))
        if aggregate_id.shape != x.shape:
            raise ConfigError(f"aggregate_id must be (time, particle) = {x.shape}; got {aggregate_id.shape}")
    if aggregate_source == "energy":
        check_well_depth(well_depth_kT)
        if pair_physics is None or surface_potential is None:
            raise ConfigError("aggregate_source 'energy' needs the run's pair_physics and "
                              "surface_potential")
    if time.size > 1 and np.any(np.diff(time) <= 0):
        raise ConfigError("trajectory times must be strictly increasing")
    mass = solid_density * (4.0 / 3.0) * np.pi * radius**3
    frames, series = [], []
    prev_labels = None
    for k in range(time.size):
        ids = bonds = None
        if aggregate_source == "engine":
            ids = aggregate_id[k]
        elif aggregate_source == "energy":
            ids, bonds = well_bonds(x[k], y[k], radius, surface_potential, box_width,
                                    periodic_x, pair_physics, well_depth_kT)
        else:  # the gap rule, unwrapped in one pass along its own bonds
            bonds = bonded_pairs(x[k], y[k], radius, box_width, periodic_x, gap_threshold)
            ids = components(radius.size, bonds)
        table, labels = frame_aggregates(
            x[k], y[k], radius, box_width, periodic_x, solid_density, water_density,
            gap_threshold, min_particles, density_definition, aggregate_ids=ids, bonds=bonds,
        )
        velocity = np.full(len(table), np.nan)
        parent = np.full(len(table), -1, dtype=np.int64)
        parent_share = np.full(len(table), np.nan)
        if prev_labels is not None:
            dt = time[k] - time[k - 1]
            for n, lab in enumerate(table["aggregate_label"].to_numpy()):
                members = labels == lab
                mm = mass[members]
                y_now = np.sum(mm * y[k][members]) / mm.sum()
                y_before = np.sum(mm * y[k - 1][members]) / mm.sum()
                velocity[n] = -(y_now - y_before) / dt
                share = np.bincount(prev_labels[members], weights=mm)
                parent[n] = int(np.argmax(share))
                parent_share[n] = float(share.max() / mm.sum())
        table.insert(0, "time", time[k])
        table.insert(0, "frame", k)
        table["settling_velocity"] = velocity
        table["parent_label"] = parent
        table["parent_mass_fraction"] = parent_share
        frames.append(table)
        sizes = table["aggregate_size"].to_numpy(dtype=float)
        series.append({
            "frame": k,
            "time": time[k],
            "num_aggregates": int(len(table)),
            "num_aggregated_particles": int(table["num_particles"].sum()),
            "fraction_aggregated": float(table["num_particles"].sum() / radius.size),
            "mean_aggregate_size": float(np.nanmean(sizes)) if np.any(np.isfinite(sizes)) else np.nan,
            "max_aggregate_size": float(np.nanmax(sizes)) if np.any(np.isfinite(sizes)) else np.nan,
        })
        prev_labels = labels
    nonempty = [f for f in frames if len(f)] or frames[:1]
    aggregates = pd.concat(nonempty, ignore_index=True)
    timeseries = pd.DataFrame(series)
    info = dict(run_info or {})
    info.setdefault("solid_density", solid_density)
    info.setdefault("water_density", water_density)
    info.setdefault("aggregate_source", aggregate_source)
    info.setdefault("aggregate_definition",
                    describe_source(aggregate_source, gap_threshold, well_depth_kT))
    for df in (aggregates, timeseries):
        for pos, (key, value) in enumerate(info.items()):
            df.insert(pos, key, value)
    aggregates["parent_label"] = aggregates["parent_label"].astype("int64")
    return aggregates, timeseries


def final_frame(aggregates: pd.DataFrame, timeseries: pd.DataFrame | None = None) -> pd.DataFrame:
    """Rows of the last frame of each run (the state the paper's Figures 6 and 7 show).

    The last frame is taken from ``timeseries`` when given (it has a row for every frame,
    with or without aggregates); otherwise from ``aggregates`` itself, which cannot tell
    a last frame without aggregates from a missing one.
    """
    if aggregates.empty:
        return aggregates
    source = timeseries if timeseries is not None and not timeseries.empty else aggregates
    if "run" not in aggregates or "run" not in source:
        return aggregates[aggregates["frame"] == source["frame"].max()]
    last = source.groupby("run")["frame"].max()
    return aggregates[aggregates["frame"].to_numpy() == aggregates["run"].map(last).to_numpy()]
