"""Pair forces of the clay-water-electrolyte system: validated, broadcasting Python edge.

Each public function checks its arguments, converts them to float64 arrays that broadcast
together and evaluates the scalar Numba kernel of :mod:`claysed.forces.kernels` elementwise
through a ``numba.vectorize`` ufunc.  The formula of each law therefore exists once, in the
kernel; the DEM engine calls the same kernels from its own njit loops.

Sign convention: forces are **positive when repulsive** (they push the two surfaces apart),
energies are zero at infinite separation.  All arguments are SI: gap and radii in m, surface
potentials in V, Debye length in m, Hamaker constant in J, Born stiffness in N/m, temperature
in K.  Models are chosen by name:

=====================  ============================================================
double layer           ``"hhf"`` (default) constant potential, Hogg, Healy & Fuerstenau
                       (1966), Lu et al. (2008) Eq. 1 with the ``+`` sign;
                       ``"paper_eq1"`` Eq. 1 as printed (``-`` sign = constant charge,
                       Wiese & Healy 1970); ``"lsa"`` linear superposition with
                       tanh-renormalised potentials (Gregory 1975); ``"none"``
van der Waals          ``"hamaker"`` (default) exact Hamaker (1937) sphere-sphere law
                       (Eq. 2 corrected); ``"retarded"`` the same with the retardation
                       factor of Gregory (1981); ``"paper_eq2"`` Eq. 2 as printed
                       (misprinted, comparison only, no energy); ``"none"``
=====================  ============================================================

See docs/physics.md for the equations, their sources and the paper's misprints.
"""

from __future__ import annotations

import numpy as np

from claysed import constants
from claysed.errors import ConfigError
from claysed.forces import kernels

__all__ = [
    "BORN_GAP",
    "BORN_STIFFNESS",
    "DOUBLE_LAYER_MODELS",
    "VAN_DER_WAALS_MODELS",
    "hamaker_constant_value",
    "model_code",
    "double_layer_force",
    "double_layer_energy",
    "van_der_waals_force",
    "van_der_waals_energy",
    "born_force",
    "born_energy",
    "net_force",
    "net_energy",
    "stokes_drag_coefficient",
    "buoyant_weight",
    "stokes_velocity",
]

#: Gap (m) below which the Born wall acts: 6 Angstrom, Lu et al. (2008) after Ryan &
#: Elimelech (1996).
BORN_GAP = 6e-10

#: Stiffness (N/m) of the linear Born wall.  The paper gives none.  100 N/m is the smallest
#: round value for which every pair in Table I's size range (diameters up to 2 um) with the
#: Table I Hamaker constant (3.1e-20 J) has a stable resting gap against van der Waals alone
#: (the wall needs k >= 27 A a / (24 d0^3) = 81 N/m for two 2 um spheres), and it keeps the
#: resting penetration of two 1 um spheres at 0.04 nm (under 0.1 nm).  See docs/physics.md.
BORN_STIFFNESS = 100.0

DOUBLE_LAYER_MODELS: dict[str, int] = {
    "hhf": kernels.DL_HHF_CONSTANT_POTENTIAL,
    "paper_eq1": kernels.DL_CONSTANT_CHARGE_PAPER_EQ1,
    "lsa": kernels.DL_LSA,
    "none": kernels.DL_NONE,
}
VAN_DER_WAALS_MODELS: dict[str, int] = {
    "hamaker": kernels.VDW_HAMAKER,
    "retarded": kernels.VDW_RETARDED,
    "paper_eq2": kernels.VDW_PAPER_EQ2,
    "none": kernels.VDW_NONE,
}
_MODELS = {"double_layer": DOUBLE_LAYER_MODELS, "van_der_waals": VAN_DER_WAALS_MODELS}


def hamaker_constant_value(value, key="hamaker_constant"):
    """A Hamaker constant (J) given as a number or as a name of
    :data:`claysed.constants.HAMAKER_CONSTANTS` (``"lu2008"``: 3.1e-20 J, Table I of the
    paper; ``"berka_rice_2004"``: 4.7e-20 J, fitted to kaolinite KGa-2 aggregation).
    A number is returned as it is (its range is checked where it is used); an unknown
    name raises ConfigError naming ``key``."""
    if isinstance(value, str):
        if value not in constants.HAMAKER_CONSTANTS:
            raise ConfigError(f"{key} = {value!r} is neither a number [J] nor one of the named values "
                              f"{', '.join(sorted(constants.HAMAKER_CONSTANTS))}")
        return constants.HAMAKER_CONSTANTS[value]
    return value


