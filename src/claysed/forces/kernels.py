"""Scalar pair-force kernels: one implementation for NumPy (via :mod:`claysed.forces`) and Numba.

Every function here is ``@numba.njit(cache=True)``, takes plain floats (and an integer model
code) and returns a float.  There is no validation: the public, validated, broadcasting
functions live in :mod:`claysed.forces`; the DEM engine calls these kernels directly from its
own njit loops.

Units are SI throughout: gaps and radii in m, potentials in V, ``kappa`` in 1/m,
``epsilon = eps0 * eps_r`` in F/m, ``thermal_voltage = kT/e`` in V, ``hamaker`` in J,
``born_stiffness`` in N/m.  Forces are in N, **positive = repulsive** (they push the two
surfaces apart); energies in J, zero at infinite separation.

Numba cache
-----------
Numba's on-disk cache (``cache=True``) of a function is invalidated only when *its own*
source file changes.  An njit function in another module that calls these kernels keeps a
stale compiled copy after a kernel changes: delete that module's ``__pycache__/*.nbi,*.nbc``
(or touch its file).  The NumPy ufuncs below live in this file for that reason.

Inlining
--------
The force laws that the engine evaluates per pair (``pair_force`` and the laws it sums) are
``inline="always"``: with the model code a run-time argument, LLVM would otherwise call
``van_der_waals_force`` (its retarded branch makes it large) per pair: a law took 17.1
instead of 13.7 ns in a tight loop (ARCHITECTURE.md, "Hot loops and Numba calls").

Gap floor
---------
The engine may pass a negative gap (overlap).  The Born wall stays linear for any gap.  The
double-layer and van der Waals laws diverge (or become undefined) at zero gap, so their gap
argument is clamped to ``GAP_FLOOR`` = 1e-11 m (0.1 Angstrom): for ``gap < GAP_FLOOR`` they
return their value at ``GAP_FLOOR``; they never return nan or inf for finite input.

Equations (see docs/physics.md for derivations and sources), with ``x = exp(-kappa d)`` and
``a = r1 r2 / (r1 + r2)``:

* constant potential (Hogg, Healy & Fuerstenau 1966; Lu et al. 2008 Eq. 1 with ``+``)::

      U = pi eps a [(psi1 + psi2)^2 ln(1 + x) + (psi1 - psi2)^2 ln(1 - x)]
      F = pi eps kappa a x [(psi1 + psi2)^2 / (1 + x) - (psi1 - psi2)^2 / (1 - x)]

* constant charge, the paper's Eq. 1 as printed (``-`` sign; Wiese & Healy 1970)::

      U = -pi eps a [(psi1 - psi2)^2 ln(1 + x) + (psi1 + psi2)^2 ln(1 - x)]
      F = pi eps kappa a x [(psi1 + psi2)^2 / (1 - x) - (psi1 - psi2)^2 / (1 + x)]

  Both are exact rearrangements of Eq. 1, ``pi eps a (psi1^2 + psi2^2) [2 psi1 psi2 /
  (psi1^2 + psi2^2) ln((1 + x)/(1 - x)) +/- ln(1 - x^2)]``, that avoid cancellation
  (checked against the literal form in tests/reference/).

* linear superposition approximation (Gregory 1975)::

      U = 64 pi eps a (kT/e)^2 gamma1 gamma2 x,   gamma = tanh(e psi / 4 kT),   F = kappa U

* exact Hamaker (1937) sphere-sphere, with ``u = d (d + 2 r1 + 2 r2)``,
  ``v = (d + 2 r1)(d + 2 r2)`` and ``z = 2 r1 r2 / u``::

      U = -(A/6) [2 r1 r2/u + 2 r1 r2/v + ln(u/v)] = -(A/6) [z + z/(1 + 2z) - ln(1 + 2z)]
      F = -(32/3) A r1^3 r2^3 (r1 + r2 + d) / (u^2 v^2)

* the paper's Eq. 2 as printed (misprint: ``(d + r1)(d + r2)`` for ``(d + 2 r1)(d + 2 r2)``),
  for comparison only; it has no energy.

* retarded van der Waals: the exact Hamaker energy times the retardation factor of Gregory
  (1981), J. Colloid Interface Sci. 83:138, with ``s = b d / lambda``, b = 5.32,
  lambda = 100 nm::

      g(s) = 1 - s ln(1 + 1/s),   U = U_Hamaker(d) g(s)
      F = F_Hamaker(d) g(s) + U_Hamaker(d) (b / lambda) [ln(1 + 1/s) - 1/(1 + s)]

  For d << r this is Gregory's sphere-sphere form U = -(A a / 6d) g(s),
  F = -(A a / 6d^2) / (1 + s); far away it decays as d^-7 (Casimir-Polder), never exceeding
  the unretarded law (docs/physics.md, "Retarded van der Waals").

* Born wall: ``F = k (d0 - d)`` for ``d < d0``, ``U = k (d0 - d)^2 / 2``.
"""

