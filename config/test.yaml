# A tiny study for the workflow tests (tests/test_workflow*.py): 40 particles for 0.3 s at
# two grid points, one seed.  Use as  snakemake --cores 2 --configfile config/test.yaml
# (values given here replace those of config/config.yaml; the rest keep their defaults).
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

figures:
  dpi: 80
  figure5:
    ionic_strength: [0.001, 1.0]
    surface_potential: 0.05
    times: [0.0, 0.1, 0.3]
