# A tiny study for the workflow tests (tests/test_workflow*.py): 40 particles for 0.3 s at
# two grid points, one seed.  The catalog convention: run the workflow in .test/ as its
# working directory, where this is config/config.yaml:
#     snakemake --cores 2 --directory .test            (outputs in .test/results/)
# Every key left out takes its schema default (workflow/schemas/config.schema.yaml), which
# is config/config.yaml's value; it can also be layered on that file with
#     snakemake --cores 2 --configfile .test/config/config.yaml
force_study:
  num_gaps: 60
  figure4:
    num_gaps: 100
  grid:
    ionic_strength: [0.001, 1.0]
    surface_potential: [0.05, 0.25]
    diameter: [1.0e-6]
    critical_ionic_strength: [0.01, 1.0]
  born_check:
    diameter: [1.0e-6]
    born_stiffness: [100.0]
    hamaker_constant: [3.1e-20]

# one radius pair, two potentials for the CCC, no extra Hamaker constant: a few seconds
stability:
  radius_pairs: [[5.0e-7, 2.5e-8]]
  ccc_potentials: [0.03, 0.05]
  hamaker_constants: []

simulation:
  particles:
    num_particles: 40
  numerics:
    duration: 0.3
    frame_interval: 0.1

# Two points: (0.001 M, 50 mV) and (1 M, 50 mV); the potential sweep's only point is the
# shared one.
sweeps:
  mode: paper
  ionic_strength:
    values: [0.001, 1.0]
    surface_potential: 0.05
  surface_potential:
    values: [0.05]
    ionic_strength: 1.0
  # one sensitivity value at (1 M, 50 mV): one extra run
  sensitivity:
    ionic_strength: 1.0
    surface_potential: 0.05
    parameters:
      - name: domain.area_fraction
        values: [0.2]

seeds: [1]

# Figure 5 follows the grid and the run: rows 0.001 and 1 M at 50 mV, times 0, 0.1, 0.3 s.
figures:
  dpi: 80
