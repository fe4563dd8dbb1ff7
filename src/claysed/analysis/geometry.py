"""The minimal circle enclosing a set of discs (the paper's "fitted sphere").

Problem: minimise ``f(c) = max_i (|c - p_i| + r_i)`` over centres ``c``.  ``f`` is convex
and its minimiser is unique (the smallest enclosing ball of balls is unique; Fischer &
Gärtner 2004, *J. Comput. Syst. Sci.* 68:457), and it is fixed by a *basis* of at most
three discs, each internally tangent to the circle.

Algorithm (exact, finite): keep a small working set ``S``; compute the exact minimal
circle of ``S`` by trying every candidate a basis of size 1, 2 or 3 can give (a disc
itself; the two-disc circle on the line of centres; the circles internally tangent to
three discs, from a quadratic) and taking the smallest that encloses all of ``S``; if a
disc outside ``S`` sticks out, add the worst one and shrink ``S`` to the tangent basis.
The radius rises strictly at every step (the old circle was the unique optimum of a
subset), there are finitely many bases, so the loop ends; when no disc sticks out, the
circle of ``S`` encloses everything and is no larger than the optimum, hence is it.
Comparisons use a relative tolerance of ``1e-12`` of the aggregate's extent.
"""

from __future__ import annotations

from itertools import combinations

import numpy as np

from claysed.errors import ConfigError

_REL_TOL = 1e-12


def _circle_one(p, r, i):
    return p[i, 0], p[i, 1], r[i]


def _circle_two(p, r, i, j):
    """Smallest circle enclosing discs i and j: R = (|p_i - p_j| + r_i + r_j)/2."""
    d = np.hypot(*(p[j] - p[i]))
    if d + r[j] <= r[i]:
        return _circle_one(p, r, i)
    if d + r[i] <= r[j]:
        return _circle_one(p, r, j)
    R = 0.5 * (d + r[i] + r[j])
    t = (R - r[i]) / d
    c = p[i] + t * (p[j] - p[i])
    return c[0], c[1], R


def _circles_three(p, r, i, j, k):
    """Circles internally tangent to discs i, j, k: |c - p_m| = R - r_m, R >= r_m.

    Subtracting the equation of disc i from those of j and k gives c linear in R,
    ``c = u + v R``; the equation of disc i then is a quadratic in R.
    """
    p0 = p[i]
    q1, q2 = p[j] - p0, p[k] - p0
    A = 2.0 * np.array([q1, q2])
    det = A[0, 0] * A[1, 1] - A[0, 1] * A[1, 0]
    scale = max(np.dot(q1, q1), np.dot(q2, q2))
    if abs(det) <= 1e-14 * scale:
        return []  # collinear centres: the basis has at most two discs
    ri, rj, rk = r[i], r[j], r[k]
    b0 = np.array([np.dot(q1, q1) - rj**2 + ri**2, np.dot(q2, q2) - rk**2 + ri**2])
    b1 = 2.0 * np.array([rj - ri, rk - ri])
    # with c measured from p0: A c = b0 + b1 R  (|c-q|^2 = (R-r)^2 minus |c|^2 = (R-ri)^2)
    Ainv = np.array([[A[1, 1], -A[0, 1]], [-A[1, 0], A[0, 0]]]) / det
    u = Ainv @ b0
    v = Ainv @ b1
    a = np.dot(v, v) - 1.0
    b = 2.0 * (np.dot(u, v) + ri)
    cc = np.dot(u, u) - ri**2
    roots = []
    if abs(a) < 1e-14:
        if b != 0:
            roots = [-cc / b]
    else:
        disc = b * b - 4.0 * a * cc
        if disc >= 0:
            s = np.sqrt(disc)
            roots = [(-b - s) / (2 * a), (-b + s) / (2 * a)]
    out = []
    rmax = max(ri, rj, rk)
    for R in roots:
        if R >= rmax * (1 - _REL_TOL):
            c = p0 + u + v * R
            out.append((c[0], c[1], R))
    return out


def _encloses(p, r, idx, circle, tol):
    cx, cy, R = circle
    q = p[idx]
    return np.all(np.hypot(q[:, 0] - cx, q[:, 1] - cy) + r[idx] <= R + tol)


