"""Pair hydrodynamics: the Honig, Roebersen & Wiersema (1971) lubrication factor.

One implementation for the engine (Numba) and the analysis (NumPy via ``np.vectorize`` or a
loop): ``honig_beta(gap, r1, r2)`` is ``@numba.njit(cache=True)`` on plain floats, SI units.

The relative diffusivity (and mobility) of two spheres along their line of centres is the
free-draining value divided by beta:

    D(h) = (D1 + D2) / beta(h),   beta = (6u^2 + 13u + 2) / (6u^2 + 4u),   u = h / a_h,

Honig, Roebersen & Wiersema, J. Colloid Interface Sci. 36, 97 (1971), Eq. 20: a fit to the
exact bispherical-coordinate result of Brenner (1961) for two equal spheres of radius a,
with u = h/a.  For unequal spheres we use the harmonic-mean radius a_h = 2 r1 r2/(r1 + r2)
(= a for equal spheres).  This choice makes the near field exact for any size ratio: at
h -> 0, beta -> a_h/(2h), so the approach force at relative speed V is
(zeta1 zeta2/(zeta1 + zeta2)) beta V = 6 pi mu (r1 r2/(r1 + r2))^2 V/h, the Reynolds
lubrication force between two spheres (Jeffrey & Onishi 1984, leading term).  Far away
beta -> 1 + 3 a_h/(2h) -> 1 (free draining).

Naming: PHYSICS.md writes u = h/(2 a_eff) with the reduced radius a_eff = r1 r2/(r1 + r2);
BROWNIAN.md writes u = h/a_eff.  Both mean u = h/a_h above: a_h = 2 a_eff.
"""

from __future__ import annotations

import numba

GAP_FLOOR = 1e-11  # m; the same floor as claysed.forces.kernels (beta diverges at h = 0)


@numba.njit(cache=True)
def honig_beta(gap, r1, r2):
    """Honig factor beta(h) >= 1 (dimensionless) of a sphere pair at surface gap ``gap``
    (m; clamped below at GAP_FLOOR), radii ``r1``, ``r2`` (m)."""
    h = max(gap, GAP_FLOOR)
    u = h * (r1 + r2) / (2.0 * r1 * r2)
    return (6.0 * u * u + 13.0 * u + 2.0) / (6.0 * u * u + 4.0 * u)
