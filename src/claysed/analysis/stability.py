"""The Fuchs stability ratio W and the critical coagulation concentration of the model.

Everything here uses the pair energy of a run's own force laws
(:func:`claysed.analysis.energy.pair_energy` with a :class:`~claysed.analysis.energy.PairPhysics`
built from a :class:`~claysed.engine.config.RunConfig` by :func:`pair_physics`): the same
kernels the engine calls, whichever double-layer and van der Waals model, Hamaker constant
and Born wall the config selects, shifted to zero at the engine's interaction cut-off.

**Stability ratio** (Fuchs 1934; steady diffusion flux in 3-D, n = 3, BROWNIAN.md §2)::

    W = r_c ∫_{r_c}^∞ β(h) exp(U(h)/kT) / r² dr,   r = a1 + a2 + h,

from the contact radius r_c = a1 + a2 + h_c, h_c the Born gap (where the Born wall begins;
the primary minimum lies 0.002-0.1 nm inside it, at a depth the integral does not see).
β is the Honig, Roebersen & Wiersema (1971) factor (:func:`claysed.hydrodynamics.honig_beta`)
or 1 (free draining).  The prefactor r_c, not a1 + a2, makes W = 1 exactly for U = 0 and
β = 1, so W measures the slowing by forces and hydrodynamics alone; the (a1 + a2) version is
smaller by the factor (a1 + a2)/r_c (0.99880 for 0.5/0.5 µm, 0.9772 for 0.5/0.025 µm radii).

**Quadrature.**  In t = ln h the integrand is β e^{U/kT} h / r².  The barrier
U_b = max U over h >= h_c is found on a log grid and refined; the integral is written as
e^{U_b/kT} times an integral of e^{(U - U_b)/kT} <= 1 (so barriers of 10⁴ kT do not
overflow: the result is log10 W), split at the barrier and at the cut-off (where U, zero
beyond it, has a kink).  Each part is a composite 8-point
Gauss-Legendre rule on panels in t, graded towards the barrier (panel width starting at a
fraction of the barrier's width in t and growing geometrically); the panel count is doubled
until log10 W changes by less than ``tolerance`` (1e-9 by default).  Beyond the cut-off U = 0
and the integral runs on to 10⁶ (a1 + a2), whose remainder 1/r is added in closed form
(β - 1 < 2e-6 there).  Checked against scipy.integrate.quad in r
(tests/reference/make_stability_reference.py).

**Critical coagulation concentration (CCC).**  The ionic strength at which the barrier
vanishes, U_b = 0 (with dU/dh = 0 at it when the maximum is interior): the classical DLVO
criterion (Verwey & Overbeek 1948), so that the model and the closed form are compared on
the same definition.  A definition by W is not used: with the Honig factor W stays above 1
even without a barrier (the hydrodynamic slowing), so "W = 1" would mix the two effects.
Found by Brent's method in ln I.

**Closed form** (:func:`ccc_closed_form`).  Two spheres in the Derjaguin approximation
with the linear superposition double layer U_R = 64π ε a (kT/ze)² γ² e^{-κh},
γ = tanh(zeψ/4kT), a = a1a2/(a1+a2), and unretarded van der Waals U_A = -A a/(6h):
U = 0 and dU/dh = 0 give κh = 1 and κ = 384 π ε (kT/ze)² γ² / (e A) (e = exp(1)); with
κ² = 2000 N_A (ze)² c / (ε kT),

    c_CCC = 73728 π² ε³ (kT)⁵ γ⁴ / (1000 e² N_A (ze)⁶ A²)   [mol/L],

independent of the sphere size: the Schulze-Hardy law c ∝ γ⁴/(z⁶ A²), → 1/z⁶ at high
potential.  For flat plates, U = (64 n kT γ²/κ) e^{-κD} - A/(12π D²) per area, the same two
conditions give κD = 2 and a CCC 16/e² = 2.17 times larger (the form Israelachvili 2011,
ch. 14, and Hunter 2001 give); the sphere form is the one the model should approach.
docs/physics.md says where the model agrees with it and why it differs (HHF does not
saturate at high potential, the exact Hamaker law and retardation weaken the attraction,
and the Born gap bounds the contact).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
import pandas as pd
from scipy import optimize

from claysed import constants, electrolyte
from claysed.analysis.energy import PairPhysics, pair_energy
from claysed.errors import ConfigError
from claysed.hydrodynamics import honig_beta

#: Berka & Rice (2004), Langmuir 20:6142: CCC of kaolinite KGa-2 (< 0.2 µm, pH 9.5) in NaCl.
BERKA_RICE_CCC = 0.085  # mol/L (± 0.005)

_GL_NODES, _GL_WEIGHTS = np.polynomial.legendre.leggauss(8)
_FAR_FACTOR = 1e6  # the integral runs to h = 1e6 (a1 + a2); the rest, 1/r, in closed form
_honig = np.vectorize(honig_beta, otypes=[float])


def pair_physics(config, ionic_strength: float | None = None) -> PairPhysics:
    """The force laws of a validated RunConfig as a PairPhysics, at its own ionic strength
    or at ``ionic_strength`` (mol/L)."""
    physics = dataclasses.asdict(config.physics)
    if ionic_strength is not None:
        physics["ionic_strength"] = ionic_strength
    return physics_of(physics, config.numerics.interaction_cutoff)


def physics_of(physics: dict, interaction_cutoff: float) -> PairPhysics:
    """A PairPhysics from the ``physics`` section of a validated run config (a mapping, as
    ``RunConfig.to_dict()`` gives it; Hamaker constant as a number) and the cut-off (m).
    Without ``ionic_strength`` the Debye length is that of 0.1 M (every function here that
    sweeps ionic strength sets its own)."""
    strength = physics.get("ionic_strength", 0.1)
    return PairPhysics(
        double_layer_model=physics["double_layer_model"], van_der_waals_model=physics["van_der_waals_model"],
        hamaker_constant=float(physics["hamaker_constant"]), born_gap=float(physics["born_gap"]),
        born_stiffness=float(physics["born_stiffness"]), temperature=float(physics["temperature"]),
        relative_permittivity=float(physics["relative_permittivity"]),
        double_layer_prefactor_scale=float(physics["double_layer_prefactor_scale"]),
        debye_length=float(electrolyte.debye_length(strength, physics["temperature"],
                                                    physics["relative_permittivity"])),
        interaction_cutoff=float(interaction_cutoff),
    )


def with_ionic_strength(physics: PairPhysics, ionic_strength: float) -> PairPhysics:
    """``physics`` with the Debye length of ``ionic_strength`` (mol/L, 1:1 salt)."""
    from dataclasses import replace

    debye = float(electrolyte.debye_length(ionic_strength, physics.temperature, physics.relative_permittivity))
    return replace(physics, debye_length=debye)


def _energy_kT(gap, r1, r2, psi1, psi2, physics):
    return pair_energy(gap, r1, r2, psi1, psi2, physics) / physics.kT


@dataclass(frozen=True)
class Barrier:
    """The maximum of U over gaps >= the Born gap: ``height`` [kT] at ``gap`` [m]
    (``gap`` = inf when U < 0 everywhere: the maximum is U = 0 at infinity), and the
    width [1] of the barrier in t = ln h (where e^{(U - U_b)/kT} has fallen by e)."""

    height: float
    gap: float
    width: float


def barrier(r1, r2, psi1, psi2, physics: PairPhysics, num: int = 600) -> Barrier:
    """Barrier of the pair energy over gaps from the Born gap to the cut-off (kT units)."""
    h_c, cut = physics.born_gap, physics.interaction_cutoff
    grid = np.geomspace(h_c, cut, num)
    u = _energy_kT(grid, r1, r2, psi1, psi2, physics)
    i = int(np.argmax(u))
    if u[i] <= 0.0 and i == num - 1:
        return Barrier(0.0, math.inf, math.inf)
    t_best, u_best = math.log(grid[i]), float(u[i])
    if 0 < i < num - 1:
        res = optimize.minimize_scalar(
            lambda t: -float(_energy_kT(math.exp(t), r1, r2, psi1, psi2, physics)),
            bounds=(math.log(grid[i - 1]), math.log(grid[i + 1])), method="bounded",
            options={"xatol": 1e-10})
        if -res.fun >= u_best:
            t_best, u_best = float(res.x), float(-res.fun)
    if u_best <= 0.0:  # attraction everywhere inside the cut-off: the maximum is at infinity
        return Barrier(0.0, math.inf, math.inf)
    return Barrier(u_best, math.exp(t_best), _width(t_best, r1, r2, psi1, psi2, physics, at_edge=i == 0))


def _width(t, r1, r2, psi1, psi2, physics, at_edge):
    """Width in ln h of exp((U - U_b)/kT) at the barrier: 1/sqrt(-U'') (interior) or
    1/|U'| (a maximum at the Born gap), derivatives in t by central differences."""
    step = 1e-4
    f = [float(_energy_kT(math.exp(t + k * step), r1, r2, psi1, psi2, physics)) for k in (-1, 0, 1)]
    if at_edge:
        slope = abs(f[2] - f[1]) / step
        return 1.0 / max(slope, 1e-12)
    curvature = -(f[0] - 2 * f[1] + f[2]) / step**2
    return 1.0 / math.sqrt(max(curvature, 1e-12))