def _exact_small(p, r, S, tol):
    """Exact minimal circle of the few discs in S, and its tangent basis."""
    S = list(S)
    best = None
    cands = [_circle_one(p, r, i) for i in S]
    cands += [_circle_two(p, r, i, j) for i, j in combinations(S, 2)]
    for i, j, k in combinations(S, 3):
        cands += _circles_three(p, r, i, j, k)
    idx = np.array(S)
    for c in cands:
        if (best is None or c[2] < best[2]) and _encloses(p, r, idx, c, tol):
            best = c
    if best is None:  # cannot happen for exact arithmetic; guard against round-off
        raise RuntimeError("enclosing_circle: no candidate encloses the working set")
    cx, cy, R = best
    slack = R - (np.hypot(p[idx, 0] - cx, p[idx, 1] - cy) + r[idx])
    basis = [i for i, s in zip(S, slack) if s <= 1e3 * tol]
    return best, basis


def _one_or_two(x, y, r):
    """Minimal circle of one disc, or of two: the larger disc if it holds the other, else
    ``R = (d + r1 + r2)/2`` centred on the line of centres, ``R - r1`` from the first."""
    if x.size == 1:
        return float(x[0]), float(y[0]), float(r[0])
    dx, dy = float(x[1] - x[0]), float(y[1] - y[0])
    d = float(np.hypot(dx, dy))
    big, small = (0, 1) if r[0] >= r[1] else (1, 0)
    if d + r[small] <= r[big]:
        return float(x[big]), float(y[big]), float(r[big])
    R = 0.5 * (d + float(r[0]) + float(r[1]))
    t = (R - float(r[0])) / d
    return float(x[0]) + t * dx, float(y[0]) + t * dy, R


def enclosing_circle(x, y, radius):
    """Minimal circle enclosing the discs ``(x_i, y_i, radius_i)`` (discs, not centres).

    Parameters
    ----------
    x, y : array (N,)
        Disc centres [m], already unwrapped if the aggregate crosses a periodic seam
        (see :func:`claysed.analysis.clusters.unwrap_aggregate`).
    radius : array (N,)
        Disc radii [m].

    Returns
    -------
    (xc, yc, R) : tuple of float
        Centre [m] and radius [m].  ``R`` is recomputed as ``max_i(|c - p_i| + r_i)`` at the
        returned centre, so the circle always encloses every disc.
    """
    x = np.asarray(x, dtype=float).ravel()
    y = np.asarray(y, dtype=float).ravel()
    r = np.asarray(radius, dtype=float).ravel()
    if x.size == 0 or not (x.size == y.size == r.size):
        raise ConfigError("enclosing_circle needs equal-length, non-empty x, y, radius")
    if np.any(r < 0):
        raise ConfigError("enclosing_circle: radii must be non-negative")
    if x.size <= 2:  # one or two discs: the closed forms (half the aggregates are doublets)
        return _one_or_two(x, y, r)
    # centre and scale for conditioning
    x0, y0 = float(np.mean(x)), float(np.mean(y))
    ext = float(np.max(np.hypot(x - x0, y - y0) + r))
    if ext == 0:
        return x0, y0, 0.0
    p = np.column_stack([(x - x0) / ext, (y - y0) / ext])
    rs = r / ext
    tol = _REL_TOL * 4.0
    n = x.size
    # start from the disc reaching farthest from the mean
    first = int(np.argmax(np.hypot(p[:, 0], p[:, 1]) + rs))
    S = [first]
    circle = _circle_one(p, rs, first)
    for _ in range(10 * n + 100):
        cx, cy, R = circle
        reach = np.hypot(p[:, 0] - cx, p[:, 1] - cy) + rs
        worst = int(np.argmax(reach))
        if reach[worst] <= R + tol:
            break
        S = sorted(set(S) | {worst})
        circle, S = _exact_small(p, rs, S, tol)
        if worst not in S:
            S = sorted(set(S) | {worst})
    else:  # pragma: no cover - the loop provably ends; this guards against round-off
        raise RuntimeError("enclosing_circle did not converge")
    cx, cy, _ = circle
    R = float(np.max(np.hypot(p[:, 0] - cx, p[:, 1] - cy) + rs))
    return x0 + cx * ext, y0 + cy * ext, R * ext