def model_code(kind: str, name: str) -> int:
    """Integer kernel code of force law ``name`` of ``kind``.

    Parameters
    ----------
    kind : {"double_layer", "van_der_waals"}
    name : str
        ``"hhf"``, ``"paper_eq1"``, ``"lsa"``, ``"none"`` for the double layer;
        ``"hamaker"``, ``"retarded"``, ``"paper_eq2"``, ``"none"`` for van der Waals.

    Returns
    -------
    int
        The ``DL_*`` / ``VDW_*`` constant of :mod:`claysed.forces.kernels`.
    """
    if kind not in _MODELS:
        raise ConfigError(f"kind must be one of {sorted(_MODELS)}, got {kind!r}")
    models = _MODELS[kind]
    if name not in models:
        raise ConfigError(f"{kind}_model must be one of {sorted(models)}, got {name!r}")
    return models[name]


# --- argument checks -------------------------------------------------------------------------
def _array(name, value, *, low=None, low_inclusive=False, unit=""):
    """``value`` as a float64 array, checked to be finite and above ``low``."""
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as error:
        raise ConfigError(f"{name} must be a number or array of numbers, got {value!r}") from error
    if not np.all(np.isfinite(arr)):
        raise ConfigError(f"{name} must be finite, got {value!r}")
    if low is not None:
        bad = arr < low if low_inclusive else arr <= low
        if np.any(bad):
            relation = ">=" if low_inclusive else ">"
            raise ConfigError(
                f"{name} must be {relation} {low:g}{unit}, got {arr[bad].ravel()[0]:g}{unit}"
            )
    return arr


def _gap(gap):
    return _array("gap", gap, low=0.0, low_inclusive=True, unit=" m")


def _radius(name, value):
    return _array(name, value, low=0.0, unit=" m")


def _kappa(debye_length):
    return 1.0 / _array("debye_length", debye_length, low=0.0, unit=" m")


def _result(value):
    """0-d arrays become Python floats; other arrays are returned as they are."""
    return float(value) if np.ndim(value) == 0 else value


def _electrolyte_args(debye_length, temperature, relative_permittivity):
    kappa = _kappa(debye_length)
    temperature = _array("temperature", temperature, low=0.0, unit=" K")
    eps_r = _array("relative_permittivity", relative_permittivity, low=0.0)
    epsilon = constants.VACUUM_PERMITTIVITY * eps_r
    vt = constants.BOLTZMANN * temperature / constants.ELEMENTARY_CHARGE
    return kappa, epsilon, vt


# --- double layer ----------------------------------------------------------------------------
_DL_DOC = """
    Parameters
    ----------
    gap : array_like
        Surface-to-surface gap d (m), >= 0.
    radius1, radius2 : array_like
        Particle radii r1, r2 (m), > 0.
    potential1, potential2 : array_like
        Surface potentials psi1, psi2 (V), any sign.
    debye_length : array_like
        Debye length 1/kappa (m), > 0; see :func:`claysed.electrolyte.debye_length`.
    model : {"hhf", "paper_eq1", "lsa", "none"}
        ``"hhf"``: constant potential, Hogg, Healy & Fuerstenau (1966) = Lu et al. (2008)
        Eq. 1 with ``+ ln(1 - exp(-2 kappa d))``; ``"paper_eq1"``: Eq. 1 as printed, with
        ``-``, which is the constant-charge form (Wiese & Healy 1970); ``"lsa"``: linear
        superposition, Gregory (1975); ``"none"``: zero.
    temperature : array_like
        Temperature T (K), > 0; enters ``"lsa"`` through kT/e.
    relative_permittivity : array_like
        Relative permittivity of water eps_r (1), > 0; eps = eps0 eps_r.
"""