from __future__ import annotations

import math

import numba

# --- model codes (module-level integers; the engine passes them to the kernels) --------------
DL_NONE = 0
DL_HHF_CONSTANT_POTENTIAL = 1
DL_CONSTANT_CHARGE_PAPER_EQ1 = 2
DL_LSA = 3

VDW_NONE = 0
VDW_HAMAKER = 1
VDW_PAPER_EQ2 = 2
VDW_RETARDED = 3

#: Gregory (1981) retardation: characteristic wavelength lambda (m) and constant b (1).
RETARDATION_WAVELENGTH = 1e-7
RETARDATION_B = 5.32
# Above this s = b d / lambda the retardation factor and its derivative are summed as
# series in 1/s (their closed forms cancel like 1/s); 1/s < 0.1 makes 18 terms enough.
_RETARDED_SERIES_S = 10.0
_RETARDED_SERIES_TERMS = 18

#: Smallest gap (m) the double-layer and van der Waals laws are evaluated at.
GAP_FLOOR = 1e-11

# Below this z = 2 r1 r2 / u the Hamaker energy bracket is summed as a series (the closed
# form cancels like z^2 there); 2 z < 0.1 makes 17 terms enough for double precision.
_HAMAKER_SERIES_Z = 0.05
_HAMAKER_SERIES_TERMS = 17
_LN2 = 0.6931471805599453
# Beyond kappa d = 600 (exp(-kappa d) < 3e-261) every double-layer law, force and energy, is
# returned as exactly 0: the true value is below 1e-260 of its contact value, and computing it
# passes through subnormal numbers (prefactor ~1e-12 N times exp(-kappa d) < 1e-296), whose
# arithmetic is ~100x slower; that made the engine's pair loop 1.6x slower at 0.1 M.
_KD_NEGLIGIBLE = 600.0


@numba.njit(cache=True)
def _log_one_minus_exp(kd):
    """ln(1 - exp(-kd)) for kd > 0, accurate for small and large kd."""
    if kd < _LN2:  # exp(-kd) > 1/2: 1 - x by expm1
        return math.log(-math.expm1(-kd))
    return math.log1p(-math.exp(-kd))


