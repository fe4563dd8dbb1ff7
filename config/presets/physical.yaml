# Preset "physical": physically standard forces for kaolinite in water, not the paper's
# choices.  An interpretation; every change has its source in docs/physics.md.
#   snakemake --cores 2 --configfile config/presets/physical.yaml  -> results/presets/physical/
#   double layer ........ lsa: linear superposition with tanh-renormalised potentials
#                         (Gregory 1975), which saturates at 4kT/e at the paper's 50-250 mV
#   van der Waals ....... retarded: exact Hamaker law with Gregory's (1981) retardation factor,
#                         lambda = 100 nm
#   Hamaker constant .... berka_rice_2004 = 4.7e-20 J, fitted to kaolinite KGa-2 aggregation
#                         kinetics (Berka & Rice 2004, Langmuir 20:6142), not Table I's 3.1e-20
#   Brownian motion ..... on (docs/engine.md, "Brownian mode"), dt = 1e-5 s
# Pair lubrication (Honig factor) and cluster hydrodynamics beyond free draining are added
# to this preset by the hydrodynamics work (issue 16, part B) when it is merged; their keys
# are not set here.
# Grid: the paper's sweeps, less the points Brownian mode refuses before any job (a well
# inside the barrier's inner zone that traps a pair for more than 1 % of the run needs
# reversible bonds, not implemented yet; docs/engine.md).  With these forces at
# dt = 1e-5 s, on the 2026-12-15 main, it refuses 0.1 M at 50 mV and 1 M at 150, 200 and
# 250 mV (checked by tests/test_reproduction.py with the engine's own preflight).  So the
# ionic-strength sweep at 50 mV keeps 0.001, 0.01 and 1 M, and the potential sweep at 1 M
# keeps 50 and 100 mV.  Restore the paper's sweeps once that limit is lifted.
preset: physical
preset_note: >-
  Physically standard forces: LSA double layer, retarded van der Waals (Gregory 1981),
  Hamaker constant 4.7e-20 J (Berka & Rice 2004), Brownian motion; lubrication and cluster
  hydrodynamics to be added by issue 16 part B.

force_study:
  double_layer_model: lsa
  van_der_waals_model: retarded
  grid:
    hamaker_constant: 4.7e-20

simulation:
  physics:
    brownian: true
    hamaker_constant: berka_rice_2004
    double_layer_model: lsa
    van_der_waals_model: retarded
    double_layer_prefactor_scale: 1.0
  particles:
    num_particles: 700
    diameter_min: 5.0e-8
    diameter_max: 1.0e-6
  numerics:
    duration: 7.0
    brownian_time_step: 1.0e-5
    brownian_inner_gap: null

sweeps:
  mode: paper
  ionic_strength:
    values: [0.001, 0.01, 1.0]
    surface_potential: 0.05
  surface_potential:
    values: [0.05, 0.10]
    ionic_strength: 1.0