def double_layer_force(
    gap,
    radius1,
    radius2,
    potential1,
    potential2,
    debye_length,
    model="hhf",
    temperature=constants.TEMPERATURE,
    relative_permittivity=constants.WATER_RELATIVE_PERMITTIVITY,
):
    """Electrical double-layer force between two spheres (N, positive = repulsive).

    With x = exp(-kappa d) and a = r1 r2 / (r1 + r2), F = -dU/dd:

    * ``"hhf"``: F = 2 pi eps kappa a [2 psi1 psi2 x - (psi1^2 + psi2^2) x^2] / (1 - x^2)
    * ``"paper_eq1"``: F = 2 pi eps kappa a [2 psi1 psi2 x + (psi1^2 + psi2^2) x^2] / (1 - x^2)
    * ``"lsa"``: F = 64 pi eps kappa a (kT/e)^2 tanh(e psi1/4kT) tanh(e psi2/4kT) x
    """
    code = model_code("double_layer", model)
    kappa, epsilon, vt = _electrolyte_args(debye_length, temperature, relative_permittivity)
    value = kernels.dl_force_ufunc(
        code,
        _gap(gap),
        _radius("radius1", radius1),
        _radius("radius2", radius2),
        _array("potential1", potential1),
        _array("potential2", potential2),
        kappa,
        epsilon,
        vt,
    )
    return _result(value)


def double_layer_energy(
    gap,
    radius1,
    radius2,
    potential1,
    potential2,
    debye_length,
    model="hhf",
    temperature=constants.TEMPERATURE,
    relative_permittivity=constants.WATER_RELATIVE_PERMITTIVITY,
):
    """Electrical double-layer interaction energy of two spheres (J, zero at infinity).

    Lu et al. (2008) Eq. 1, with x = exp(-kappa d) and a = r1 r2 / (r1 + r2):
    U = pi eps a (psi1^2 + psi2^2) [2 psi1 psi2/(psi1^2 + psi2^2) ln((1 + x)/(1 - x))
    +/- ln(1 - x^2)], ``+`` for ``"hhf"``, ``-`` for ``"paper_eq1"``;
    ``"lsa"``: U = 64 pi eps a (kT/e)^2 tanh(e psi1/4kT) tanh(e psi2/4kT) x.
    """
    code = model_code("double_layer", model)
    kappa, epsilon, vt = _electrolyte_args(debye_length, temperature, relative_permittivity)
    value = kernels.dl_energy_ufunc(
        code,
        _gap(gap),
        _radius("radius1", radius1),
        _radius("radius2", radius2),
        _array("potential1", potential1),
        _array("potential2", potential2),
        kappa,
        epsilon,
        vt,
    )
    return _result(value)


double_layer_force.__doc__ += _DL_DOC + """
    Returns
    -------
    float or ndarray
        Force (N), broadcast over the arguments.
    """
double_layer_energy.__doc__ += _DL_DOC + """
    Returns
    -------
    float or ndarray
        Energy (J), broadcast over the arguments.
    """


# --- van der Waals ---------------------------------------------------------------------------
_VDW_DOC = """
    Parameters
    ----------
    gap : array_like
        Surface-to-surface gap d (m), >= 0.
    radius1, radius2 : array_like
        Particle radii r1, r2 (m), > 0.
    hamaker_constant : array_like
        Hamaker constant A of particle-water-particle (J), >= 0; Table I: 3.1e-20 J.
    model : {"hamaker", "retarded", "paper_eq2", "none"}
        ``"hamaker"``: exact Hamaker (1937) sphere-sphere law; ``"retarded"``: that law's
        energy times the retardation factor g(s) = 1 - s ln(1 + 1/s), s = 5.32 d / 100 nm,
        of Gregory (1981), J. Colloid Interface Sci. 83:138, which is Gregory's retarded
        sphere-sphere form -(A a / 6d) g(s) for d << r1, r2; ``"paper_eq2"``: Lu et al.
        (2008) Eq. 2 as printed, which misprints (d + 2 r1)(d + 2 r2) as (d + r1)(d + r2)
        (comparison only); ``"none"``: zero.
"""


def van_der_waals_force(gap, radius1, radius2, hamaker_constant, model="hamaker"):
    """Van der Waals force between two spheres (N, negative = attractive).

    ``"hamaker"`` (non-retarded): F = -(32/3) A r1^3 r2^3 (r1 + r2 + d) / (u^2 v^2), with
    u = d (d + 2 r1 + 2 r2), v = (d + 2 r1)(d + 2 r2); this is -dU/dd of the Hamaker (1937)
    energy and equals Lu et al. (2008) Eq. 2 once its misprint is corrected.  Tends to the
    Derjaguin limit -A a / (6 d^2) at small gaps and to -(32/3) A r1^3 r2^3 / d^7 at large.
    ``"retarded"``: F = F_H g(s) + U_H (b / lambda) [ln(1 + 1/s) - 1/(1 + s)], the exact
    -dU/dd of U = U_H g(s); for d << r1, r2 it is Gregory's -(A a / 6 d^2) / (1 + s).
    """
    code = model_code("van_der_waals", model)
    value = kernels.vdw_force_ufunc(
        code,
        _gap(gap),
        _radius("radius1", radius1),
        _radius("radius2", radius2),
        _array("hamaker_constant", hamaker_constant, low=0.0, low_inclusive=True, unit=" J"),
    )
    return _result(value)


