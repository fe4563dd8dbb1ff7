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
#   lubrication ......... honig: the Honig, Roebersen & Wiersema (1971) factor along each
#                         pair's line of centres (docs/engine.md, "Hydrodynamics beyond free
#                         draining")
#   cluster drag ........ kirkwood_riseman: Rotne-Prager-Yamakawa interactions within each
#                         rigid cluster
# Grid: the paper's two sweeps (8 points x 3 seeds = 24 Brownian runs of 7 s), without the
# sensitivity sweep.  Brownian mode's preflight accepts every point with these forces
# (wells inside the inner gap are held by its reversible trap bonds; checked by
# tests/test_reproduction.py).
preset: physical
preset_note: >-
  Physically standard forces: LSA double layer, retarded van der Waals (Gregory 1981),
  Hamaker constant 4.7e-20 J (Berka & Rice 2004), Brownian motion, Honig lubrication and
  Kirkwood-Riseman cluster hydrodynamics.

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
    lubrication: honig
    cluster_hydrodynamics: kirkwood_riseman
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
    values: [0.001, 0.01, 0.1, 1.0]
    surface_potential: 0.05
  surface_potential:
    values: [0.05, 0.10, 0.15, 0.20, 0.25]
    ionic_strength: 1.0
  sensitivity:
    ionic_strength: 1.0
    surface_potential: 0.05
    parameters: []
