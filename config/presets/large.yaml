# Preset "large": the brownian preset's physics (the paper's forces, Brownian motion on) at
# 100,000 particles, one condition and one seed, for clusters and the SLURM profile.
#   snakemake --cores 2 --configfile config/presets/large.yaml            -> results/presets/large/
#   snakemake --workflow-profile workflow/profiles/slurm --configfile config/presets/large.yaml
# The box follows from the area fraction (0.1): 100,000 particles of 0.05-1 um fill about
# 370 x 740 um.  Why one condition: 1 mM / 50 mV is
# the study's point Brownian mode accepts at the validated step 1e-5 s (inner gap 71 nm).
# What one job asks for (resources.simulate), from benchmarks/scale.py (2026-12-15, under
# load 5 on 2 cores): 250 ns of CPU per particle-step at N = 1e5, so 7 s = 700,000 steps
# is ~290 CPU-min on one thread; 2 threads speed up only the pair loop (docs/engine.md,
# "Scale").  Memory: ~430-590 B per particle besides the frames, plus 71 stored frames of
# 25 B per particle (178 MB) and the netCDF write: mem_mb 3000 leaves a margin.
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
    brownian_time_step: 1.0e-5
    brownian_inner_gap: null
    # a larger skin than the default 0.2 um: the smallest particles move ~14 nm per step,
    # and the list is rebuilt when any particle has moved half the skin
    neighbour_skin: 6.0e-7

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
    runtime: 600

figures:
  figure5:
    ionic_strength: [0.001]
    surface_potential: 0.05