def van_der_waals_energy(gap, radius1, radius2, hamaker_constant, model="hamaker"):
    """Hamaker (1937) sphere-sphere van der Waals energy (J, zero at infinity).

    U = -(A/6) [2 r1 r2/u + 2 r1 r2/v + ln(u/v)], u = d (d + 2 r1 + 2 r2),
    v = (d + 2 r1)(d + 2 r2); evaluated through z = 2 r1 r2 / u as
    -(A/6) [z + z/(1 + 2z) - ln(1 + 2z)], with a series in z at large gaps.
    ``"retarded"``: that energy times Gregory's (1981) g(s) = 1 - s ln(1 + 1/s),
    s = 5.32 d / (100 nm) (a series in 1/s for s > 10).
    ``"paper_eq2"`` is a force law without an energy: raises ConfigError.
    """
    if model == "paper_eq2":
        raise ConfigError("van_der_waals_model 'paper_eq2' is a force law with no energy")
    code = model_code("van_der_waals", model)
    value = kernels.vdw_energy_ufunc(
        code,
        _gap(gap),
        _radius("radius1", radius1),
        _radius("radius2", radius2),
        _array("hamaker_constant", hamaker_constant, low=0.0, low_inclusive=True, unit=" J"),
    )
    return _result(value)


van_der_waals_force.__doc__ += _VDW_DOC + """
    Returns
    -------
    float or ndarray
        Force (N), broadcast over the arguments.
    """
van_der_waals_energy.__doc__ += _VDW_DOC + """
    Returns
    -------
    float or ndarray
        Energy (J), broadcast over the arguments.
    """


# --- Born ------------------------------------------------------------------------------------
def born_force(gap, born_gap=BORN_GAP, born_stiffness=BORN_STIFFNESS):
    """Born (hard-core) repulsion as a steep linear wall (N, positive = repulsive).

    F = k (d0 - d) for d < d0, else 0 (Lu et al. 2008, "Born's repulsion": a steep linear
    function acting below 6 Angstrom).

    Parameters
    ----------
    gap : array_like
        Surface-to-surface gap d (m), >= 0.
    born_gap : array_like
        Gap d0 (m) below which the wall acts, > 0; default :data:`BORN_GAP` = 6e-10 m.
    born_stiffness : array_like
        Wall stiffness k (N/m), >= 0; default :data:`BORN_STIFFNESS`.

    Returns
    -------
    float or ndarray
        Force (N).
    """
    value = kernels.born_force_ufunc(
        _gap(gap),
        _array("born_gap", born_gap, low=0.0, unit=" m"),
        _array("born_stiffness", born_stiffness, low=0.0, low_inclusive=True, unit=" N/m"),
    )
    return _result(value)


def born_energy(gap, born_gap=BORN_GAP, born_stiffness=BORN_STIFFNESS):
    """Energy of the linear Born wall, U = k (d0 - d)^2 / 2 for d < d0, else 0 (J).

    Parameters as :func:`born_force`.
    """
    value = kernels.born_energy_ufunc(
        _gap(gap),
        _array("born_gap", born_gap, low=0.0, unit=" m"),
        _array("born_stiffness", born_stiffness, low=0.0, low_inclusive=True, unit=" N/m"),
    )
    return _result(value)


# --- net -------------------------------------------------------------------------------------
def net_force(
    gap,
    radius1,
    radius2,
    potential1,
    potential2,
    debye_length,
    hamaker_constant,
    double_layer_model="hhf",
    van_der_waals_model="hamaker",
    born_gap=BORN_GAP,
    born_stiffness=BORN_STIFFNESS,
    temperature=constants.TEMPERATURE,
    relative_permittivity=constants.WATER_RELATIVE_PERMITTIVITY,
):
    """Net DLVO + Born pair force (N, positive = repulsive).

    The sum of :func:`double_layer_force`, :func:`van_der_waals_force` and
    :func:`born_force` (see those for the parameters and units); identical to the kernel
    ``claysed.forces.kernels.pair_force`` that the engine uses.
    """
    return (
        np.asarray(
            double_layer_force(
                gap,
                radius1,
                radius2,
                potential1,
                potential2,
                debye_length,
                double_layer_model,
                temperature,
                relative_permittivity,
            )
        )
        + van_der_waals_force(gap, radius1, radius2, hamaker_constant, van_der_waals_model)
        + born_force(gap, born_gap, born_stiffness)
    )[()]


