"""Pooled statistics of aggregate tables: binned density against size, fractal fit, maxima.

Shared by the comparison table and the Figure 6/7/max-density functions so that both use
the same bins and the same fitted trend.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

# Size bins for binned means: logarithmic, 8 per decade, from 10 nm to 1 mm (fixed, so
# that every run and every figure bins alike).
BIN_EDGES = np.logspace(-8, -3, 5 * 8 + 1)  # m


def valid_aggregates(aggregates: pd.DataFrame) -> pd.DataFrame:
    """Rows with a defined size and density (drops aggregates spanning the periodic box)."""
    if aggregates.empty:
        return aggregates
    ok = np.isfinite(aggregates["aggregate_size"]) & np.isfinite(aggregates["aggregate_density"])
    return aggregates[ok]


def binned_density(aggregates: pd.DataFrame, by: list[str] | tuple[str, ...] = (),
                   edges=BIN_EDGES) -> pd.DataFrame:
    """Mean, standard deviation and count of ``aggregate_density`` per log-size bin.

    Returns columns ``[*by, "bin", "size_low", "size_high", "aggregate_size"`` (geometric
    bin centre, m) ``, "aggregate_density"`` (mean, kg/m³) ``, "density_std", "count"]``.
    Bins without aggregates are absent.
    """
    by = list(by)
    cols = [*by, "bin", "size_low", "size_high", "aggregate_size", "aggregate_density",
            "density_std", "count"]
    df = valid_aggregates(aggregates)
    if df.empty:
        return pd.DataFrame(columns=cols)
    b = np.digitize(df["aggregate_size"].to_numpy(), edges) - 1
    df = df.assign(bin=b)
    keys = [*by, "bin"]
    g = df.groupby(keys, dropna=False)["aggregate_density"]
    out = pd.DataFrame({
        "aggregate_density": g.mean(),
        "density_std": g.std(ddof=1),
        "count": g.size(),
    }).reset_index()
    out["size_low"] = edges[out["bin"]]
    out["size_high"] = edges[out["bin"] + 1]
    out["aggregate_size"] = np.sqrt(out["size_low"] * out["size_high"])
    return out[cols]


def fit_fractal(size, density, water_density: float) -> dict[str, float]:
    """Least-squares power law ``ρ − ρ_w = a L^(D_f − 3)`` in log–log coordinates.

    Floc-density relation of Tambo & Watanabe (1979) and Kranenburg (1994) (docs/physics-notes.md §4).
    Needs at least three aggregates of at least two distinct sizes, all with ρ > ρ_w;
    otherwise returns NaNs.  Returns ``{"fractal_dimension", "prefactor", "num_points"}``
    with ``prefactor`` in kg/m³ per m^(D_f − 3).
    """
    L = np.asarray(size, float)
    d = np.asarray(density, float) - water_density
    ok = np.isfinite(L) & np.isfinite(d) & (L > 0) & (d > 0)
    L, d = L[ok], d[ok]
    nan = {"fractal_dimension": np.nan, "prefactor": np.nan, "num_points": int(L.size)}
    if L.size < 3 or np.unique(L).size < 2:
        return nan
    slope, intercept = np.polyfit(np.log(L), np.log(d), 1)
    return {"fractal_dimension": float(slope + 3.0), "prefactor": float(np.exp(intercept)),
            "num_points": int(L.size)}


def condition_summary(aggregates: pd.DataFrame, by=("ionic_strength", "surface_potential"),
                      size_range=(2e-6, 14e-6)) -> pd.DataFrame:
    """Per condition (pooled over seeds): the statistics the paper's text quotes.

    Columns: ``*by``, ``num_runs``, ``num_aggregates``, ``max_aggregate_density`` (kg/m³,
    densest single aggregate), ``size_at_max_binned_density`` (m, centre of the size bin
    with the highest mean density), ``fraction_size_2_14um`` (share of aggregates with
    2 µm <= size <= 14 µm; the bounds are ``size_range``).
    """
    by = list(by)
    df = valid_aggregates(aggregates)
    cols = [*by, "num_runs", "num_aggregates", "max_aggregate_density",
            "size_at_max_binned_density", "fraction_size_2_14um"]
    if df.empty:
        return pd.DataFrame(columns=cols)
    rows = []
    binned = binned_density(df, by)
    for key, group in df.groupby(by, dropna=False):
        key = key if isinstance(key, tuple) else (key,)
        sel = np.ones(len(binned), bool)
        for k, v in zip(by, key):
            sel &= (binned[k] == v).to_numpy() if not pd.isna(v) else binned[k].isna().to_numpy()
        b = binned[sel]
        size = group["aggregate_size"]
        rows.append({
            **dict(zip(by, key)),
            "num_runs": int(group["run"].nunique()) if "run" in group else 1,
            "num_aggregates": int(len(group)),
            "max_aggregate_density": float(group["aggregate_density"].max()),
            "size_at_max_binned_density": float(
                b.loc[b["aggregate_density"].idxmax(), "aggregate_size"]) if len(b) else np.nan,
            "fraction_size_2_14um": float(((size >= size_range[0]) & (size <= size_range[1])).mean()),
        })
    return pd.DataFrame(rows, columns=cols)
