"""Fractal dimension of aggregates: radius of gyration against cluster mass.

For diffusion-limited cluster-cluster aggregation the clusters of one late frame obey
N ∝ R_g^D_f (../shared/BROWNIAN.md section 3; off-lattice 2-D: D_f = 1.42 ± 0.03, Jullien,
Kolb & Botet 1984; ≈ 1.45, Meakin 1983).  The functions here take unwrapped positions (a
cluster that straddles a periodic seam in one piece, as the engine keeps it and as
``x + image_x * box_width``, ``y + image_y * box_height`` of a trajectory restore it) and
cluster labels, so they work on any trajectory that records both.

The fit regresses log R_g on log N by ordinary least squares: N is exact and the scatter
is in R_g (clusters of one size differ in shape), so this is the regression whose
standard error is honest.  D_f is the inverse of that slope, its standard error
SE(slope) / slope² (first order).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np


class FractalFit(NamedTuple):
    """The fit of log R_g = log R_g0 + (1 / D_f) log N over clusters of ``min_size`` to
    ``max_size`` members."""

    dimension: float  # 1, D_f
    standard_error: float  # 1, of D_f
    num_clusters: int  # clusters in the fit range
    min_size: int  # members, smallest cluster fitted
    max_size: int  # members, largest cluster fitted
    prefactor: float  # m, R_g0: R_g = R_g0 N^(1 / D_f)


def cluster_gyration(x, y, radius, labels):
    """Per cluster, ``(labels, sizes, radii_of_gyration)``.

    Parameters
    ----------
    x, y : (N,) array
        Unwrapped centre positions [m] (each cluster contiguous).
    radius : (N,) array
        Particle radii [m]; members are weighted by their disc area πr².
    labels : (N,) int array
        Cluster label of each particle.

    Returns
    -------
    labels : (C,) int array, sizes : (C,) int array (members), radii_of_gyration : (C,) array [m]
        R_g² = Σ m_i |r_i - r_cm|² / Σ m_i of the member centres, mass m_i ∝ r_i².
    """
    x, y, radius = (np.asarray(a, dtype=float) for a in (x, y, radius))
    unique, inverse, sizes = np.unique(np.asarray(labels), return_inverse=True, return_counts=True)
    mass = radius**2
    total = np.bincount(inverse, mass)
    cx = np.bincount(inverse, mass * x) / total
    cy = np.bincount(inverse, mass * y) / total
    second = np.bincount(inverse, mass * ((x - cx[inverse]) ** 2 + (y - cy[inverse]) ** 2)) / total
    return unique, sizes, np.sqrt(second)


def fractal_dimension(sizes, radii_of_gyration, min_size: int = 20, max_size: int | None = None) -> FractalFit:
    """D_f from N ∝ R_g^D_f over the clusters of ``min_size`` to ``max_size`` members
    (all larger ones if None).  Needs at least four clusters of two distinct sizes in
    the range (the standard error has N - 2 degrees of freedom); raises ValueError
    otherwise."""
    sizes = np.asarray(sizes)
    rg = np.asarray(radii_of_gyration, dtype=float)
    keep = (sizes >= min_size) & (sizes <= (max_size if max_size is not None else sizes.max()))
    if keep.sum() < 4 or np.unique(sizes[keep]).size < 2:
        raise ValueError(f"fractal_dimension needs at least 4 clusters of 2 distinct sizes in "
                         f"[{min_size}, {max_size}] members; got {int(keep.sum())}")
    log_n, log_rg = np.log(sizes[keep].astype(float)), np.log(rg[keep])
    (slope, intercept), cov = np.polyfit(log_n, log_rg, 1, cov=True)  # residual-scaled covariance
    slope_error = float(np.sqrt(cov[0, 0]))
    return FractalFit(float(1.0 / slope), float(slope_error / slope**2), int(keep.sum()),
                      int(sizes[keep].min()), int(sizes[keep].max()), float(np.exp(intercept)))


def trajectory_clusters(ds, frame: int = -1):
    """``cluster_gyration`` of one frame of a claysed trajectory (engine clusters,
    ``aggregate_id``), unwrapped with ``image_x`` and, when present, ``image_y``."""
    x = ds["x"].isel(time=frame).to_numpy().astype(float)
    y = ds["y"].isel(time=frame).to_numpy().astype(float)
    if "image_x" in ds:
        x = x + ds["image_x"].isel(time=frame).to_numpy() * float(ds.attrs["box_width"])
    if "image_y" in ds:
        y = y + ds["image_y"].isel(time=frame).to_numpy() * float(ds.attrs["box_height"])
    return cluster_gyration(x, y, ds["radius"].to_numpy(), ds["aggregate_id"].isel(time=frame).to_numpy())
