"""Read a trajectory file and write the aggregate tables (CSV plus a JSON units sidecar).

The trajectory is the netCDF layout the engine writes (docs/analysis.md): dims ``time``,
``particle``; ``x``, ``y`` (time, particle) [m]; ``radius`` (particle) [m]; global
attributes ``box_width`` [m], ``periodic_x`` and the run parameters.  Only ``x``, ``y``,
``radius``, ``box_width`` and ``periodic_x`` are required; ``aggregate_id`` (time,
particle) is read only with ``aggregate_source="engine"``.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import pandas as pd

from claysed import __version__
from claysed import constants
from claysed.analysis.aggregates import (
    DEFAULT_DENSITY_DEFINITION,
    DEFAULT_MIN_PARTICLES,
    aggregate_table,
    check_density_definition,
)
from claysed.analysis.clusters import (
    DEFAULT_AGGREGATE_SOURCE,
    DEFAULT_GAP_THRESHOLD,
    check_aggregate_source,
)
from claysed.analysis.energy import DEFAULT_WELL_DEPTH_KT, PairPhysics
from claysed.analysis.tables import column_attrs
from claysed.errors import ConfigError

AGGREGATES_FILE = "aggregates.csv"
TIMESERIES_FILE = "timeseries.csv"
SIDECAR_FILE = "aggregates.json"


def read_trajectory(path):
    """Open a trajectory netCDF file fully into memory, or raise ConfigError naming it."""
    import xarray as xr

    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"{path}: trajectory file not found")
    try:
        # decode_times=False: time stays elapsed seconds (its units name a nominal date)
        with xr.open_dataset(path, decode_times=False) as ds:
            ds = ds.load()
    except Exception as error:  # netCDF4/h5py raise OSError, ValueError, RuntimeError...
        # one line: xarray's message for a file no backend knows spans several
        raise ConfigError(
            f"{path}: not a readable netCDF trajectory ({type(error).__name__}: {' '.join(str(error).split())})"
        ) from None
    missing = [v for v in ("x", "y", "radius") if v not in ds]
    missing += [a for a in ("box_width", "periodic_x") if a not in ds.attrs]
    if missing:
        raise ConfigError(f"{path}: trajectory lacks {', '.join(missing)}")
    if ds["x"].dims != ("time", "particle") or ds["y"].dims != ("time", "particle"):
        raise ConfigError(f"{path}: x and y must have dims (time, particle); got {ds['x'].dims}")
    if ds["radius"].dims != ("particle",):
        raise ConfigError(f"{path}: radius must have dims (particle,); got {ds['radius'].dims}")
    return ds


def _attr(ds, name, default=np.nan):
    value = ds.attrs.get(name, default)
    if isinstance(value, np.ndarray) and value.size == 1:
        value = value.item()
    if isinstance(value, np.generic):
        value = value.item()
    return value


def analyse_dataset(ds, run: str = "", gap_threshold: float = DEFAULT_GAP_THRESHOLD,
                    min_particles: int = DEFAULT_MIN_PARTICLES,
                    density_definition: str = DEFAULT_DENSITY_DEFINITION,
                    aggregate_source: str = DEFAULT_AGGREGATE_SOURCE,
                    well_depth_kT: float = DEFAULT_WELL_DEPTH_KT):
    """Aggregate tables of one trajectory Dataset; see :func:`aggregate_table`.

    ``aggregate_source="engine"`` takes aggregates from the Dataset's ``aggregate_id``
    instead of the gap rule, and raises ConfigError if it has none; ``"energy"`` applies
    the well rule with the run's own force laws (its ``physics.*`` attributes and
    per-particle ``surface_potential``).
    """
    check_density_definition(density_definition)
    check_aggregate_source(aggregate_source)
    if int(_attr(ds, "periodic_y", 0)):
        # the tables unwrap aggregates across the x period only: across the y seam an
        # aggregate would be split, and its fitted size and density wrong
        raise ConfigError("the trajectory is periodic in y (domain.top_boundary: periodic); the aggregate tables "
                          "handle a periodic x only: use claysed.analysis.fractal.trajectory_clusters for such runs")
    aggregate_id = None
    if aggregate_source == "engine":
        if "aggregate_id" not in ds:
            raise ConfigError("aggregate_source 'engine': the trajectory has no aggregate_id variable")
        if ds["aggregate_id"].dims != ("time", "particle"):
            raise ConfigError(f"aggregate_id must have dims (time, particle); got {ds['aggregate_id'].dims}")
        aggregate_id = ds["aggregate_id"].to_numpy()
    well = {}
    if aggregate_source == "energy":
        well = dict(pair_physics=PairPhysics.from_attrs(ds.attrs),
                    surface_potential=particle_potentials(ds), well_depth_kT=well_depth_kT)
    solid_density = float(_attr(ds, "solid_density", constants.KAOLINITE_DENSITY))
    water_density = float(_attr(ds, "water_density", constants.WATER_DENSITY))
    run_info = {
        "run": run,
        "ionic_strength": float(_attr(ds, "ionic_strength")),
        "surface_potential": float(_attr(ds, "surface_potential")),
        "seed": _attr(ds, "seed", -1),
        "method": str(_attr(ds, "method", "")),
    }
    time = ds["time"].to_numpy() if "time" in ds.coords else np.arange(ds.sizes["time"], dtype=float)
    return aggregate_table(
        ds["x"].to_numpy(), ds["y"].to_numpy(), ds["radius"].to_numpy(), time,
        float(_attr(ds, "box_width")), bool(int(_attr(ds, "periodic_x"))),
        solid_density, water_density, gap_threshold, min_particles, density_definition,
        run_info, aggregate_source, aggregate_id, **well,
    )


def particle_potentials(ds):
    """Per-particle surface potentials [V]: the ``surface_potential`` variable, else the
    run's ``surface_potential`` attribute for every particle."""
    if "surface_potential" in ds.data_vars:
        return ds["surface_potential"].to_numpy().astype(float)
    if "surface_potential" not in ds.attrs:
        raise ConfigError("the well rule needs surface potentials: the trajectory has neither "
                          "a surface_potential variable nor attribute")
    return np.full(ds.sizes["particle"], float(_attr(ds, "surface_potential")))


