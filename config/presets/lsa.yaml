# Preset "lsa": an interpretation.  The paper's values (Table I and the text, as in
# literal.yaml), but the double layer from the linear superposition approximation (LSA)
# with renormalised potentials, U = 64 pi eps a (kT/e)^2 tanh(e psi1/4kT) tanh(e psi2/4kT)
# exp(-kappa d) (Gregory J. 1975, J. Colloid Interface Sci. 51:44; docs/physics.md).
#   snakemake --cores 2 --configfile config/presets/lsa.yaml      -> results/presets/lsa/
# Why: Eq. 1 (either sign) is linearised Poisson-Boltzmann, valid below ~25 mV; at the
# paper's 50-250 mV the nonlinear double layer saturates, which LSA captures: its effective
# potential 4kT/e tanh(e psi/4kT) is 46 mV at 50 mV and tends to 4kT/e = 103 mV above it.
# LSA holds for kappa d >~ 1 (at 1 M, d >~ 0.3 nm).  No value of the paper is changed.
# Not used, and why: the other reading in docs/physics-notes.md, psi as a zeta potential of
# tens of mV falling with ionic strength, needs measured kaolinite zeta potentials against
# NaCl concentration; no source whose numbers we could read and cite with confidence was
# found (electrophoresis studies exist, e.g. Alkan, Demirbas & Dogan 2005, Microporous
# Mesoporous Mater. 83:51, but their figure values are not in any text available here), so
# no such preset is shipped rather than one with invented numbers.
preset: lsa
preset_note: >-
  Interpretation: the paper's values with the double layer of the linear superposition
  approximation (Gregory 1975), which saturates at 4kT/e = 103 mV; Eq. 2 corrected.

force_study:
  double_layer_model: lsa
  van_der_waals_model: hamaker

simulation:
  physics:
    hamaker_constant: 3.1e-20
    double_layer_model: lsa
    van_der_waals_model: hamaker
    double_layer_prefactor_scale: 1.0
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