def _graded_edges(t0, t1, first, panels):
    """``panels`` + 1 panel edges from t0 (the barrier) towards t1, widths growing
    geometrically from about ``first``; t1 may lie below t0."""
    span = abs(t1 - t0)
    if span == 0.0:
        return np.array([t0])
    first = min(first, span / panels)
    if first * panels >= span * (1 - 1e-12):
        widths = np.full(panels, span / panels)
    else:  # first * (q^panels - 1)/(q - 1) = span, solved in logs (q^panels overflows)
        def excess(q):
            return (math.log(first) + panels * math.log(q) + math.log1p(-q ** -panels)
                    - math.log(q - 1) - math.log(span))
        q = optimize.brentq(excess, 1 + 1e-12, 4.0)
        widths = first * np.exp(np.arange(panels) * math.log(q))
        widths *= span / widths.sum()
    return t0 + math.copysign(1.0, t1 - t0) * np.r_[0.0, np.cumsum(widths)]


def _integral(edges, r1, r2, psi1, psi2, physics, u_b, lubrication):
    """Σ over panels of ∫ β e^{(U - U_b)/kT} h / r² dt (t = ln h), 8-point Gauss-Legendre."""
    lo, hi = np.minimum(edges[:-1], edges[1:]), np.maximum(edges[:-1], edges[1:])
    half = 0.5 * (hi - lo)
    t = (lo + half)[:, None] + half[:, None] * _GL_NODES[None, :]
    h = np.exp(t).ravel()
    r = r1 + r2 + h
    weight = np.exp(_energy_kT(h, r1, r2, psi1, psi2, physics) - u_b) * h / (r * r)
    if lubrication:
        weight = weight * _honig(h, r1, r2)
    return float(np.sum(half * np.sum(_GL_WEIGHTS[None, :] * weight.reshape(t.shape), axis=1)))


