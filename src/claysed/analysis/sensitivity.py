"""Sensitivity sweeps: the last frame of each run under every aggregate definition.

A sensitivity sweep varies one simulation parameter (``<section>.<key>``, e.g.
``domain.area_fraction``) at one grid point over the replicate seeds (config
``sweeps.sensitivity``; docs/analysis.md "Sensitivity sweeps").  :func:`run_summary` gives,
for one trajectory, per definition (``gap``, ``energy``, ``engine`` when the file has
``aggregate_id``): the number of aggregates, the share of particles in them and the
densest aggregate of the last frame (NaN without aggregates).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from claysed import constants
from claysed.analysis.aggregates import frame_aggregates
from claysed.analysis.clusters import DEFAULT_GAP_THRESHOLD, describe_source
from claysed.analysis.energy import DEFAULT_WELL_DEPTH_KT, PairPhysics, well_labels
from claysed.analysis.io import _attr, particle_potentials
from claysed.analysis.statistics import valid_aggregates

SUMMARY_COLUMNS = ("aggregate_source", "aggregate_definition", "num_aggregates",
                   "fraction_aggregated", "max_aggregate_density")


def run_summary(ds, gap_threshold: float = DEFAULT_GAP_THRESHOLD,
                well_depth_kT: float = DEFAULT_WELL_DEPTH_KT, min_particles: int = 2,
                density_definition: str = "area2d", run_info: dict | None = None) -> pd.DataFrame:
    """One row per aggregate definition of the last frame of trajectory ``ds``."""
    x, y = ds["x"].to_numpy()[-1], ds["y"].to_numpy()[-1]
    radius = ds["radius"].to_numpy()
    width, periodic = float(_attr(ds, "box_width")), bool(int(_attr(ds, "periodic_x")))
    rho_s = float(_attr(ds, "solid_density", constants.KAOLINITE_DENSITY))
    rho_w = float(_attr(ds, "water_density", constants.WATER_DENSITY))
    ids = {"gap": None,
           "energy": well_labels(x, y, radius, particle_potentials(ds), width, periodic,
                                 PairPhysics.from_attrs(ds.attrs), well_depth_kT)}
    if "aggregate_id" in ds:
        ids["engine"] = ds["aggregate_id"].to_numpy()[-1]
    rows = []
    for source, labels in ids.items():
        table, _ = frame_aggregates(x, y, radius, width, periodic, rho_s, rho_w, gap_threshold,
                                    min_particles, density_definition, aggregate_ids=labels)
        valid = valid_aggregates(table)
        rows.append({**(run_info or {}), "aggregate_source": source,
                     "aggregate_definition": describe_source(source, gap_threshold, well_depth_kT),
                     "num_aggregates": int(len(table)),
                     "fraction_aggregated": float(table["num_particles"].sum() / radius.size),
                     "max_aggregate_density": float(valid["aggregate_density"].max())
                     if len(valid) else np.nan})
    return pd.DataFrame(rows)
