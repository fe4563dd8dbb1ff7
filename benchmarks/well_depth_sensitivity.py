"""How much the well rule's depth n decides: the share of particles in aggregates at the
last frame of every run of a finished study, under the gap rule and the well rule at
several n.  Prints a table; asserts nothing.

    .venv/bin/python benchmarks/well_depth_sensitivity.py [results] [--depths 3 5 10 20 50 100]
"""

import argparse
from pathlib import Path

import numpy as np
import pandas as pd

from claysed.analysis import read_trajectory
from claysed.analysis.clusters import components
from claysed.analysis.energy import PairPhysics, pair_energies
from claysed.analysis.io import _attr, particle_potentials

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("results", nargs="?", default="results")
parser.add_argument("--depths", nargs="+", type=float, default=[3, 5, 10, 20, 50, 100])
args = parser.parse_args()
rows = []
for path in sorted(Path(args.results, "runs").glob("*/*/seed=*/trajectory.nc")):
    ds = read_trajectory(path)
    x, y, r = ds["x"].to_numpy()[-1], ds["y"].to_numpy()[-1], ds["radius"].to_numpy()
    pairs, gaps, energy = pair_energies(x, y, r, particle_potentials(ds), float(_attr(ds, "box_width")),
                                        bool(int(_attr(ds, "periodic_x"))), PairPhysics.from_attrs(ds.attrs))
    row = {"ionic_strength": float(_attr(ds, "ionic_strength")),
           "surface_potential": float(_attr(ds, "surface_potential"))}

    def share(bonds):
        counts = np.bincount(components(r.size, bonds))
        return counts[counts >= 2].sum() / r.size

    row["gap < 10 Å"] = share(pairs[gaps < 1e-9])
    for n in args.depths:
        row[f"U < -{n:g} kT"] = share(pairs[energy < -n])
    rows.append(row)
table = pd.DataFrame(rows).groupby(["ionic_strength", "surface_potential"]).mean()
print("share of particles in aggregates (>= 2), last frame, mean over seeds")
print(table.round(3).to_string())