def stability_ratio(r1, r2, psi1, psi2, physics: PairPhysics, lubrication: bool = True,
                    tolerance: float = 1e-9, max_panels: int = 8192) -> dict:
    """log10 of the Fuchs stability ratio W of a sphere pair (radii in m, potentials in V).

    Returns a dict: ``log10_stability_ratio``, ``barrier_height`` [kT], ``barrier_gap`` [m],
    ``contact_gap`` [m], ``panels`` (per part, at convergence) and ``relative_change`` (of W
    at the last doubling).  Raises ConfigError if the quadrature does not converge.
    """
    r1, r2, psi1, psi2 = float(r1), float(r2), float(psi1), float(psi2)
    if not (r1 > 0 and r2 > 0):
        raise ConfigError(f"radii must be > 0 m, got {r1!r}, {r2!r}")
    h_c = physics.born_gap
    b = barrier(r1, r2, psi1, psi2, physics)
    t_c, t_far = math.log(h_c), math.log(_FAR_FACTOR * (r1 + r2))
    t_cut = math.log(physics.interaction_cutoff)  # U has a kink there: a panel edge
    if math.isfinite(b.gap):  # graded from the barrier both ways, then on beyond the cut-off
        t_b, first = math.log(b.gap), 0.05 * b.width
        parts = [(t_b, t_c, first), (t_b, t_cut, first), (t_cut, t_far, 0.05)]
    else:  # no barrier (U < 0 inside the cut-off): uniform panels on each side of the cut-off
        parts = [(t_cut, t_c, math.inf), (t_cut, t_far, math.inf)]
    r_end = r1 + r2 + math.exp(t_far)
    tail = math.exp(-b.height) / r_end  # ∫ beyond: U = 0, β = 1 (to 2e-6), 1/r_end

    def total(panels):
        return tail + sum(_integral(_graded_edges(t0, t1, first, panels), r1, r2, psi1, psi2, physics,
                                    b.height, lubrication) for t0, t1, first in parts if t1 != t0)

    panels, previous = 64, total(32)
    while True:
        value = total(panels)
        change = abs(value - previous) / value
        if change < tolerance * math.log(10) or panels >= max_panels:
            break
        panels, previous = 2 * panels, value
    if change >= tolerance * math.log(10) * 1e3:
        raise ConfigError(f"the stability-ratio quadrature did not converge (relative change {change:.2g} "
                          f"at {panels} panels)")
    r_c = r1 + r2 + h_c
    log10_w = (b.height + math.log(r_c * value)) / math.log(10)
    return {"log10_stability_ratio": log10_w, "barrier_height": b.height, "barrier_gap": b.gap,
            "contact_gap": h_c, "panels": panels, "relative_change": change}


