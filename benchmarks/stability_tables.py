"""Print the numbers docs/physics.md quotes for retarded van der Waals, the stability ratio
and the CCC (issue 16).  Runs in ~30 s; prints, never asserts.

    .venv/bin/python benchmarks/stability_tables.py
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from claysed import forces
from claysed.analysis import stability as st
from claysed.engine import load_config

pd.set_option("display.width", 200)
A = 3.1e-20
PAIRS = [(0.5e-6, 0.5e-6), (0.5e-6, 25e-9)]


def physics(**kw):
    return st.pair_physics(load_config({"physics": kw}))


def main():
    gaps = np.array([1e-9, 1e-8, 5e-8, 1e-7, 5e-7, 1e-6])
    print("gaps [m]:", gaps)
    for r in (0.5e-6, 25e-9):
        exact = forces.van_der_waals_force(gaps, r, r, A)
        ratio = forces.van_der_waals_force(gaps, r, r, A, "retarded") / exact
        gregory = -A * (r / 2) / (6 * gaps**2) / (1 + 5.32 * gaps / 1e-7)
        print(f"radius {r:g} m: retarded / unretarded {np.round(ratio, 4)}; "
              f"Gregory's Derjaguin form / unretarded exact {np.round(gregory / exact, 3)}")
    laws = {"default (hhf, hamaker, 3.1e-20 J)": physics(),
            "physical (lsa, retarded, 4.7e-20 J)": physics(double_layer_model="lsa", van_der_waals_model="retarded",
                                                          hamaker_constant="berka_rice_2004")}
    for name, ph in laws.items():
        table = st.stability_map(ph, [0.001, 0.01, 0.1, 1.0], [0.05, 0.1, 0.25], PAIRS)
        print(f"\nlog10 W, {name}:")
        print(table.pivot_table(index=["lubrication", "radius2", "surface_potential"], columns="ionic_strength",
                                values="log10_stability_ratio").round(3).to_string())
    for dl, vdw, a, pairs in [("lsa", "hamaker", 3.1e-20, [(1e-4, 1e-4)] + PAIRS), ("hhf", "hamaker", 3.1e-20, PAIRS),
                              ("lsa", "retarded", 4.7e-20, PAIRS)]:
        ph = physics(double_layer_model=dl, van_der_waals_model=vdw, hamaker_constant=a)
        print(f"\nCCC [mol/L], {dl}, {vdw}, A = {a:g} J:")
        ccc = st.ccc_table(ph, [0.02, 0.03, 0.05, 0.1, 0.25], pairs)
        print(ccc[["surface_potential", "radius1", "radius2", "critical_coagulation_concentration",
                   "ccc_closed_form"]].to_string(index=False))
    for dl, vdw in [("hhf", "hamaker"), ("lsa", "retarded")]:
        print(f"\npotential [V] for a CCC of {st.BERKA_RICE_CCC} M, {dl}, {vdw}:")
        table = st.potential_table(physics(double_layer_model=dl, van_der_waals_model=vdw), [3.1e-20, 4.7e-20], PAIRS)
        print(table[["hamaker_constant", "radius1", "radius2", "surface_potential",
                     "surface_potential_closed_form"]].to_string(index=False))


if __name__ == "__main__":
    main()