@numba.njit(cache=True, inline="always")
def double_layer_force(model, gap, r1, r2, psi1, psi2, kappa, epsilon, thermal_voltage):
    """Double-layer force (N, positive = repulsive) of law ``model`` at surface gap ``gap``."""
    d = max(gap, GAP_FLOOR)
    kd = kappa * d
    if kd > _KD_NEGLIGIBLE:
        return 0.0
    a = r1 * r2 / (r1 + r2)
    x = math.exp(-kd)
    # 1 - x loses digits only for x near 1; expm1 (a second transcendental) only there
    one_minus_x = 1.0 - x if kd > _LN2 else -math.expm1(-kd)
    if model == DL_HHF_CONSTANT_POTENTIAL:
        s = psi1 + psi2
        t = psi1 - psi2
        if t == 0.0:  # equal potentials: the second term is +0 (the same bits, one division fewer)
            return math.pi * epsilon * kappa * a * x * (s * s / (1.0 + x))
        return math.pi * epsilon * kappa * a * x * (s * s / (1.0 + x) - t * t / one_minus_x)
    if model == DL_CONSTANT_CHARGE_PAPER_EQ1:
        s = psi1 + psi2
        t = psi1 - psi2
        return math.pi * epsilon * kappa * a * x * (s * s / one_minus_x - t * t / (1.0 + x))
    if model == DL_LSA:
        g1 = math.tanh(psi1 / (4.0 * thermal_voltage))
        g2 = math.tanh(psi2 / (4.0 * thermal_voltage))
        return 64.0 * math.pi * epsilon * kappa * a * thermal_voltage**2 * g1 * g2 * x
    return 0.0


@numba.njit(cache=True)
def double_layer_energy(model, gap, r1, r2, psi1, psi2, kappa, epsilon, thermal_voltage):
    """Double-layer energy (J, zero at infinity) of law ``model`` at surface gap ``gap``."""
    d = max(gap, GAP_FLOOR)
    kd = kappa * d
    if kd > _KD_NEGLIGIBLE:
        return 0.0
    a = r1 * r2 / (r1 + r2)
    x = math.exp(-kd)
    if model == DL_HHF_CONSTANT_POTENTIAL:
        s = psi1 + psi2
        t = psi1 - psi2
        return math.pi * epsilon * a * (s * s * math.log1p(x) + t * t * _log_one_minus_exp(kd))
    if model == DL_CONSTANT_CHARGE_PAPER_EQ1:
        s = psi1 + psi2
        t = psi1 - psi2
        return -math.pi * epsilon * a * (t * t * math.log1p(x) + s * s * _log_one_minus_exp(kd))
    if model == DL_LSA:
        g1 = math.tanh(psi1 / (4.0 * thermal_voltage))
        g2 = math.tanh(psi2 / (4.0 * thermal_voltage))
        return 64.0 * math.pi * epsilon * a * thermal_voltage**2 * g1 * g2 * x
    return 0.0


@numba.njit(cache=True, inline="always")
def _hamaker_force(d, r1, r2, hamaker):
    """Exact Hamaker (1937) sphere-sphere force (N, < 0) at gap d > 0."""
    u = d * (d + 2.0 * r1 + 2.0 * r2)
    v = (d + 2.0 * r1) * (d + 2.0 * r2)
    return -(32.0 / 3.0) * hamaker * (r1 * r2) ** 3 * (r1 + r2 + d) / (u * u * v * v)


@numba.njit(cache=True)
def _hamaker_energy(d, r1, r2, hamaker):
    """Exact Hamaker (1937) sphere-sphere energy (J, < 0) at gap d > 0."""
    z = 2.0 * r1 * r2 / (d * (d + 2.0 * r1 + 2.0 * r2))
    if z < _HAMAKER_SERIES_Z:
        # z + z/(1+2z) - ln(1+2z) = sum_{n>=3} (-1)^(n-1) 2^(n-1) (n-2)/n z^n
        bracket = 0.0
        for n in range(_HAMAKER_SERIES_TERMS + 2, 2, -1):
            c = (n - 2.0) / n * 2.0 ** (n - 1) * (1.0 if n % 2 == 1 else -1.0)
            bracket = (bracket + c) * z
        bracket *= z * z
    else:
        bracket = z + z / (1.0 + 2.0 * z) - math.log1p(2.0 * z)
    return -hamaker / 6.0 * bracket


