"""The DEM engine: overdamped rigid-cluster dynamics with DLVO pair forces.

* :mod:`claysed.engine.config`  -- the validated parameters of one run
* :mod:`claysed.engine.initial` -- particle sizes and starting positions
* :mod:`claysed.engine.state`   -- named records of the kernels (Params, Bodies, Rigid, Work),
  built from a RunConfig in one place
* :mod:`claysed.engine.heun`    -- the deterministic integrator (adaptive Heun; ``advance``)
* :mod:`claysed.engine.euler`   -- fixed-step explicit Euler (diagnostic mode)
* :mod:`claysed.engine.neighbours` -- cell list, half Verlet list and its transpose
* :mod:`claysed.engine.pairs`   -- the chunked pair-force loop
* :mod:`claysed.engine.laws`    -- the run's pair law (claysed.forces.kernels with Params)
* :mod:`claysed.engine.clusters` -- rigid clusters: drag geometry, velocities, moves, merges
* :mod:`claysed.engine.bonds`   -- capture and bond rules, deposition on the floor
* :mod:`claysed.engine.walls`   -- gravity minus buoyancy, hard walls
* :mod:`claysed.engine.faults`  -- status codes and the checks that raise them
* :mod:`claysed.engine.run`     -- the driver: frames, progress, checkpoints
* :mod:`claysed.engine.output`  -- the netCDF trajectory file

The numerical method and its parameters are described in docs/engine.md.
"""

from claysed.engine.config import RunConfig, load_config
from claysed.engine.run import Trajectory, simulate

__all__ = ["RunConfig", "Trajectory", "load_config", "simulate"]
