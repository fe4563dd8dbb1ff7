"""Figure 5 style: snapshots of one initial configuration at several ionic strengths.

Rows are the trajectories (ordered by ionic strength), columns the requested times (the
nearest stored frame is shown and its time printed).  Discs are drawn to scale in data
units with equal aspect; members of an aggregate (found by the gap rule of
:mod:`claysed.analysis.clusters`, not by the engine's labels) share a colour, particles in
no aggregate are grey.  Colours come from a qualitative palette and are chosen so that
neighbouring aggregates differ (:func:`aggregate_colours`).  Each panel's title gives the
ionic strength, the time and the number of aggregates ("no aggregates" when there are
none), so no text is drawn over the particles.  Discs cut by a periodic side are drawn on
both sides.
"""

from __future__ import annotations

import numpy as np
from matplotlib.collections import EllipseCollection

from claysed import quantities
from claysed.errors import ConfigError
from claysed.analysis.clusters import (DEFAULT_GAP_THRESHOLD, bonded_pairs, describe_source,
                                       find_aggregates)
from claysed.figures import style

FREE_COLOUR = (0.78, 0.78, 0.78)
# palette step between consecutive aggregate labels: coprime with the palette size, so
# aggregates numbered one after the other start from different colours
_STEP = 4


def aggregate_colours(x, y, r, labels, aggregate_labels, box_width, periodic,
                      palette=style.QUALITATIVE):
    """Palette index of each aggregate, different from that of every neighbouring one.

    Two aggregates neighbour each other when a member of one lies within two mean particle
    diameters (surface gap) of a member of the other.  Aggregates are coloured in label
    order, greedily: each takes the first colour, in the palette rotated by ``_STEP`` times
    its label, that no coloured neighbour has (if all have one, the least used among the
    neighbours).  Deterministic: the same frame always gets the same colours.

    Returns
    -------
    dict
        aggregate label -> index into ``palette``.
    """
    n = len(palette)
    wanted = set(int(a) for a in aggregate_labels)
    reach = 4.0 * float(np.mean(r))
    pairs = bonded_pairs(x, y, r, box_width, periodic, reach)
    neighbours = {a: set() for a in wanted}
    for i, j in pairs:
        a, b = int(labels[i]), int(labels[j])
        if a != b and a in wanted and b in wanted:
            neighbours[a].add(b)
            neighbours[b].add(a)
    colour = {}
    for a in sorted(wanted):
        taken = [colour[b] for b in neighbours[a] if b in colour]
        order = [(a * _STEP + k) % n for k in range(n)]
        free = [c for c in order if c not in taken]
        colour[a] = free[0] if free else min(order, key=taken.count)
    return colour


def _draw_frame(ax, x, y, r, box_width, box_height, periodic, gap_threshold, min_particles):
    labels = find_aggregates(x, y, r, box_width, periodic, gap_threshold)
    counts = np.bincount(labels)
    big = np.flatnonzero(counts >= min_particles)
    index = aggregate_colours(x, y, r, labels, big, box_width, periodic)
    colour_of = {lab: style.QUALITATIVE[k] for lab, k in index.items()}
    colours = np.array([colour_of.get(lab, FREE_COLOUR) for lab in labels])
    f = quantities.display_factor("x")
    xs, ys, rs, cs = [x], [y], [r], [colours]
    if periodic:
        for shift, near in ((box_width, x - r < 0), (-box_width, x + r > box_width)):
            xs.append(x[near] + shift)
            ys.append(y[near])
            rs.append(r[near])
            cs.append(colours[near])
    X, Y, Rr, C = (np.concatenate(a) for a in (xs, ys, rs, cs))
    coll = EllipseCollection(2 * Rr * f, 2 * Rr * f, np.zeros_like(Rr), units="xy",
                             offsets=np.column_stack([X * f, Y * f]),
                             offset_transform=ax.transData, facecolors=C,
                             edgecolors="k", linewidths=0.2)
    ax.add_collection(coll)
    ax.set_xlim(0, box_width * f)
    ax.set_ylim(0, box_height * f)
    ax.set_aspect("equal")
    return len(big)