def analyse_trajectory(path, gap_threshold: float = DEFAULT_GAP_THRESHOLD,
                       min_particles: int = DEFAULT_MIN_PARTICLES,
                       density_definition: str = DEFAULT_DENSITY_DEFINITION,
                       aggregate_source: str = DEFAULT_AGGREGATE_SOURCE,
                       well_depth_kT: float = DEFAULT_WELL_DEPTH_KT):
    """Read ``path`` and return ``(aggregates, timeseries)``; ``run`` is the file stem."""
    ds = read_trajectory(path)
    return analyse_dataset(ds, Path(path).stem, gap_threshold, min_particles, density_definition,
                           aggregate_source, well_depth_kT)


def write_text_atomic(path, text: str) -> None:
    """Write ``text`` to a temporary file beside ``path``, then rename it onto ``path``: a
    reader never sees half a file, and a crash leaves at most a hidden temporary."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
    tmp.write_text(text)
    os.replace(tmp, path)


_PAGE_STYLE = """
body { font-family: system-ui, sans-serif; font-size: 14px; margin: 1em; }
table { border-collapse: collapse; font-variant-numeric: tabular-nums; }
th, td { border: 1px solid #ccc; padding: 2px 6px; text-align: right; white-space: nowrap; }
th { background: #f0f0f0; position: sticky; top: 0; }
tbody tr:nth-child(even) { background: #fafafa; }
"""


def table_page(table: pd.DataFrame, title: str, csv_name: str) -> str:
    """A self-contained HTML page showing ``table`` (for the Snakemake report, which shows
    an HTML result in place but offers a CSV only as a download).

    Numbers keep 6 significant digits; the page links the full-precision CSV, embedded as
    a ``data:`` URI so the link works inside the single-file report.
    """
    import base64
    import html

    csv = table.to_csv(index=False)
    link = "data:text/csv;base64," + base64.b64encode(csv.encode()).decode("ascii")
    body = table.to_html(index=False, float_format=lambda v: f"{v:.6g}", na_rep="NaN",
                         border=0, classes="claysed-table")
    return (
        "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
        f"<title>{html.escape(title)}</title>\n<style>{_PAGE_STYLE}</style>\n</head>\n<body>\n"
        f"<h1>{html.escape(title)}</h1>\n"
        f"<p>{len(table)} rows, {len(table.columns)} columns; 6 significant digits shown. "
        f"<a download=\"{html.escape(csv_name)}\" href=\"{link}\">Download {html.escape(csv_name)}</a> "
        "(full precision).</p>\n"
        f"{body}\n</body>\n</html>\n"
    )


def write_table_page(table: pd.DataFrame, path, title: str, csv_name: str) -> None:
    """:func:`table_page` written atomically to ``path``."""
    write_text_atomic(path, table_page(table, title, csv_name))


def write_tables(outdir, aggregates: pd.DataFrame, timeseries: pd.DataFrame,
                 parameters: dict | None = None) -> dict[str, Path]:
    """Write ``aggregates.csv``, ``timeseries.csv`` and the sidecar ``aggregates.json``.

    Each file is written to a temporary name and renamed, so a reader never sees half a
    table.  The sidecar holds ``units`` and ``long_name`` of every column of both tables
    and the analysis parameters.  Returns the paths written.
    """
    outdir = Path(outdir)
    paths = {
        "aggregates": outdir / AGGREGATES_FILE,
        "timeseries": outdir / TIMESERIES_FILE,
        "sidecar": outdir / SIDECAR_FILE,
    }
    write_text_atomic(paths["aggregates"], aggregates.to_csv(index=False))
    write_text_atomic(paths["timeseries"], timeseries.to_csv(index=False))
    sidecar = {
        "claysed_version": __version__,
        "parameters": parameters or {},
        "tables": {
            AGGREGATES_FILE: {c: column_attrs(c) for c in aggregates.columns},
            TIMESERIES_FILE: {c: column_attrs(c) for c in timeseries.columns},
        },
        "definitions": "docs/analysis.md",
    }
    write_text_atomic(paths["sidecar"], json.dumps(sidecar, indent=2) + "\n")
    return paths


def read_tables(outdir):
    """Read back ``(aggregates, timeseries)`` written by :func:`write_tables`."""
    outdir = Path(outdir)
    try:
        aggregates = pd.read_csv(outdir / AGGREGATES_FILE)
        timeseries = pd.read_csv(outdir / TIMESERIES_FILE)
    except (OSError, pd.errors.ParserError, pd.errors.EmptyDataError) as error:
        raise ConfigError(f"{outdir}: cannot read aggregate tables ({error})") from None
    return aggregates, timeseries