def stability_map(physics: PairPhysics, ionic_strengths, surface_potentials, radius_pairs,
                  lubrication=(False, True)) -> pd.DataFrame:
    """Tidy table of :func:`stability_ratio` over ionic strength x potential x radius pair x
    lubrication (equal potentials on both spheres)."""
    rows = []
    for strength in ionic_strengths:
        at = with_ionic_strength(physics, float(strength))
        for psi in surface_potentials:
            for r1, r2 in radius_pairs:
                for lub in lubrication:
                    result = stability_ratio(r1, r2, psi, psi, at, lubrication=bool(lub))
                    rows.append({**_law_columns(physics), "ionic_strength": float(strength),
                                 "debye_length": at.debye_length, "surface_potential": float(psi),
                                 "radius1": float(r1), "radius2": float(r2), "lubrication": bool(lub),
                                 **result})
    return pd.DataFrame(rows)


def _law_columns(physics: PairPhysics) -> dict:
    return {"double_layer_model": physics.double_layer_model,
            "van_der_waals_model": physics.van_der_waals_model,
            "hamaker_constant": physics.hamaker_constant,
            "double_layer_prefactor_scale": physics.double_layer_prefactor_scale}


def _barrier_vanishing(r1, r2, psi, physics, bracket):
    """(CCC or nan, side): side 0 when found, -1 when no barrier even at the lowest ionic
    strength of the bracket, +1 when the barrier survives its highest."""
    def height(log_i):
        at = with_ionic_strength(physics, math.exp(log_i))
        b = barrier(r1, r2, psi, psi, at)
        if math.isfinite(b.gap):
            return b.height
        # no maximum: how far below zero the least attractive gap is (keeps the sign change)
        grid = np.geomspace(at.born_gap, at.interaction_cutoff, 600)
        return float(np.max(_energy_kT(grid[:-1], r1, r2, psi, psi, at)))

    lo, hi = math.log(bracket[0]), math.log(bracket[1])
    if height(lo) <= 0.0:
        return math.nan, -1
    if height(hi) > 0.0:
        return math.nan, 1
    return math.exp(optimize.brentq(height, lo, hi, xtol=1e-10, rtol=1e-10)), 0


