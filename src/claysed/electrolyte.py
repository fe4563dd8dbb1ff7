"""Electrolyte: ionic strength (Lu et al. 2008 Eq. 7), Debye length and thermal voltage.

Defaults come from :mod:`claysed.constants`: T = 298.15 K (25 degC) and the relative
permittivity of water at 25 degC, eps_r = 78.36 (Malmberg & Maryott 1956); fundamental
constants are exact SI-2019 values (CODATA 2018 for eps0).
"""

from __future__ import annotations

import numpy as np

from claysed import constants
from claysed.errors import ConfigError

__all__ = ["ionic_strength", "debye_length", "inverse_debye_length", "thermal_voltage"]


def _positive(name, value, unit):
    arr = np.asarray(value, dtype=np.float64)
    if not np.all(np.isfinite(arr)) or np.any(arr <= 0.0):
        raise ConfigError(f"{name} must be finite and > 0 {unit}, got {value!r}")
    return arr


def _result(value):
    return float(value) if np.ndim(value) == 0 else value


def ionic_strength(concentrations, valences):
    """Ionic strength I = 1/2 sum_i c_i z_i^2 (mol/L); Lu et al. (2008) Eq. 7.

    Parameters
    ----------
    concentrations : sequence of float
        Molar concentration c_i of each ion species (mol/L), >= 0.
    valences : sequence of int
        Valence z_i of each species (1), any sign, same length as ``concentrations``.

    Returns
    -------
    float
        Ionic strength (mol/L).  For a 1:1 salt at concentration c, I = c.

    Examples
    --------
    >>> ionic_strength([0.01, 0.01], [1, -1])  # 10 mM NaCl
    0.01
    >>> ionic_strength([0.01, 0.02], [2, -1])  # 10 mM CaCl2
    0.03
    """
    c = np.atleast_1d(np.asarray(concentrations, dtype=np.float64))
    z = np.atleast_1d(np.asarray(valences, dtype=np.float64))
    if c.shape != z.shape:
        raise ConfigError(
            f"concentrations and valences must have the same length, got {c.size} and {z.size}"
        )
    if not np.all(np.isfinite(c)) or np.any(c < 0.0):
        raise ConfigError(f"concentrations must be finite and >= 0 mol/L, got {concentrations!r}")
    if not np.all(np.isfinite(z)):
        raise ConfigError(f"valences must be finite, got {valences!r}")
    return float(0.5 * np.sum(c * z * z))


def thermal_voltage(temperature=constants.TEMPERATURE):
    """Thermal voltage kT/e (V): 25.69 mV at 298.15 K.

    Parameters
    ----------
    temperature : array_like
        Temperature T (K), > 0.
    """
    temperature = _positive("temperature", temperature, "K")
    return _result(constants.BOLTZMANN * temperature / constants.ELEMENTARY_CHARGE)


def inverse_debye_length(
    ionic_strength,
    temperature=constants.TEMPERATURE,
    relative_permittivity=constants.WATER_RELATIVE_PERMITTIVITY,
):
    """Debye-Hueckel screening parameter kappa (1/m), the inverse of :func:`debye_length`."""
    return _result(1.0 / np.asarray(debye_length(ionic_strength, temperature, relative_permittivity)))


def debye_length(
    ionic_strength,
    temperature=constants.TEMPERATURE,
    relative_permittivity=constants.WATER_RELATIVE_PERMITTIVITY,
):
    """Debye length 1/kappa = sqrt(eps0 eps_r k T / (2 N_A e^2 * 1000 I)) (m).

    Valid for any electrolyte once its ionic strength is known (kappa^2 = e^2 sum n_i z_i^2
    / (eps k T) and sum n_i z_i^2 = 2000 N_A I); for a 1:1 salt pass its molar
    concentration.  At 25 degC in water this is 0.304/sqrt(I) nm (I in mol/L): 9.61, 3.04,
    0.961, 0.304 nm at 0.001, 0.01, 0.1, 1 M (Israelachvili 2011, Eq. 14.37).

    Parameters
    ----------
    ionic_strength : array_like
        Ionic strength I (mol/L), > 0; see :func:`ionic_strength`.
    temperature : array_like
        Temperature T (K), > 0; default 298.15 K.
    relative_permittivity : array_like
        Relative permittivity of water eps_r (1), > 0; default 78.36 (25 degC).

    Returns
    -------
    float or ndarray
        Debye length (m).
    """
    strength = _positive("ionic_strength", ionic_strength, "mol/L")
    temperature = _positive("temperature", temperature, "K")
    eps_r = _positive("relative_permittivity", relative_permittivity, "")
    number_density_term = 2.0 * constants.AVOGADRO * constants.ELEMENTARY_CHARGE**2 * 1000.0
    value = np.sqrt(
        constants.VACUUM_PERMITTIVITY * eps_r * constants.BOLTZMANN * temperature
        / (number_density_term * strength)
    )
    return _result(value)


# The largest ionic strength any claysed input accepts (mol/L), and why.  The Debye length
# 0.304/sqrt(I) nm is 0.14 nm at 5 mol/L: below the size of a hydrated ion, where the
# continuum (Poisson-Boltzmann) double layer behind every DLVO law here has no meaning.
MAX_IONIC_STRENGTH = 5.0
MAX_IONIC_STRENGTH_REASON = (
    "above 5 mol/L the model is not valid: the Debye length (0.14 nm at 5 mol/L) is below "
    "the size of a hydrated ion, so the continuum double layer of the DLVO laws does not hold"
)