def default_rows(pairs):
    """The rows Figure 5 shows unless the config sets them: ``(surface_potential,
    [ionic_strength, ...])`` from the grid's ``(ionic_strength, surface_potential)`` pairs.

    The potential is the one run at the most ionic strengths (ties: the lowest, where
    aggregation is strongest); the rows are its ionic strengths, all of them if three or
    fewer, else the lowest, the middle one and the highest (the paper's low, medium, high).
    The default paper-mode grid gives 0.05 V and 0.001, 0.1, 1 mol/L.
    """
    by_potential = {}
    for ionic, potential in pairs:
        by_potential.setdefault(float(potential), set()).add(float(ionic))
    if not by_potential:
        raise ConfigError("figures.figure5: the grid holds no run")
    potential = min(by_potential, key=lambda p: (-len(by_potential[p]), p))
    values = sorted(by_potential[potential])
    if len(values) > 3:
        values = [values[0], values[len(values) // 2], values[-1]]
    return potential, values


def snapshot_times(times, duration: float, frame_interval: float,
                   key: str = "figures.figure5.times"):
    """The stored frame times Figure 5's columns show.

    ``times`` None: the start, a seventh, half and the end of the run (the paper's 0, 1,
    3.5 and 7 s of 7 s), each snapped to its nearest frame, a frame once.  Given times are
    snapped likewise, but a time beyond the run, or two times that snap to one frame, are
    refused with a :class:`ConfigError` naming ``key`` (a panel would otherwise show
    another time than asked, or repeat one).
    """
    from claysed.engine.run import frame_times

    frames = frame_times(float(duration), float(frame_interval))
    given = times is not None
    wanted = [0.0, duration / 7.0, duration / 2.0, float(duration)] if not given else [float(t) for t in times]
    chosen = []
    for t in wanted:
        if given and t > duration * (1 + 1e-9):
            raise ConfigError(
                f"{key} = {list(times)!r}: {t:g} s is beyond the run (simulation.numerics.duration = "
                f"{duration:g} s); give times from 0 to {duration:g} s, or leave {key} null for 0, 1/7, 1/2 "
                "and all of the run")
        frame = float(f"{frames[int(np.argmin(np.abs(frames - t)))]:.12g}")
        if frame in chosen:
            if given:
                raise ConfigError(
                    f"{key} = {list(times)!r}: {t:g} s and another time both show the frame at {frame:g} s "
                    f"(frames every {frame_interval:g} s); give each frame once")
            continue
        chosen.append(frame)
    return chosen


def figure5(trajectories, times, gap_threshold: float = DEFAULT_GAP_THRESHOLD,
            min_particles: int = 2, panel_width: float = 2.6):
    """Snapshot grid.

    Parameters
    ----------
    trajectories : sequence of xarray.Dataset
        Trajectories in the engine's layout, usually the same seed at low, medium and high
        ionic strength.  If their first frames differ, the figure says so.
    times : sequence of float
        Times [s] to show (nearest frame).
    gap_threshold : float
        [m], as for the analysis.  min_particles : int.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    style.apply()
    trajectories = sorted(trajectories, key=lambda d: float(d.attrs.get("ionic_strength", np.nan)))
    times = list(times)
    nrow, ncol = len(trajectories), len(times)
    aspect = max(float(d.attrs["box_height"]) / float(d.attrs["box_width"]) for d in trajectories)
    # "compressed": constrained layout that closes the gaps left by equal-aspect panels
    fig, axes = plt.subplots(nrow, ncol, squeeze=False, sharex=True, sharey=True,
                             layout="compressed",
                             figsize=(panel_width * ncol, panel_width * aspect * nrow + 0.6))
    first = [(d["x"].isel(time=0).to_numpy(), d["y"].isel(time=0).to_numpy()) for d in trajectories]
    same_start = all(a[0].shape == first[0][0].shape and np.allclose(a[0], first[0][0])
                     and np.allclose(a[1], first[0][1]) for a in first)
    for i, ds in enumerate(trajectories):
        tvals = ds["time"].to_numpy()
        r = ds["radius"].to_numpy()
        for j, t in enumerate(times):
            k = int(np.argmin(np.abs(tvals - t)))
            ax = axes[i, j]
            count = _draw_frame(ax, ds["x"].isel(time=k).to_numpy(),
                                ds["y"].isel(time=k).to_numpy(), r,
                                float(ds.attrs["box_width"]), float(ds.attrs["box_height"]),
                                bool(int(ds.attrs["periodic_x"])), gap_threshold, min_particles)
            ionic = float(ds.attrs.get("ionic_strength", np.nan))
            found = {0: "no aggregates", 1: "1 aggregate"}.get(count, f"{count} aggregates")
            ax.set_title(f"I = {ionic:g} {quantities.QUANTITIES['ionic_strength'][2]}, "
                         f"t = {tvals[k]:.3g} s\n{found}", fontsize="small")
    fig.supxlabel(f"{quantities.label('x')}\ncoloured: aggregates by the "
                  f"{describe_source('gap', gap_threshold)}", fontsize="small")
    fig.supylabel(quantities.label("y"), fontsize="small")
    if not same_start:
        fig.suptitle("note: the trajectories do not share one initial configuration",
                     fontsize="small", color="firebrick")
    return fig