def critical_coagulation_concentration(r1, r2, psi, physics: PairPhysics,
                                       bracket=(1e-5, electrolyte.MAX_IONIC_STRENGTH)) -> float:
    """Ionic strength (mol/L, 1:1 salt) at which the barrier vanishes (U_b = 0), for equal
    potentials ``psi`` (V); nan if the barrier exists, or is absent, over the whole bracket."""
    return _barrier_vanishing(r1, r2, psi, physics, bracket)[0]


def ccc_closed_form(psi, hamaker_constant, valence=1, temperature=constants.TEMPERATURE,
                    relative_permittivity=constants.WATER_RELATIVE_PERMITTIVITY):
    """Classical DLVO CCC (mol/L) of spheres: Derjaguin, LSA double layer, unretarded van
    der Waals (module docstring): 73728 π² ε³ (kT)⁵ γ⁴ / (1000 e² N_A (ze)⁶ A²)."""
    eps = constants.VACUUM_PERMITTIVITY * relative_permittivity
    kT = constants.BOLTZMANN * temperature
    ze = valence * constants.ELEMENTARY_CHARGE
    gamma = np.tanh(ze * np.asarray(psi, float) / (4 * kT))
    return 73728 * math.pi**2 * eps**3 * kT**5 * gamma**4 / (
        1000 * math.e**2 * constants.AVOGADRO * ze**6 * np.asarray(hamaker_constant, float) ** 2)


def ccc_table(physics: PairPhysics, surface_potentials, radius_pairs) -> pd.DataFrame:
    """The model's CCC against potential for each radius pair, beside the closed form."""
    rows = []
    for psi in surface_potentials:
        closed = float(ccc_closed_form(psi, physics.hamaker_constant, 1, physics.temperature,
                                       physics.relative_permittivity))
        for r1, r2 in radius_pairs:
            rows.append({**_law_columns(physics), "surface_potential": float(psi),
                         "radius1": float(r1), "radius2": float(r2),
                         "critical_coagulation_concentration":
                             critical_coagulation_concentration(r1, r2, psi, physics),
                         "ccc_closed_form": closed})
    return pd.DataFrame(rows)


def potential_for_ccc(target, r1, r2, physics: PairPhysics, bracket=(1e-3, 0.5)) -> float:
    """Surface potential (V) at which the model's CCC equals ``target`` (mol/L), by Brent's
    method in the potential; nan when the bracket holds no such potential."""
    def excess(psi):
        ccc, side = _barrier_vanishing(r1, r2, psi, physics, (1e-5, electrolyte.MAX_IONIC_STRENGTH))
        return side * math.inf if side else math.log(ccc) - math.log(target)

    lo, hi = bracket
    if not excess(lo) < 0.0 < excess(hi):
        return math.nan
    return float(optimize.brentq(excess, lo, hi, xtol=1e-7))


def potential_table(physics: PairPhysics, hamaker_constants, radius_pairs, target=BERKA_RICE_CCC) -> pd.DataFrame:
    """:func:`potential_for_ccc` for each Hamaker constant (J) and radius pair, with the
    closed form's potential beside it (nan where its CCC saturates below the target)."""
    from dataclasses import replace

    rows = []
    for hamaker in hamaker_constants:
        at = replace(physics, hamaker_constant=float(hamaker))
        closed = _closed_form_potential(target, float(hamaker), physics)
        for r1, r2 in radius_pairs:
            rows.append({**_law_columns(at), "radius1": float(r1), "radius2": float(r2),
                         "critical_coagulation_concentration": target,
                         "surface_potential": potential_for_ccc(target, r1, r2, at),
                         "surface_potential_closed_form": closed})
    return pd.DataFrame(rows)


def _closed_form_potential(target, hamaker, physics):
    """Potential (V) at which :func:`ccc_closed_form` equals ``target``: γ⁴ ∝ c A²."""
    gamma4 = target / float(ccc_closed_form(1e3, hamaker, 1, physics.temperature, physics.relative_permittivity))
    if gamma4 >= 1.0:
        return math.nan
    kT_e = constants.BOLTZMANN * physics.temperature / constants.ELEMENTARY_CHARGE
    return 4.0 * kT_e * math.atanh(gamma4**0.25)
