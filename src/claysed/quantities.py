"""One table of names, units and long names for every physical quantity claysed writes.

The same name is the config key, the dataclass field, the Snakemake wildcard, the netCDF
variable or attribute, the pandas column and the seaborn ``hue``.  Units and long names
live only here; axis labels are built from this table with :func:`label`.
"""

from __future__ import annotations

# name -> (units, long_name, display unit, factor from SI to the display unit)
QUANTITIES: dict[str, tuple[str, str, str, float]] = {
    "ionic_strength": ("mol/L", "ionic strength", "mol/L", 1.0),
    "surface_potential": ("V", "surface potential", "mV", 1e3),
    "debye_length": ("m", "Debye length", "nm", 1e9),
    "hamaker_constant": ("J", "Hamaker constant", "J", 1.0),
    "temperature": ("K", "temperature", "K", 1.0),
    "relative_permittivity": ("1", "relative permittivity of water", "1", 1.0),
    "viscosity": ("Pa s", "dynamic viscosity of water", "mPa s", 1e3),
    "water_density": ("kg m-3", "density of water", "g/cm³", 1e-3),
    "solid_density": ("kg m-3", "density of kaolinite", "g/cm³", 1e-3),
    "gravity": ("m s-2", "gravitational acceleration", "m/s²", 1.0),
    "gap": ("m", "surface-to-surface gap", "Å", 1e10),
    "radius": ("m", "particle radius", "µm", 1e6),
    "diameter": ("m", "particle diameter", "µm", 1e6),
    "force": ("N", "force (positive = repulsive)", "nN", 1e9),
    "energy": ("J", "interaction energy", "kT", None),  # display factor depends on T
    "time": ("s", "time", "s", 1.0),
    "x": ("m", "horizontal position of particle centre", "µm", 1e6),
    "y": ("m", "height of particle centre above the floor", "µm", 1e6),
    "aggregate_size": ("m", "aggregate diameter (fitted circle)", "µm", 1e6),
    "aggregate_density": ("kg m-3", "aggregate bulk density (solid + pore water)", "g/cm³", 1e-3),
    "settling_velocity": ("m s-1", "settling velocity", "µm/s", 1e6),
    "area_fraction": ("1", "solid area fraction of the discs", "1", 1.0),
}


def units(name: str) -> str:
    """SI units string (CF/UDUNITS style) of quantity ``name``."""
    return QUANTITIES[name][0]


def long_name(name: str) -> str:
    """Human-readable name of quantity ``name``."""
    return QUANTITIES[name][1]


def attrs(name: str) -> dict[str, str]:
    """``{"units": ..., "long_name": ...}`` for an xarray variable or attribute."""
    return {"units": units(name), "long_name": long_name(name)}


def display_factor(name: str) -> float:
    """Multiply an SI value of ``name`` by this to get it in its display unit."""
    factor = QUANTITIES[name][3]
    if factor is None:
        raise KeyError(f"{name!r} has no fixed display factor")
    return factor


def label(name: str) -> str:
    """Axis label "long name [display unit]" for quantity ``name``."""
    _, long, display, _ = QUANTITIES[name]
    return f"{long} [{display}]"
