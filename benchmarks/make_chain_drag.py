"""Make tests/reference/chain_drag.csv: the Stokes drag of rigid straight chains of N equal
touching spheres, end-on and broadside, by the rigid multiblob method. Independent of claysed:
plain numpy/scipy/mpmath, nothing imported from claysed.

Method (Usabiaga, Kallemov, Delmotte, Bhalla, Griffith & Donev 2016, "Hydrodynamics of
suspensions of passive and active rigid particles: a rigid multiblob approach", Commun. Appl.
Math. Comput. Sci. 11, 217, Sections 2-3): each sphere is a shell of K blobs at the vertices of
a subdivided icosahedron (K = 12, 42, 162, 642, 2562), blob radius half the smallest blob
spacing; blob-blob mobility is the Rotne-Prager-Yamakawa tensor with the overlapping-blob
regularisation (Rotne & Prager 1969, Eq. 2.2 of Usabiaga et al.); the whole chain is one rigid
body, so for a translation U the blob forces solve M lambda = U on every blob (dense Cholesky)
and the drag is the sum of lambda. Calibration (as in the paper): at each K the shell radius is
set so that one shell alone has hydrodynamic radius a exactly; the chain's spheres are then
centred 2a apart. Viscosity 1, a = 1: the drag per sphere is printed over 6 pi mu a.

Validation (printed; values of the run of 2026-12-21):
1. One sphere: the uncalibrated hydrodynamic radius over the shell radius is 1.262, 1.122,
   1.053, 1.024, 1.011 at K = 12 ... 2562, i.e. -> 1 like the blob spacing (first order);
   the calibration removes that offset.
2. Calibrated touching doublet end-on against Stimson & Jeffery (1926) (their series summed
   with mpmath at alpha = 0.005, a gap of 2.5e-5 a, as in tests/test_cluster_hydrodynamics.py:
   0.645143): error -0.22 % (K = 12), +0.076 % (42), +0.045 % (162), +0.018 % (642),
   +0.007 % (2562). Separated doublet (alpha = 1, centres 2 a cosh 1 apart, 0.702452):
   -0.13 %, +0.035 %, +0.023 %, +0.009 %, +0.004 %. Both converge to Stimson-Jeffery, from
   K = 42 on more than a factor 50 below the Rotne-Prager error at contact (4.6 %), so the
   method is used for the chains. (The touching doublet broadside: 0.72451 at K = 642,
   0.72460 at K = 2562.)
3. Chains N = 2..8 at K = 642 (15 408 unknowns at N = 8); the estimated error of each value
   is |value(K=642) - value(K=162)| (from K = 162 on the change falls by about 2.5 per level, so the
   remaining error is about the last change / 1.5), which
   bounds the doublet's true error at K = 642 (end-on 0.018 % against 0.027 % estimated;
   broadside, K = 2562 moves it by 0.012 % against 0.035 % estimated), plus the spread of
   the two broadside directions (the icosahedral shell is not exactly isotropic; 0.0003 %).
   Every estimated error is below 0.04 % (0.027-0.035 %). The blob radius is a free choice:
   0.4 or 0.6 of the spacing instead of 0.5 moves the K = 642 doublet and N = 4 chain by at
   most 0.007 % (checked by hand on 2026-12-21, not rerun here).

Rerun from the repository root (about 5 min on one core; 2.3 GB of memory),
then commit the CSV and the printed output (benchmarks/results_chain_drag_2026-12-21.txt):

    OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/make_chain_drag.py

Columns of the CSV: num_spheres, orientation (end_on: along the chain's axis; broadside:
perpendicular to it), drag_per_sphere (drag / (N 6 pi mu a)), error (estimated absolute error
of drag_per_sphere), blobs_per_sphere (K used).
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import numpy as np
import scipy.linalg
from scipy.spatial import cKDTree

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from stimson_jeffery import stimson_jeffery  # noqa: E402  (the series, shared with the tests)

OUT = Path(__file__).resolve().parents[1] / "tests" / "reference" / "chain_drag.csv"
LEVELS = (0, 1, 2, 3)  # icosahedron subdivisions: K = 12, 42, 162, 642 blobs per sphere
CHAIN_LEVELS = (2, 3)  # the chains at K = 162 (error estimate) and 642 (stored)
EXTRA_LEVEL = 4  # K = 2562, single sphere and doublets only
NUM_SPHERES = range(2, 9)


def icosphere(level):
    """Unit vectors of the vertices of an icosahedron subdivided ``level`` times
    (10 4^level + 2 of them)."""
    t = (1 + 5**0.5) / 2
    verts = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t), (0, -1, -t), (0, 1, -t),
             (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    faces = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4), (11, 10, 2),
             (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9), (4, 9, 5), (2, 4, 11),
             (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    verts = [np.array(v, float) / np.linalg.norm(v) for v in verts]
    for _ in range(level):
        middle, finer = {}, []

        def mid(i, j):
            key = (min(i, j), max(i, j))
            if key not in middle:
                m = verts[i] + verts[j]
                verts.append(m / np.linalg.norm(m))
                middle[key] = len(verts) - 1
            return middle[key]

        for a, b, c in faces:
            ab, bc, ca = mid(a, b), mid(b, c), mid(c, a)
            finer += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        faces = finer
    return np.array(verts)


def rpy_matrix(x, blob, rows=256):
    """Dense 3n x 3n RPY mobility (viscosity 1) of n equal blobs of radius ``blob`` at x (n, 3),
    overlapping blobs regularised (Rotne & Prager 1969): for r >= 2b,
    (1 + 2b^2/3r^2) I + (1 - 2b^2/r^2) rr over 8 pi r; for r < 2b,
    ((1 - 9r/32b) I + (3r/32b) rr) over 6 pi b (the self term at r = 0)."""
    n = len(x)
    mob = np.empty((3 * n, 3 * n))
    for start in range(0, n, rows):
        d = x[start:start + rows, None, :] - x[None, :, :]
        r = np.sqrt((d * d).sum(-1))
        safe = np.where(r > 0, r, 1.0)
        e = d / safe[..., None]
        far = r >= 2 * blob
        iso = np.where(far, (1 + 2 * blob**2 / (3 * safe**2)) / (8 * np.pi * safe),
                       (1 - 9 * r / (32 * blob)) / (6 * np.pi * blob))
        rr = np.where(far, (1 - 2 * blob**2 / safe**2) / (8 * np.pi * safe), (3 * r / (32 * blob)) / (6 * np.pi * blob))
        block = rr[:, :, None, None] * e[:, :, :, None] * e[:, :, None, :]
        block += iso[:, :, None, None] * np.eye(3)
        mob[3 * start:3 * (start + len(d))] = block.transpose(0, 2, 1, 3).reshape(3 * len(d), 3 * n)
    return mob


def drag(centres, level, shell):
    """Drag over 6 pi (viscosity 1) of the rigid body of shells of radius ``shell`` about
    ``centres`` (m, 3), translating along x, y and z: an array of three."""
    unit = icosphere(level)
    spacing = cKDTree(unit).query(unit, 2)[0][:, 1].min() * shell
    x = np.concatenate([c + shell * unit for c in centres])
    mob = rpy_matrix(x, 0.5 * spacing)  # symmetric: its transpose is the Fortran-order view LAPACK factors in place
    factor = scipy.linalg.cho_factor(mob.T, overwrite_a=True, check_finite=False)
    rhs = np.zeros((3 * len(x), 3))
    for k in range(3):
        rhs[k::3, k] = 1.0
    lam = scipy.linalg.cho_solve(factor, rhs, overwrite_b=True, check_finite=False)
    return np.array([lam[k::3, k].sum() for k in range(3)]) / (6 * np.pi)


def chain(n, spacing=2.0):
    """Centres of n spheres on the z axis, ``spacing`` apart."""
    z = spacing * (np.arange(n) - 0.5 * (n - 1))
    return np.column_stack([np.zeros(n), np.zeros(n), z])


def main():
    say = lambda *a: print(*a, flush=True)  # noqa: E731
    num_blobs = {lev: 10 * 4**lev + 2 for lev in LEVELS + (EXTRA_LEVEL,)}
    shells = {}
    say("1. one sphere: hydrodynamic radius / shell radius (the calibration)")
    for lev in LEVELS + (EXTRA_LEVEL,):
        r_h = drag(np.zeros((1, 3)), lev, 1.0)
        shells[lev] = 1.0 / r_h[2]
        say(f"   K = {num_blobs[lev]:5d}: {r_h[2]:.6f} (x {r_h[0]:.6f}, y {r_h[1]:.6f});"
            f" calibrated shell radius {shells[lev]:.6f} a")
    sj0, sj1 = stimson_jeffery(0.005), stimson_jeffery(1.0)
    say(f"2. doublets against Stimson-Jeffery: touching (alpha = 0.005) {sj0:.6f}, alpha = 1 {sj1:.6f}")
    say("   K      touching end-on (error)    alpha=1 end-on (error)    touching broadside x, y")
    for lev in LEVELS + (EXTRA_LEVEL,):
        touching = drag(chain(2), lev, shells[lev]) / 2
        apart = drag(chain(2, 2 * math.cosh(1.0)), lev, shells[lev]) / 2
        say(f"   {num_blobs[lev]:5d}  {touching[2]:.6f} ({touching[2] / sj0 - 1:+.4%})"
            f"   {apart[2]:.6f} ({apart[2] / sj1 - 1:+.4%})   {touching[0]:.6f}, {touching[1]:.6f}")
    say("3. chains of N touching spheres: drag per sphere / (6 pi mu a)")
    values = {}
    for n in NUM_SPHERES:
        for lev in CHAIN_LEVELS:
            start = time.time()
            values[n, lev] = drag(chain(n), lev, shells[lev]) / n
            v = values[n, lev]
            say(f"   N = {n}, K = {num_blobs[lev]:4d}: end-on {v[2]:.6f}, broadside {v[0]:.6f} / {v[1]:.6f}"
                f"  ({time.time() - start:.0f} s)")
    coarse, fine = CHAIN_LEVELS
    rows = []
    for n in NUM_SPHERES:
        lo, hi = values[n, coarse], values[n, fine]
        end_on, end_on_err = hi[2], abs(hi[2] - lo[2])
        broadside = 0.5 * (hi[0] + hi[1])
        broadside_err = abs(broadside - 0.5 * (lo[0] + lo[1])) + 0.5 * abs(hi[0] - hi[1])
        rows += [(n, "end_on", end_on, end_on_err), (n, "broadside", broadside, broadside_err)]
    with OUT.open("w") as out:
        out.write("# Made by benchmarks/make_chain_drag.py (rigid multiblob, Usabiaga et al. 2016 CAMCoS 11:217;"
                  " RPY blobs on icosahedral shells calibrated to the single-sphere drag; numpy/scipy only)\n")
        out.write("# drag per sphere over 6 pi mu a of a rigid straight chain of N touching equal spheres;"
                  f" error = |value(K={num_blobs[fine]}) - value(K={num_blobs[coarse]})| (+ broadside x/y spread)\n")
        out.write("# command: OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/make_chain_drag.py\n")
        out.write("num_spheres,orientation,drag_per_sphere,error,blobs_per_sphere\n")
        for n, orient, val, err in rows:
            out.write(f"{n},{orient},{val:.6f},{err:.1e},{num_blobs[fine]}\n")
    say(f"wrote {OUT}")
    for n, orient, val, err in rows:
        say(f"   {n} {orient:9s} {val:.6f} +- {err:.1e} ({err / val:.3%})")


if __name__ == "__main__":
    sys.exit(main())
