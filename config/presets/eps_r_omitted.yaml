# Preset "eps_r_omitted": a HYPOTHESIS ABOUT THE ORIGINAL CODE, NOT PHYSICS.
#   snakemake --cores 2 --configfile config/presets/eps_r_omitted.yaml
#   -> results/presets/eps_r_omitted/
# The guess (docs/physics-notes.md section 2): the original program multiplied the
# double-layer prefactor by eps_0 instead of eps_0 eps_r (the relative permittivity left out
# of the prefactor but kept in the Debye length), a double layer 78.36 times too weak.
# Nothing in the paper says so; it is tested because it is one way the paper's printed
# parameters could have produced its trends.  Implemented by
# physics.double_layer_prefactor_scale = 1 / 78.36 (= 1 / relative_permittivity below),
# which scales the double-layer force only, not kappa.  Everything else is literal_hhf.yaml:
# Table I and the text, Eq. 1 with the constant-potential sign the paper cites (HHF),
# Eq. 2 corrected.
preset: eps_r_omitted
preset_note: >-
  Hypothesis about the original code, not physics: the double-layer prefactor without the
  relative permittivity (scale 1/78.36), Debye length unchanged; otherwise literal_hhf.

force_study:
  double_layer_model: hhf
  van_der_waals_model: hamaker

simulation:
  physics:
    hamaker_constant: 3.1e-20
    relative_permittivity: 78.36
    double_layer_model: hhf
    van_der_waals_model: hamaker
    # 1 / 78.36
    double_layer_prefactor_scale: 0.012761613067891782
  particles:
    num_particles: 700
    diameter_min: 5.0e-8
    diameter_max: 1.0e-6
  numerics:
    duration: 7.0

sweeps:
  mode: paper
  ionic_strength:
    values: [0.001, 0.01, 0.1, 1.0]
    surface_potential: 0.05
  surface_potential:
    values: [0.05, 0.10, 0.15, 0.20, 0.25]
    ionic_strength: 1.0
