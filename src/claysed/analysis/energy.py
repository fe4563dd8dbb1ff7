"""Pair energies of a run's force laws, and the well-depth aggregate rule.

Two particles belong together under the **well rule** (``aggregate_source: energy``) when
their pair energy at their current gap is below ``-n kT`` (``n = well_depth_kT``, config
``analysis.well_depth_kT``; docs/analysis.md says why the default is 10).  An aggregate is
a connected component of such pairs, as for the gap rule.

The energy is that of the force the run itself used: the double-layer, van der Waals and
Born laws named by the trajectory's ``physics.*`` attributes, with its Hamaker constant,
Born wall, temperature, permittivity, double-layer prefactor scale and Debye length, and
the engine's cut-off: the engine drops a pair's force at gaps beyond
``numerics.interaction_cutoff``, so the energy of its force is

    U(d) = ∫_d^cutoff F(s) ds = U_law(d) − U_law(cutoff),   U = 0 beyond the cut-off,

with ``U_law`` the closed-form energies of :mod:`claysed.forces` (zero at infinity).  Eq. 2
as printed (``van_der_waals_model: paper_eq2``) is a force law with no closed-form energy;
its part of U is the integral of its force, by composite Gauss–Legendre quadrature in
log-gap (:func:`_integrated_paper_eq2`; tests check every model's U against ``−∫F`` by
adaptive quadrature).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from claysed import constants, electrolyte, forces
from claysed.analysis.clusters import components, pair_gaps
from claysed.errors import ConfigError

#: Default well depth of the rule, in kT (docs/analysis.md, "Well rule": a well of n kT
#: holds a Brownian pair for ~exp(n) relaxation times; 10 kT outlasts the 7 s run).
DEFAULT_WELL_DEPTH_KT = 10.0

# Gauss-Legendre nodes per log-gap panel and panels per e-fold of the paper_eq2 integral
_GL_NODES, _GL_WEIGHTS = np.polynomial.legendre.leggauss(8)
_PANELS_PER_EFOLD = 2


@dataclass(frozen=True)
class PairPhysics:
    """The force laws and constants of one run, as the engine used them (SI)."""

    double_layer_model: str = "hhf"
    van_der_waals_model: str = "hamaker"
    hamaker_constant: float = 3.1e-20
    born_gap: float = forces.BORN_GAP
    born_stiffness: float = forces.BORN_STIFFNESS
    temperature: float = constants.TEMPERATURE
    relative_permittivity: float = constants.WATER_RELATIVE_PERMITTIVITY
    double_layer_prefactor_scale: float = 1.0
    debye_length: float = 9.6e-9
    interaction_cutoff: float = 1e-6

    def __post_init__(self):
        forces.model_code("double_layer", self.double_layer_model)
        forces.model_code("van_der_waals", self.van_der_waals_model)
        for name in ("temperature", "relative_permittivity", "debye_length",
                     "interaction_cutoff", "born_gap"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value > 0):
                raise ConfigError(f"{name} must be a positive number; got {value!r}")

    @property
    def kT(self) -> float:
        """Thermal energy k_B T [J]."""
        return constants.BOLTZMANN * self.temperature

    @classmethod
    def from_attrs(cls, attrs) -> "PairPhysics":
        """From a trajectory's global attributes (``physics.*``, ``numerics.interaction_cutoff``,
        ``debye_length``); a missing one is a ConfigError naming it."""
        def get(name):
            if name not in attrs:
                raise ConfigError(
                    f"the well rule needs the trajectory attribute {name!r} (the run's force "
                    "laws); this file has none")
            value = attrs[name]
            return value.item() if hasattr(value, "item") else value

        physics = {k: get(f"physics.{k}") for k in (
            "double_layer_model", "van_der_waals_model", "hamaker_constant", "born_gap",
            "born_stiffness", "temperature", "relative_permittivity",
            "double_layer_prefactor_scale")}
        if "debye_length" in attrs:
            debye = float(get("debye_length"))
        else:
            debye = float(electrolyte.debye_length(float(get("physics.ionic_strength")),
                                                   physics["temperature"],
                                                   physics["relative_permittivity"]))
        return cls(**{k: (str(v) if k.endswith("_model") else float(v))
                      for k, v in physics.items()},
                   debye_length=debye,
                   interaction_cutoff=float(get("numerics.interaction_cutoff")))


def _law_energy(gap, r1, r2, psi1, psi2, p: PairPhysics):
    """Closed-form double-layer + Born (+ van der Waals unless paper_eq2) energy [J]."""
    # the engine scales epsilon of the double-layer prefactor only (kappa is unscaled):
    # the energy, linear in that epsilon, scales alike
    u = forces.double_layer_energy(gap, r1, r2, psi1, psi2, p.debye_length,
                                   p.double_layer_model, p.temperature,
                                   p.relative_permittivity * p.double_layer_prefactor_scale)
    u = np.asarray(u) + forces.born_energy(gap, p.born_gap, p.born_stiffness)
    if p.van_der_waals_model != "paper_eq2":
        u = u + forces.van_der_waals_energy(gap, r1, r2, p.hamaker_constant,
                                            p.van_der_waals_model)
    return u


def _integrated_paper_eq2(gap, r1, r2, hamaker, upper):
    """∫_gap^upper F(s) ds [J] of Eq. 2 as printed, for arrays of pairs (gap < upper).

    In t = ln s the integrand s F(s) is smooth; composite 8-point Gauss–Legendre with two
    panels per e-fold of the range (tests: within 1e-7 of adaptive quadrature).
    """
    gap = np.maximum(np.asarray(gap, float), 1e-11)  # the kernels' GAP_FLOOR
    r1, r2 = np.broadcast_to(r1, gap.shape), np.broadcast_to(r2, gap.shape)
    t0, t1 = np.log(gap), np.log(upper)
    out = np.zeros(gap.shape)
    span = np.maximum(t1 - t0, 0.0)
    panels = max(int(np.ceil(_PANELS_PER_EFOLD * float(span.max(initial=0.0)))), 1)
    width = span / panels
    for k in range(panels):
        lo = t0 + k * width
        t = lo[:, None] + 0.5 * width[:, None] * (_GL_NODES[None, :] + 1.0)
        s = np.exp(t)
        f = forces.van_der_waals_force(s, r1[:, None], r2[:, None], hamaker, "paper_eq2")
        out += 0.5 * width * np.sum(_GL_WEIGHTS[None, :] * f * s, axis=1)
    return out


def pair_energy(gap, radius1, radius2, potential1, potential2, physics: PairPhysics):
    """Energy [J] of the run's pair force at surface gap ``gap`` [m] (broadcast arrays).

    ``U(d) = ∫_d^cutoff F(s) ds``: the closed-form energies shifted to vanish at the
    engine's cut-off (0 at and beyond it), plus the integrated force of Eq. 2 as printed
    when that is the van der Waals law.  Negative = bound.
    """
    gap, r1, r2, psi1, psi2 = np.broadcast_arrays(
        *(np.asarray(v, float) for v in (gap, radius1, radius2, potential1, potential2)))
    cutoff = physics.interaction_cutoff
    inside = gap < cutoff
    u = np.zeros(gap.shape)
    if not np.any(inside):
        return u
    g, a, b, p, q = (v[inside] for v in (gap, r1, r2, psi1, psi2))
    value = _law_energy(np.maximum(g, 0.0), a, b, p, q, physics) - _law_energy(
        np.full_like(g, cutoff), a, b, p, q, physics)
    if physics.van_der_waals_model == "paper_eq2":
        value = value + _integrated_paper_eq2(g, a, b, physics.hamaker_constant, cutoff)
    u[inside] = value
    return u


def pair_energies(x, y, radius, potential, box_width: float, periodic_x: bool,
                  physics: PairPhysics):
    """Every pair within the cut-off: ``(pairs (M, 2), gaps [m], energies [kT])``."""
    pairs, gaps = pair_gaps(x, y, radius, box_width, periodic_x, physics.interaction_cutoff)
    radius = np.asarray(radius, float)
    potential = np.asarray(potential, float)
    if potential.ndim == 0:
        potential = np.full(radius.shape, float(potential))
    if potential.shape != radius.shape:
        raise ConfigError(f"surface_potential has shape {potential.shape} for {radius.size} particles")
    i, j = pairs[:, 0], pairs[:, 1]
    energy = pair_energy(gaps, radius[i], radius[j], potential[i], potential[j], physics)
    return pairs, gaps, energy / physics.kT


def check_well_depth(well_depth_kT: float) -> float:
    if not (np.isfinite(well_depth_kT) and well_depth_kT > 0):
        raise ConfigError(f"well_depth_kT must be a positive number of kT; got {well_depth_kT!r}")
    return float(well_depth_kT)


def well_bonds(x, y, radius, potential, box_width: float, periodic_x: bool,
               physics: PairPhysics, well_depth_kT: float = DEFAULT_WELL_DEPTH_KT):
    """``(labels, bonds)`` under the well rule: the bound pairs (U < −n kT, (M, 2)) and the
    labels of their connected components (see :func:`well_labels`)."""
    n = check_well_depth(well_depth_kT)
    pairs, _, energy = pair_energies(x, y, radius, potential, box_width, periodic_x, physics)
    bonds = pairs[energy < -n]
    return components(np.asarray(radius).size, bonds), bonds


def well_labels(x, y, radius, potential, box_width: float, periodic_x: bool,
                physics: PairPhysics, well_depth_kT: float = DEFAULT_WELL_DEPTH_KT):
    """Aggregate labels under the well rule: components of the pairs with U < −n kT.

    Labels 0..K-1 numbered by each component's lowest particle index (singletons
    included), as :func:`claysed.analysis.clusters.find_aggregates` numbers them.
    """
    return well_bonds(x, y, radius, potential, box_width, periodic_x, physics, well_depth_kT)[0]
