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
    "log10_stability_ratio": ("1", "log10 of the Fuchs stability ratio W", "1", 1.0),
    "critical_coagulation_concentration": ("mol/L", "critical coagulation concentration", "mol/L", 1.0),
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


# SI unit -> units a value of it is often typed in by mistake: (name, size in the SI unit,
# offset).  Used only to suggest what a refused value most likely meant.
LIKELY_SLIPS: dict[str, tuple[tuple[str, float, float], ...]] = {
    "V": (("mV", 1e-3, 0.0),),
    "mol/L": (("mM", 1e-3, 0.0),),
    "m": (("µm", 1e-6, 0.0), ("nm", 1e-9, 0.0), ("Å", 1e-10, 0.0)),
    "s": (("ms", 1e-3, 0.0),),
    "kg m-3": (("g/cm³", 1e3, 0.0),),
    "Pa s": (("mPa s", 1e-3, 0.0),),
    "K": (("°C", 1.0, 273.15),),
}


def likely_meant(value: float, unit: str, fits) -> str:
    """What a value refused as out of range most likely meant, or "".

    ``fits(x) -> bool`` tells whether ``x`` (in ``unit``) lies in the allowed range.  Every
    unit of :data:`LIKELY_SLIPS` that turns ``value`` into an allowed value is named:
    ``likely_meant(50, "V", ...)`` is "50 looks like mV: write 0.05 (V)",
    ``likely_meant(6, "m", ...)`` for a range up to 1e-8 m is
    "6 looks like nm or Å: write 6e-09 or 6e-10 (m)".
    """
    try:
        value = float(value)
    except (TypeError, ValueError, OverflowError):
        return ""
    names, writes = [], []
    for name, size, offset in LIKELY_SLIPS.get(unit, ()):
        converted = float(f"{value * size + offset:.12g}")
        if fits(converted):
            names.append(name)
            writes.append(f"{converted:g}")
    if not names:
        return ""
    return f"{value:g} looks like {' or '.join(names)}: write {' or '.join(writes)} ({unit})"
