"""External forces and the box: gravity minus buoyancy, hard frictionless walls.

Side walls (``domain.side_boundary: wall``), the top wall (``domain.top_boundary: wall``)
and, without bonding, the floor are constraints, not springs (a box periodic in y,
``domain.top_boundary: periodic``, has neither floor nor top wall): a mobile cluster that crossed
one is translated back until its outermost member touches it.  A wall held as a
constraint adds no stiffness to the step control, as a penalty spring would.
"""

from __future__ import annotations

import numba


@numba.njit(cache=True)
def external_forces(b, fx, fy):
    """Set fx, fy to gravity minus buoyancy."""
    weight = b.weight
    for i in range(weight.size):
        fx[i] = 0.0
        fy[i] = -weight[i]


@numba.njit(cache=True)
def singleton_walls(lo, hi, b, x, y, p, side, floor, top, factor):
    """:func:`enforce_walls` for particles lo..hi-1 while every cluster is one sphere."""
    radius, mobile, box_w, box_h = b.radius, b.mobile, p.box_w, p.box_h
    for i in range(lo, hi):
        if mobile[i]:
            if side:
                x[i] += factor * (max(radius[i] - x[i], 0.0) - max(x[i] + radius[i] - box_w, 0.0))
            if floor or top:
                low = max(radius[i] - y[i], 0.0) if floor else 0.0
                high = max(y[i] + radius[i] - box_h, 0.0) if top else 0.0
                y[i] += factor * (low - high)


@numba.njit(cache=True)
def enforce_walls(b, x, y, p, push, singletons, factor=1.0):
    """Translate every mobile cluster (members at x, y) that crossed a wall back onto it
    (``factor`` 1) or mirror it about the wall (``factor`` 2: the reflecting boundary of
    Brownian motion).  ``push`` (float64[4 n]) is work space: per cluster the largest
    overlap with the left, right, floor and top wall."""
    side, top, floor = not p.periodic, p.top_wall, not (p.bonding or p.periodic_y)
    if not (side or top or floor):
        return
    if singletons:
        singleton_walls(0, x.size, b, x, y, p, side, floor, top, factor)
        return
    n, label, radius, mobile = x.size, b.label, b.radius, b.mobile
    for i in range(4 * n):
        push[i] = 0.0
    for i in range(n):
        c = label[i]
        if side:
            push[4 * c] = max(push[4 * c], radius[i] - x[i])
            push[4 * c + 1] = max(push[4 * c + 1], x[i] + radius[i] - p.box_w)
        if floor:
            push[4 * c + 2] = max(push[4 * c + 2], radius[i] - y[i])
        if top:
            push[4 * c + 3] = max(push[4 * c + 3], y[i] + radius[i] - p.box_h)
    for i in range(n):
        c = label[i]
        if mobile[c]:
            x[i] += factor * (push[4 * c] - push[4 * c + 1])
            y[i] += factor * (push[4 * c + 2] - push[4 * c + 3])