@numba.njit(cache=True)
def retardation_factor(d):
    """Gregory (1981) factor g(s) = 1 - s ln(1 + 1/s), s = b d / lambda (1; 1 at d = 0)."""
    s = RETARDATION_B * d / RETARDATION_WAVELENGTH
    if s > _RETARDED_SERIES_S:  # g = sum_{n>=1} (-1)^(n+1) / ((n+1) s^n)
        t = 1.0 / s
        total = 0.0
        for n in range(_RETARDED_SERIES_TERMS, 0, -1):
            total = (total + (1.0 if n % 2 == 1 else -1.0) / (n + 1.0)) * t
        return total
    return 1.0 - s * math.log1p(1.0 / s)


@numba.njit(cache=True)
def _retardation_slope(d):
    """-dg/dd (1/m) of :func:`retardation_factor`: (b/lambda) [ln(1 + 1/s) - 1/(1 + s)]."""
    s = RETARDATION_B * d / RETARDATION_WAVELENGTH
    if s > _RETARDED_SERIES_S:  # q = sum_{k>=2} (-1)^k (k - 1)/k s^-k
        t = 1.0 / s
        total = 0.0
        for k in range(_RETARDED_SERIES_TERMS + 1, 1, -1):
            total = (total + (1.0 if k % 2 == 0 else -1.0) * (k - 1.0) / k) * t
        q = total * t
    else:
        q = math.log1p(1.0 / s) - 1.0 / (1.0 + s)
    return RETARDATION_B / RETARDATION_WAVELENGTH * q


@numba.njit(cache=True, inline="always")
def van_der_waals_force(model, gap, r1, r2, hamaker):
    """Van der Waals force (N, negative = attractive) of law ``model`` at surface gap ``gap``."""
    d = max(gap, GAP_FLOOR)
    if model == VDW_HAMAKER:
        return _hamaker_force(d, r1, r2, hamaker)
    if model == VDW_RETARDED:
        return (_hamaker_force(d, r1, r2, hamaker) * retardation_factor(d)
                + _hamaker_energy(d, r1, r2, hamaker) * _retardation_slope(d))
    if model == VDW_PAPER_EQ2:
        # Lu et al. (2008) Eq. 2 exactly as printed, with -1/u + 1/w written as (u - w)/(u w)
        u = d * (d + 2.0 * r1 + 2.0 * r2)
        w = (d + r1) * (d + r2)
        u_minus_w = (r1 + r2) * d - r1 * r2
        p = 2.0 * r1 * r2
        bracket = u_minus_w / (u * w) + p / (u * u) + p / (w * w)
        return -hamaker * (r1 + r2 + d) / 3.0 * bracket
    return 0.0


@numba.njit(cache=True)
def van_der_waals_energy(model, gap, r1, r2, hamaker):
    """Van der Waals energy (J, zero at infinity); nan for ``VDW_PAPER_EQ2`` (it has none)."""
    d = max(gap, GAP_FLOOR)
    if model == VDW_HAMAKER:
        return _hamaker_energy(d, r1, r2, hamaker)
    if model == VDW_RETARDED:
        return _hamaker_energy(d, r1, r2, hamaker) * retardation_factor(d)
    if model == VDW_PAPER_EQ2:
        return math.nan
    return 0.0


@numba.njit(cache=True, inline="always")
def born_force(gap, born_gap, born_stiffness):
    """Born wall force (N, repulsive): ``born_stiffness * (born_gap - gap)`` below ``born_gap``."""
    return born_stiffness * max(born_gap - gap, 0.0)


@numba.njit(cache=True)
def born_energy(gap, born_gap, born_stiffness):
    """Born wall energy (J): ``born_stiffness * (born_gap - gap)**2 / 2`` below ``born_gap``."""
    delta = max(born_gap - gap, 0.0)
    return 0.5 * born_stiffness * delta * delta


