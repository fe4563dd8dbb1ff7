"""Initial particle sets: sizes and "uniformly positioned" centres from a seed, or a CSV.

Sizes and positions depend only on ``seed``, the ``particles`` section and the box, never
on the chemistry, so runs that differ only in ionic strength or potential start from
identical positions (the paper's Figure 5 does this).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from claysed.engine.config import _RANGES, RunConfig
from claysed.errors import ConfigError


@dataclass(frozen=True)
class InitialState:
    """Centres ``x``, ``y`` (m, floor at y = 0), ``radius`` (m), ``surface_potential`` (V)."""

    x: np.ndarray
    y: np.ndarray
    radius: np.ndarray
    surface_potential: np.ndarray
    box_width: float
    box_height: float


def sample_diameters(config: RunConfig, rng: np.random.Generator) -> np.ndarray:
    """Diameters (m), a number distribution over [diameter_min, diameter_max]."""
    p = config.particles
    u = rng.random(p.num_particles)
    if p.diameter_distribution == "uniform":
        return p.diameter_min + u * (p.diameter_max - p.diameter_min)
    return p.diameter_min * (p.diameter_max / p.diameter_min) ** u  # loguniform


def box_size(config: RunConfig, radius: np.ndarray) -> tuple[float, float]:
    """Box (width, height) in m: given explicitly, or from the area fraction and aspect."""
    d = config.domain
    if d.box_width is not None:
        return float(d.box_width), float(d.box_height)
    solid_area = float(np.sum(np.pi * radius**2))
    area = solid_area / d.area_fraction
    width = math.sqrt(area / d.aspect_ratio)
    return width, width * d.aspect_ratio


def _lattice(config: RunConfig, radius: np.ndarray, width: float, height: float,
             rng: np.random.Generator, jitter: bool) -> tuple[np.ndarray, np.ndarray]:
    n = radius.size
    columns = max(1, round(math.sqrt(n * width / height)))
    rows = math.ceil(n / columns)
    dx, dy = width / columns, height / rows
    free_x = dx - 2 * radius.max() - config.particles.min_initial_gap
    free_y = dy - 2 * radius.max() - config.particles.min_initial_gap
    if free_x < 0 or free_y < 0:
        raise ConfigError(
            f"a lattice of {n} particles (cells {dx:.3g} m x {dy:.3g} m) cannot hold "
            f"particles.diameter_max = {2 * radius.max():.3g} m with particles.min_initial_gap = "
            f"{config.particles.min_initial_gap:.3g} m; lower domain.area_fraction or use placement: random"
        )
    sites = rng.permutation(rows * columns)[:n]
    sites.sort()
    col, row = sites % columns, sites // columns
    x = (col + 0.5) * dx
    y = (row + 0.5) * dy
    if jitter:
        # each particle moves within its cell so that no two can come closer than min_initial_gap
        x = x + (rng.random(n) - 0.5) * (dx - 2 * radius - config.particles.min_initial_gap)
        y = y + (rng.random(n) - 0.5) * (dy - 2 * radius - config.particles.min_initial_gap)
    return x, y


def _random(config: RunConfig, radius: np.ndarray, width: float, height: float,
            rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Random sequential addition, largest first, with a cell grid for the overlap test."""
    gap = config.particles.min_initial_gap
    periodic = config.domain.side_boundary == "periodic"
    order = np.argsort(-radius, kind="stable")
    cell = 2 * radius.max() + gap
    ncx, ncy = max(1, int(width // cell)), max(1, int(height // cell))
    grid: dict[tuple[int, int], list[int]] = {}
    x = np.empty_like(radius)
    y = np.empty_like(radius)
    for i in order:
        r = radius[i]
        for _attempt in range(10_000):
            xi = rng.uniform(0.0 if periodic else r, width if periodic else width - r)
            yi = rng.uniform(r, height - r)
            cx, cy = min(int(xi / width * ncx), ncx - 1), min(int(yi / height * ncy), ncy - 1)
            ok = True
            for ox in (-1, 0, 1):
                for oy in (-1, 0, 1):
                    for j in grid.get(((cx + ox) % ncx, cy + oy), ()):
                        ddx = xi - x[j]
                        if periodic:
                            ddx -= width * round(ddx / width)
                        if math.hypot(ddx, yi - y[j]) < r + radius[j] + gap:
                            ok = False
                            break
                    if not ok:
                        break
                if not ok:
                    break
            if ok:
                break
        else:
            raise ConfigError(
                "placement: random could not place all particles without overlap; "
                "lower domain.area_fraction or particles.min_initial_gap"
            )
        x[i], y[i] = xi, yi
        grid.setdefault((cx, cy), []).append(i)
    return x, y


def make_initial_state(config: RunConfig) -> InitialState:
    """Build the initial particle set of a run (deterministic in ``config.seed``)."""
    potential = config.physics.surface_potential
    if config.particles.initial_state_csv:
        return read_initial_csv(config)
    rng = np.random.default_rng(config.seed)
    diameters = sample_diameters(config, rng)
    radius = 0.5 * diameters
    width, height = box_size(config, radius)
    if 2 * radius.max() >= min(width, height):
        raise ConfigError(
            f"particles.diameter_max = {2 * radius.max():.3g} m does not fit a box of {width:.3g} m x {height:.3g} m"
        )
    if config.particles.placement == "random":
        x, y = _random(config, radius, width, height, rng)
    else:
        x, y = _lattice(config, radius, width, height, rng, config.particles.placement == "jittered_lattice")
    return InitialState(x, y, radius, np.full_like(radius, potential), width, height)


def read_initial_csv(config: RunConfig) -> InitialState:
    """Read ``x, y, diameter[, surface_potential]`` (m, m, m, V) from the configured CSV."""
    import pandas as pd

    path = config.particles.initial_state_csv
    try:
        table = pd.read_csv(path, comment="#")
    except Exception as error:  # pandas raises many types for malformed files
        raise ConfigError(f"particles.initial_state_csv {path!r} could not be read: {error}") from None
    missing = {"x", "y", "diameter"} - set(table.columns)
    if missing:
        raise ConfigError(f"particles.initial_state_csv {path!r} lacks column(s) {', '.join(sorted(missing))}")
    for column in table.columns:
        if not np.issubdtype(table[column].dtype, np.number) or not np.all(np.isfinite(table[column])):
            raise ConfigError(f"particles.initial_state_csv {path!r}: column {column!r} must hold finite numbers")
    radius = 0.5 * table["diameter"].to_numpy(float)
    if np.any(radius <= 0):
        raise ConfigError(f"particles.initial_state_csv {path!r}: every diameter must be positive")
    if "surface_potential" in table:
        potential = table["surface_potential"].to_numpy(float)
        low, high, _ = _RANGES["physics.surface_potential"]
        outside = np.flatnonzero((potential < low) | (potential > high))
        if outside.size:
            raise ConfigError(
                f"particles.initial_state_csv {path!r}: surface_potential of particle(s) {outside[:10].tolist()} "
                f"is outside the allowed range [{low:g}, {high:g}] V (as physics.surface_potential)"
            )
    else:
        potential = np.full_like(radius, config.physics.surface_potential)
    d = config.domain
    if d.box_width is None:
        raise ConfigError("particles.initial_state_csv needs domain.box_width and domain.box_height")
    return InitialState(table["x"].to_numpy(float), table["y"].to_numpy(float), radius, potential,
                        float(d.box_width), float(d.box_height))


def check_initial_state(state: InitialState, periodic: bool, deepest_gap: float = 0.0,
                        periodic_y: bool = False) -> None:
    """Refuse particles outside the box, overlapping each other, or closer than
    ``deepest_gap`` (m): the engine's run would stop at its first step on a pair that
    starts deeper in the Born wall than ``numerics.max_born_penetration`` allows (the
    message names the pair)."""
    x, y, r = state.x, state.y, state.radius
    low_x = 0.0 if periodic else 1.0
    outside = np.flatnonzero((y - r < 0) | (y + r > state.box_height) | (x < 0) | (x >= state.box_width)
                             | (x - low_x * r < 0) | (x + low_x * r > state.box_width))
    if outside.size:
        raise ConfigError(f"initial particles outside the box: ids {outside[:10].tolist()}")
    from scipy.spatial import cKDTree

    points = np.column_stack([np.mod(x, state.box_width) if periodic else x, y])
    if periodic_y:
        points[:, 1] = np.mod(y, state.box_height)
    periods = [state.box_width if periodic else np.inf, state.box_height if periodic_y else np.inf]
    tree = cKDTree(points, boxsize=periods if periodic or periodic_y else None)
    pairs = tree.query_pairs(2 * r.max() + max(deepest_gap, 0.0), output_type="ndarray")
    if pairs.size:
        i, j = pairs[:, 0], pairs[:, 1]
        dx = x[i] - x[j]
        if periodic:
            dx -= state.box_width * np.round(dx / state.box_width)
        dy = y[i] - y[j]
        if periodic_y:
            dy -= state.box_height * np.round(dy / state.box_height)
        gap = np.hypot(dx, dy) - r[i] - r[j]
        bad = gap < 0
        if np.any(bad):
            k = int(np.flatnonzero(bad)[0])
            raise ConfigError(
                f"initial particles {int(i[k])} and {int(j[k])} overlap (gap {gap[k]:.3g} m); "
                f"{int(bad.sum())} overlapping pair(s) in all"
            )
        close = gap < deepest_gap
        if np.any(close):
            k = int(np.flatnonzero(close)[0])
            raise ConfigError(
                f"particles.min_initial_gap: initial particles {int(i[k])} and {int(j[k])} start {gap[k]:.3g} m "
                f"apart, deeper in the Born wall than physics.born_gap - numerics.max_born_penetration = "
                f"{deepest_gap:.3g} m allows; raise particles.min_initial_gap to at least that "
                f"({int(close.sum())} such pair(s) in all)"
            )
