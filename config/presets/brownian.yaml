# Preset "brownian": the paper's forces and parameters (as literal_hhf.yaml: HHF at
# constant potential, exact Hamaker, A = 3.1e-20 J, 700 particles of 0.05-1 um, 7 s) with
# Brownian motion on (docs/engine.md, "Brownian mode").
#   snakemake --cores 2 --configfile config/presets/brownian.yaml  -> results/presets/brownian/
# What changed from the deterministic model: every cluster diffuses at 298.15 K with its
# own free-draining drag; the barrier and the primary minimum are crossed by the exact
# radial splitting probability below an automatic inner gap; no secondary-bond rule (a
# resolved secondary well holds a pair by its forces alone).
# The grid is a subset of the paper's: Brownian mode refuses, before any job, conditions
# with a potential well inside the inner gap that traps a pair for more than 1 % of the run
# (it would need reversible bonds, not implemented yet): at dt = 1e-5 s that is
# 0.01 M / 50 mV, every 0.1 M point and 1 M at >= 100 mV.  So the ionic-strength sweep at
# 50 mV keeps 0.001 and 1 M, and the potential sweep runs at 0.001 M.
preset: brownian
preset_note: >-
  Brownian motion on (Euler-Maruyama of rigid clusters, barrier crossed by the radial
  splitting probability); the paper's forces; grid limited to the conditions the method
  accepts (0.001 and 1 M at 50 mV; 50-250 mV at 0.001 M).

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
    values: [0.001, 1.0]
    surface_potential: 0.05
  surface_potential:
    values: [0.05, 0.10, 0.25]
    ionic_strength: 0.001

figures:
  figure5:
    ionic_strength: [0.001, 1.0]
    surface_potential: 0.05