@numba.njit(cache=True, inline="always")
def pair_force(
    gap,
    r1,
    r2,
    psi1,
    psi2,
    kappa,
    epsilon,
    thermal_voltage,
    hamaker,
    born_gap,
    born_stiffness,
    dl_model,
    vdw_model,
):
    """Net pair force (N, positive = repulsive): double layer + van der Waals + Born."""
    return (
        double_layer_force(dl_model, gap, r1, r2, psi1, psi2, kappa, epsilon, thermal_voltage)
        + van_der_waals_force(vdw_model, gap, r1, r2, hamaker)
        + born_force(gap, born_gap, born_stiffness)
    )


@numba.njit(cache=True)
def pair_energy(
    gap,
    r1,
    r2,
    psi1,
    psi2,
    kappa,
    epsilon,
    thermal_voltage,
    hamaker,
    born_gap,
    born_stiffness,
    dl_model,
    vdw_model,
):
    """Net pair energy (J): double layer + van der Waals + Born (nan with ``VDW_PAPER_EQ2``)."""
    return (
        double_layer_energy(dl_model, gap, r1, r2, psi1, psi2, kappa, epsilon, thermal_voltage)
        + van_der_waals_energy(vdw_model, gap, r1, r2, hamaker)
        + born_energy(gap, born_gap, born_stiffness)
    )


@numba.njit(cache=True)
def stokes_drag_coefficient(diameter, viscosity):
    """Stokes translational drag coefficient 3 pi mu D (N s/m); Lu et al. Eqs. 3-5."""
    return 3.0 * math.pi * viscosity * diameter


@numba.njit(cache=True)
def buoyant_weight(diameter, solid_density, water_density, gravity):
    """Gravity minus buoyancy on a sphere, (rho_s - rho_w) g pi D^3 / 6 (N, downward)."""
    return (solid_density - water_density) * gravity * math.pi * diameter**3 / 6.0


# --- ufuncs for the NumPy edge (claysed.forces) -----------------------------------------------
# They live in this file so that Numba's on-disk cache of them is invalidated whenever a kernel
# changes (Numba only tracks the source file of the cached function itself, not its callees).
_SIG_DL = ["float64(int64, float64, float64, float64, float64, float64, float64, float64, float64)"]
_SIG_VDW = ["float64(int64, float64, float64, float64, float64)"]
_SIG_3 = ["float64(float64, float64, float64)"]
_SIG_2 = ["float64(float64, float64)"]
_SIG_4 = ["float64(float64, float64, float64, float64)"]


@numba.vectorize(_SIG_DL, cache=True)
def dl_force_ufunc(model, gap, r1, r2, psi1, psi2, kappa, epsilon, vt):
    return double_layer_force(model, gap, r1, r2, psi1, psi2, kappa, epsilon, vt)


@numba.vectorize(_SIG_DL, cache=True)
def dl_energy_ufunc(model, gap, r1, r2, psi1, psi2, kappa, epsilon, vt):
    return double_layer_energy(model, gap, r1, r2, psi1, psi2, kappa, epsilon, vt)


@numba.vectorize(_SIG_VDW, cache=True)
def vdw_force_ufunc(model, gap, r1, r2, hamaker):
    return van_der_waals_force(model, gap, r1, r2, hamaker)


@numba.vectorize(_SIG_VDW, cache=True)
def vdw_energy_ufunc(model, gap, r1, r2, hamaker):
    return van_der_waals_energy(model, gap, r1, r2, hamaker)


@numba.vectorize(_SIG_3, cache=True)
def born_force_ufunc(gap, born_gap, born_stiffness):
    return born_force(gap, born_gap, born_stiffness)


@numba.vectorize(_SIG_3, cache=True)
def born_energy_ufunc(gap, born_gap, born_stiffness):
    return born_energy(gap, born_gap, born_stiffness)


@numba.vectorize(_SIG_2, cache=True)
def drag_ufunc(diameter, viscosity):
    return stokes_drag_coefficient(diameter, viscosity)


@numba.vectorize(_SIG_4, cache=True)
def weight_ufunc(diameter, solid_density, water_density, gravity):
    return buoyant_weight(diameter, solid_density, water_density, gravity)
