# Preset "brownian": the paper's forces and parameters (as literal_hhf.yaml: HHF at
# constant potential, exact Hamaker, A = 3.1e-20 J, 700 particles of 0.05-1 um, 7 s) with
# Brownian motion on (docs/engine.md, "Brownian mode").
#   snakemake --cores 2 --configfile config/presets/brownian.yaml  -> results/presets/brownian/
# What changed from the deterministic model: every cluster diffuses at 298.15 K with its
# own free-draining drag; the barrier and the primary minimum are crossed by the exact
# radial splitting probability below an automatic inner gap; a secondary well inside that
# gap (0.01-1 M) holds a pair by a reversible trap bond for an exponential time of the
# exit-time quadrature's mean; no secondary-bond rule (a resolved secondary well holds a
# pair by its forces alone).
# The grid is the study's (0.001-1 M at 50 mV; 50, 100 and 250 mV at 1 M), without the
# sensitivity sweep (18 Brownian runs of 7 s).
preset: brownian
preset_note: >-
  Brownian motion on (Euler-Maruyama of rigid clusters, barrier crossed by the radial
  splitting probability, wells inside the inner gap held by reversible trap bonds); the
  paper's forces; the study's grid at 50, 100 and 250 mV.

simulation:
  physics:
    brownian: true
    hamaker_constant: 3.1e-20
    double_layer_model: hhf
    van_der_waals_model: hamaker
  numerics:
    duration: 7.0
    brownian_time_step: 1.0e-5
    brownian_inner_gap: null

sweeps:
  mode: paper
  ionic_strength:
    values: [0.001, 0.01, 0.1, 1.0]
    surface_potential: 0.05
  surface_potential:
    values: [0.05, 0.10, 0.25]
    ionic_strength: 1.0
  sensitivity:
    ionic_strength: 1.0
    surface_potential: 0.05
    parameters: []
