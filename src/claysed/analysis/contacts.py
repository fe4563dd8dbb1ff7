"""Per-frame contacts and clustered fractions of one run under every aggregate definition.

One row per stored frame (docs/analysis.md, "Contacts and the time series"):

* ``mean_height`` [m]: mean centre height of all particles.
* ``primary_contacts``: pairs whose surface gap is below ``gap_threshold`` (10 Å): pairs
  in the primary minimum, against the Born wall at 6 Å (the engine bonds a primary pair
  below its 8 Å capture gap); the pairs the gap rule counts.
* ``secondary_contacts``: pairs at a gap of at least ``gap_threshold`` whose pair energy
  is below ``-well_depth_kT`` kT: held in an outer (secondary) well the gap rule does not
  see.
* ``bound_pairs``: every pair below ``-well_depth_kT`` kT (primary or secondary), and the
  range of their gaps (``bound_gap_min``, ``bound_gap_max`` [m]) and well depths
  (``bound_depth_min``, ``bound_depth_max`` [kT], depth = -U/kT).
* ``num_aggregates_<source>``, ``fraction_aggregated_<source>`` for ``gap`` (the 10 Å
  rule), ``energy`` (the well rule) and, when the file has ``aggregate_id``, ``engine``:
  aggregates of at least ``min_particles`` and the share of particles in them.

:func:`empty_notes` turns the last frames into the sentence a figure prints for a
condition without aggregates, e.g. "0 pairs within 10 Å; 190 pairs bound below -10 kT at
1.4–2.3 nm, wells 113–165 kT".
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from claysed.analysis.clusters import (AGGREGATE_SOURCES, DEFAULT_GAP_THRESHOLD, components,
                                       labels_from_ids)
from claysed.analysis.energy import DEFAULT_WELL_DEPTH_KT, PairPhysics, check_well_depth, pair_energies
from claysed.errors import ConfigError

#: columns that are not per-source
CONTACT_COLUMNS = ("frame", "time", "mean_height", "primary_contacts", "secondary_contacts",
                   "bound_pairs", "bound_gap_min", "bound_gap_max", "bound_depth_min",
                   "bound_depth_max")


def _aggregated(labels, min_particles: int):
    counts = np.bincount(labels)
    big = counts >= min_particles
    return int(big.sum()), float(counts[big].sum() / labels.size)


def contact_series(x, y, radius, potential, time, box_width: float, periodic_x: bool,
                   physics: PairPhysics, gap_threshold: float = DEFAULT_GAP_THRESHOLD,
                   well_depth_kT: float = DEFAULT_WELL_DEPTH_KT, min_particles: int = 2,
                   aggregate_id=None, run_info: dict | None = None) -> pd.DataFrame:
    """The per-frame table of the module docstring for one run.

    Parameters
    ----------
    x, y : array (T, N) [m].  radius : array (N,) [m].  potential : array (N,) [V].
    time : array (T,) [s].
    physics : PairPhysics
        The run's force laws (:meth:`PairPhysics.from_attrs`).
    aggregate_id : array (T, N), optional
        The engine's cluster labels; without it there are no ``engine`` columns.
    run_info : dict, optional
        Columns repeated on every row (run, conditions, seed).
    """
    x = np.atleast_2d(np.asarray(x, float))
    y = np.atleast_2d(np.asarray(y, float))
    radius = np.asarray(radius, float)
    time = np.atleast_1d(np.asarray(time, float))
    if x.shape != y.shape or x.shape != (time.size, radius.size):
        raise ConfigError(f"x, y must be (time, particle) = ({time.size}, {radius.size}); "
                          f"got {x.shape}, {y.shape}")
    n_kT = check_well_depth(well_depth_kT)
    if int(min_particles) < 1:
        raise ConfigError(f"min_particles must be >= 1; got {min_particles}")
    if gap_threshold > physics.interaction_cutoff:
        raise ConfigError(f"gap_threshold {gap_threshold} m exceeds the run's interaction "
                          f"cutoff {physics.interaction_cutoff} m")
    if aggregate_id is not None:
        aggregate_id = np.atleast_2d(np.asarray(aggregate_id))
    rows = []
    for k in range(time.size):
        pairs, gaps, energy = pair_energies(x[k], y[k], radius, potential, box_width,
                                            periodic_x, physics)
        near = gaps < gap_threshold
        bound = energy < -n_kT
        row = {"frame": k, "time": float(time[k]), "mean_height": float(np.mean(y[k])),
               "primary_contacts": int(near.sum()),
               "secondary_contacts": int((bound & ~near).sum()),
               "bound_pairs": int(bound.sum())}
        if bound.any():
            row.update(bound_gap_min=float(gaps[bound].min()), bound_gap_max=float(gaps[bound].max()),
                       bound_depth_min=float(-energy[bound].max()),
                       bound_depth_max=float(-energy[bound].min()))
        else:
            row.update(bound_gap_min=np.nan, bound_gap_max=np.nan, bound_depth_min=np.nan,
                       bound_depth_max=np.nan)
        labels = {"gap": components(radius.size, pairs[near]),
                  "energy": components(radius.size, pairs[bound])}
        if aggregate_id is not None:
            labels["engine"] = labels_from_ids(aggregate_id[k])
        for source in AGGREGATE_SOURCES:
            if source in labels:
                count, share = _aggregated(labels[source], int(min_particles))
                row[f"num_aggregates_{source}"] = count
                row[f"fraction_aggregated_{source}"] = share
        rows.append(row)
    table = pd.DataFrame(rows)
    for pos, (key, value) in enumerate(dict(run_info or {}).items()):
        table.insert(pos, key, value)
    table["gap_threshold"] = float(gap_threshold)
    table["well_depth_kT"] = n_kT
    return table


def dataset_contacts(ds, run: str, gap_threshold: float = DEFAULT_GAP_THRESHOLD,
                     well_depth_kT: float = DEFAULT_WELL_DEPTH_KT,
                     min_particles: int = 2) -> pd.DataFrame:
    """:func:`contact_series` of a trajectory Dataset (:func:`claysed.analysis.read_trajectory`)."""
    from claysed.analysis.io import _attr, particle_potentials

    info = {"run": run, "ionic_strength": float(_attr(ds, "ionic_strength")),
            "surface_potential": float(_attr(ds, "surface_potential")),
            "seed": _attr(ds, "seed", -1)}
    time = ds["time"].to_numpy() if "time" in ds.coords else np.arange(ds.sizes["time"], dtype=float)
    ids = ds["aggregate_id"].to_numpy() if "aggregate_id" in ds else None
    return contact_series(ds["x"].to_numpy(), ds["y"].to_numpy(), ds["radius"].to_numpy(),
                          particle_potentials(ds), time, float(_attr(ds, "box_width")),
                          bool(int(_attr(ds, "periodic_x"))), PairPhysics.from_attrs(ds.attrs),
                          gap_threshold, well_depth_kT, min_particles, ids, info)


def _num(value):
    """2 significant digits below 100, whole numbers above (190, 1.4, 0.051)."""
    return f"{value:.0f}" if abs(value) >= 100 else f"{value:.2g}"


def _range(low, high, scale):
    lo, hi = _num(low * scale), _num(high * scale)
    return lo if lo == hi else f"{lo}–{hi}"


def empty_notes(contacts: pd.DataFrame) -> dict[tuple[float, float], str]:
    """Per (ionic_strength, surface_potential): what the last frames hold, in numbers.

    "0 pairs within 10 Å; 190 pairs bound below −10 kT at 1.4–2.3 nm, wells 113–165 kT":
    the mean over the condition's runs of the primary contacts and of the bound pairs, and
    the range over those runs of the bound pairs' gaps and well depths.
    """
    if contacts.empty:
        return {}
    last = contacts[contacts["frame"] == contacts.groupby("run")["frame"].transform("max")]
    notes = {}
    for (ionic, potential), g in last.groupby(["ionic_strength", "surface_potential"]):
        threshold = float(g["gap_threshold"].iloc[0]) * 1e10
        depth = float(g["well_depth_kT"].iloc[0])
        text = f"{g['primary_contacts'].mean():.0f} pairs within {threshold:.3g} Å"
        bound = g["bound_pairs"].mean()
        text += f"; {bound:.0f} pairs bound below −{depth:g} kT"
        if np.isfinite(g["bound_gap_min"]).any():
            text += (f" at {_range(g['bound_gap_min'].min(), g['bound_gap_max'].max(), 1e9)} nm, "
                     f"wells {_range(g['bound_depth_min'].min(), g['bound_depth_max'].max(), 1)} kT")
        notes[(float(ionic), float(potential))] = text
    return notes
