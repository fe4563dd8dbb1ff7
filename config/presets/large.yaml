# Preset "large": the brownian preset's physics (the paper's forces, Brownian motion on) at
# 100,000 particles, one condition and one seed, for clusters and the SLURM profile.
#   snakemake --cores 2 --configfile config/presets/large.yaml            -> results/presets/large/
#   snakemake --workflow-profile workflow/profiles/slurm --configfile config/presets/large.yaml
# The box follows from the area fraction (0.1): 100,000 particles of 0.05-1 um fill about
# 370 x 740 um.  The step is 1e-4 s with the inner gap fixed at 100 nm: at a fixed inner
# gap the aggregation statistics at 1e-4 s equal those at 1e-5 s within 2.7 standard errors
# at 1 mM, 10 mM and 1 M (docs/engine.md, "Convergence with the step", "At a fixed inner
# gap"; benchmarks/brownian_step_convergence.py --inner-gap 1e-7).  The inner gap is a
# parameter of the model: compare this run with others at the same 100 nm.
# What one job asks for (resources.simulate), from benchmarks/large_run.py (2-core AMD
# EPYC VMs, idle): the whole 7 s run took 29.7 min of wall time on 2 threads on 2026-12-21
# and 20.9 min on 2026-12-22 (docs/engine.md, "Scale"); runtime 90 leaves a margin for a
# slower machine.  Memory: on 2026-12-22 the whole run peaked at 1.1 kB per particle above
# the compiled process (~110 MB over its ~300 MB; 3.9 kB before the pair cache was bounded
# and the writer's chunk cache turned off): mem_mb 3000 leaves a wide margin.
preset: large
preset_note: >-
  Brownian motion on (as the brownian preset), 100,000 particles at 1 mM / 50 mV, one seed:
  aggregate statistics from many more aggregates than 700 particles give.

simulation:
  physics:
    brownian: true
    hamaker_constant: 3.1e-20
    double_layer_model: hhf
    van_der_waals_model: hamaker
  particles:
    num_particles: 100000
  numerics:
    duration: 7.0
    brownian_time_step: 1.0e-4
    brownian_inner_gap: 1.0e-7
    # a larger skin than the default 0.2 um: the smallest particles move ~40 nm per step,
    # and the list is rebuilt when any particle has moved half the skin (every ~14 steps)
    neighbour_skin: 1.2e-6

sweeps:
  mode: paper
  ionic_strength:
    values: [0.001]
    surface_potential: 0.05
  surface_potential:
    values: [0.05]
    ionic_strength: 0.001
  sensitivity:  # none: each would be another 1e5-particle run
    ionic_strength: 0.001
    surface_potential: 0.05
    parameters: []

seeds: [1]

resources:
  simulate:
    threads: 2
    mem_mb: 3000
    runtime: 90

figures:
  figure5:
    ionic_strength: [0.001]
    surface_potential: 0.05
