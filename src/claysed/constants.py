"""Physical constants and default material parameters, all in SI units.

Fundamental constants are the exact SI-2019 / CODATA 2018 values.  Material defaults are
the values `docs/physics-notes.md` and docs/physics.md use; each carries its source.
"""

# --- fundamental constants (exact in SI since 2019) ---------------------------------
ELEMENTARY_CHARGE = 1.602176634e-19  # C
BOLTZMANN = 1.380649e-23  # J/K
AVOGADRO = 6.02214076e23  # 1/mol
# CODATA 2018 recommended value of the vacuum electric permittivity
VACUUM_PERMITTIVITY = 8.8541878128e-12  # F/m
STANDARD_GRAVITY = 9.80665  # m/s^2 (CGPM 1901, exact)

# --- water at 25 degC -------------------------------------------------------------
TEMPERATURE = 298.15  # K (25 degC)
# Relative permittivity of water at 25 degC: Malmberg & Maryott (1956), J. Res. NBS 56:1.
WATER_RELATIVE_PERMITTIVITY = 78.36  # 1
# Dynamic viscosity of water at 25 degC: IAPWS 2008 formulation, 0.8900 mPa s.
WATER_VISCOSITY = 0.890e-3  # Pa s
# Density of water at 25 degC: 997.05 kg/m^3 (Kell 1975), rounded.
WATER_DENSITY = 997.0  # kg/m^3

# --- kaolinite --------------------------------------------------------------------
# Specific gravity of kaolinite G_s ~ 2.60-2.68 (Mitchell & Soga 2005, Table 3.7);
# 2.65 is the conventional value for Georgia kaolinite.
KAOLINITE_DENSITY = 2650.0  # kg/m^3
# Hamaker constant of kaolinite-water-kaolinite, Lu et al. (2008) Table I.
KAOLINITE_HAMAKER = 3.1e-20  # J
# Kaolinite-water-kaolinite Hamaker constant fitted to the aggregation kinetics of
# kaolinite KGa-2 (< 0.2 um, pH 9.5, NaCl; fast rate and critical coagulation concentration
# 0.085 M): (4.7 +/- 0.2)e-20 J, Berka M. & Rice J.A. (2004), Langmuir 20:6142.
KAOLINITE_HAMAKER_BERKA_RICE = 4.7e-20  # J
# Named values accepted by physics.hamaker_constant (claysed.forces.hamaker_constant_value).
HAMAKER_CONSTANTS = {
    "lu2008": KAOLINITE_HAMAKER,
    "berka_rice_2004": KAOLINITE_HAMAKER_BERKA_RICE,
}