def net_energy(
    gap,
    radius1,
    radius2,
    potential1,
    potential2,
    debye_length,
    hamaker_constant,
    double_layer_model="hhf",
    van_der_waals_model="hamaker",
    born_gap=BORN_GAP,
    born_stiffness=BORN_STIFFNESS,
    temperature=constants.TEMPERATURE,
    relative_permittivity=constants.WATER_RELATIVE_PERMITTIVITY,
):
    """Net DLVO + Born pair energy (J, zero at infinity); parameters as :func:`net_force`."""
    return (
        np.asarray(
            double_layer_energy(
                gap,
                radius1,
                radius2,
                potential1,
                potential2,
                debye_length,
                double_layer_model,
                temperature,
                relative_permittivity,
            )
        )
        + van_der_waals_energy(gap, radius1, radius2, hamaker_constant, van_der_waals_model)
        + born_energy(gap, born_gap, born_stiffness)
    )[()]


# --- Stokes drag and settling ----------------------------------------------------------------
def stokes_drag_coefficient(diameter, viscosity=constants.WATER_VISCOSITY):
    """Stokes translational drag coefficient mu c = 3 pi mu D (N s/m).

    Lu et al. (2008) Eqs. 3-5 (Stokes 1851): the drag is F = -3 pi mu D v.

    Parameters
    ----------
    diameter : array_like
        Sphere diameter D (m), > 0.
    viscosity : array_like
        Dynamic viscosity of water mu (Pa s), > 0; default 0.890e-3 (25 degC).
    """
    value = kernels.drag_ufunc(
        _array("diameter", diameter, low=0.0, unit=" m"),
        _array("viscosity", viscosity, low=0.0, unit=" Pa s"),
    )
    return _result(value)


def buoyant_weight(
    diameter,
    solid_density=constants.KAOLINITE_DENSITY,
    water_density=constants.WATER_DENSITY,
    gravity=constants.STANDARD_GRAVITY,
):
    """Gravity minus buoyancy on a sphere, (rho_s - rho_w) g pi D^3 / 6 (N, downward).

    Parameters
    ----------
    diameter : array_like
        Sphere diameter D (m), > 0.
    solid_density : array_like
        Particle density rho_s (kg/m^3), > 0; default kaolinite 2650 (G_s = 2.65).
    water_density : array_like
        Fluid density rho_w (kg/m^3), > 0; default 997 (25 degC).
    gravity : array_like
        Gravitational acceleration g (m/s^2), >= 0.
    """
    value = kernels.weight_ufunc(
        _array("diameter", diameter, low=0.0, unit=" m"),
        _array("solid_density", solid_density, low=0.0, unit=" kg/m^3"),
        _array("water_density", water_density, low=0.0, unit=" kg/m^3"),
        _array("gravity", gravity, low=0.0, low_inclusive=True, unit=" m/s^2"),
    )
    return _result(value)


def stokes_velocity(
    diameter,
    solid_density=constants.KAOLINITE_DENSITY,
    water_density=constants.WATER_DENSITY,
    viscosity=constants.WATER_VISCOSITY,
    gravity=constants.STANDARD_GRAVITY,
):
    """Terminal Stokes settling velocity v = (rho_s - rho_w) g D^2 / (18 mu) (m/s, downward).

    Lu et al. (2008) Eq. 6 as printed, v = 2 (G_s - G_f) (D/2)^2 / (9 mu), lacks the factor
    rho_w g that turns specific gravities into a weight density; this is the corrected form
    (buoyant weight divided by the Stokes drag coefficient).  Parameters as
    :func:`buoyant_weight` and :func:`stokes_drag_coefficient`.
    """
    weight = buoyant_weight(diameter, solid_density, water_density, gravity)
    return _result(np.asarray(weight) / stokes_drag_coefficient(diameter, viscosity))

