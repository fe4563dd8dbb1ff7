"""The run's pair law: :func:`claysed.forces.kernels.pair_force` (and ``pair_energy``)
with the constants of a :class:`~claysed.engine.state.Params`.  Every engine module calls
the laws through here, so a new law touches only :mod:`claysed.forces.kernels` and its
model code."""

from __future__ import annotations

import numba

from claysed.forces.kernels import pair_energy, pair_force


@numba.njit(cache=True, inline="always")
def net_pair_force(gap, r1, r2, psi1, psi2, p):
    """Net pair force (N, > 0 repulsive) at surface gap ``gap`` (m) of spheres of radii
    r1, r2 (m) and surface potentials psi1, psi2 (V)."""
    return pair_force(gap, r1, r2, psi1, psi2, p.kappa, p.eps_dl, p.vt, p.hamaker, p.born_gap, p.born_k,
                      p.dl_model, p.vdw_model)


@numba.njit(cache=True)
def net_pair_energy(gap, r1, r2, psi1, psi2, p):
    """Net pair energy (J) at surface gap ``gap``, zero at infinite separation."""
    return pair_energy(gap, r1, r2, psi1, psi2, p.kappa, p.eps_dl, p.vt, p.hamaker, p.born_gap, p.born_k,
                       p.dl_model, p.vdw_model)
