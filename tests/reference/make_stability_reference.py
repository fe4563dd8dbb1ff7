"""Make tests/reference/stability_reference.csv: Fuchs stability ratios computed another way.

claysed.analysis.stability integrates in t = ln h with graded composite Gauss-Legendre
panels and the energy of claysed.analysis.energy.pair_energy.  This script shares neither:

* the energy is claysed.forces.net_energy (the validated NumPy edge of the force kernels,
  itself checked against 50-digit mpmath in tests/reference/forces_reference.csv), shifted
  here to zero at the engine's interaction cut-off (1 µm) as the engine's force implies;
* the Honig factor is typed here from Honig, Roebersen & Wiersema (1971) Eq. 20,
  β = (6u² + 13u + 2)/(6u² + 4u), u = h/a_h, a_h = 2 r1 r2/(r1 + r2);
* the integral is scipy.integrate.quad in the centre distance r itself (not ln h), split at
  the barrier r_b found here by a dense grid and scipy's bounded scalar minimiser, in three
  parts [r_c, r_b], [r_b, r_c + cut-off], [r_c + cut-off, ∞) (quad's infinite-range
  transform), each with epsrel = 1e-12, after factoring out e^{U_b/kT}:

      log10 W = (U_b/kT + ln(r_c ∫ β e^{(U - U_b)/kT} / r² dr)) / ln 10,

  r_c = r1 + r2 + born_gap.

Rerun (from the repository root; a few seconds) and commit the CSV:

    .venv/bin/python tests/reference/make_stability_reference.py

Columns: double_layer_model, van_der_waals_model, hamaker_constant [J], ionic_strength
[mol/L], surface_potential [V] (both spheres), radius1, radius2 [m], lubrication (0/1),
log10_stability_ratio [1], quad_error (quad's summed absolute error estimate relative to the
integral).  Born gap 6e-10 m, stiffness 100 N/m, 298.15 K, eps_r 78.36, cut-off 1e-6 m.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
from scipy import integrate, optimize

from claysed import constants, electrolyte, forces

OUT = Path(__file__).resolve().parent / "stability_reference.csv"
BORN_GAP, CUTOFF = 6e-10, 1e-6
KT = constants.BOLTZMANN * constants.TEMPERATURE

# (double layer, van der Waals, Hamaker [J]) x (I [mol/L], psi [V]) x radii x lubrication
LAWS = [("hhf", "hamaker", 3.1e-20), ("lsa", "retarded", 4.7e-20)]
POINTS = [(0.001, 0.05), (0.1, 0.05), (1.0, 0.05), (1.0, 0.1), (0.01, 0.25)]
RADII = [(0.5e-6, 0.5e-6), (0.5e-6, 0.025e-6)]


def energy_kT(h, r1, r2, psi, debye, law):
    dl, vdw, hamaker = law

    def raw(g):
        return forces.net_energy(g, r1, r2, psi, psi, debye, hamaker, dl, vdw, BORN_GAP, 100.0)

    return 0.0 if h >= CUTOFF else float(raw(h) - raw(CUTOFF)) / KT


def honig(h, r1, r2):
    u = h / (2 * r1 * r2 / (r1 + r2))
    return (6 * u * u + 13 * u + 2) / (6 * u * u + 4 * u)


def log10_w(r1, r2, strength, psi, law, lubrication):
    debye = float(electrolyte.debye_length(strength))
    r_c = r1 + r2 + BORN_GAP
    grid = np.geomspace(BORN_GAP, CUTOFF, 4000)
    values = np.array([energy_kT(h, r1, r2, psi, debye, law) for h in grid])
    i = int(np.argmax(values))
    h_b, u_b = grid[i], values[i]
    if 0 < i < grid.size - 1:
        res = optimize.minimize_scalar(lambda h: -energy_kT(h, r1, r2, psi, debye, law),
                                       bounds=(grid[i - 1], grid[i + 1]), method="bounded",
                                       options={"xatol": 1e-16})
        if -res.fun > u_b:
            h_b, u_b = res.x, -res.fun
    u_b = max(u_b, 0.0)  # no barrier: the largest value is U = 0 beyond the cut-off

    def integrand(r):
        h = r - r1 - r2
        beta = honig(h, r1, r2) if lubrication else 1.0
        return beta * math.exp(energy_kT(h, r1, r2, psi, debye, law) - u_b) / (r * r)

    # breakpoints: the barrier, h_b -/+ 1, 4, 16, 64 of its width (1/sqrt of the curvature
    # of U/kT in h, by a central difference), the cut-off and infinity
    step = 1e-4 * h_b
    curvature = -(energy_kT(h_b - step, r1, r2, psi, debye, law) - 2 * energy_kT(h_b, r1, r2, psi, debye, law)
                  + energy_kT(h_b + step, r1, r2, psi, debye, law)) / step**2
    width = 1.0 / math.sqrt(curvature) if curvature > 0 else 0.1 * h_b
    gaps = sorted({h for h in [BORN_GAP, h_b, CUTOFF] + [h_b + k * width for k in (-64, -16, -4, -1, 1, 4, 16, 64)]
                   if BORN_GAP <= h <= CUTOFF})
    edges = [r1 + r2 + h for h in gaps]
    edges[0] = r_c
    parts = list(zip(edges[:-1], edges[1:])) + [(edges[-1], math.inf)]
    total, error = 0.0, 0.0
    for lo, hi in parts:
        if hi <= lo:
            continue
        value, err = integrate.quad(integrand, lo, hi, epsabs=0.0, epsrel=1e-12, limit=2000)
        total, error = total + value, error + err
    return (u_b + math.log(r_c * total)) / math.log(10), error / total


def main():
    rows = []
    for law in LAWS:
        for strength, psi in POINTS:
            for r1, r2 in RADII:
                for lubrication in (0, 1):
                    value, error = log10_w(r1, r2, strength, psi, law, lubrication)
                    rows.append([law[0], law[1], f"{law[2]:.3g}", f"{strength:g}", f"{psi:g}", f"{r1:g}",
                                 f"{r2:g}", lubrication, f"{value:.12g}", f"{error:.2g}"])
    with OUT.open("w", newline="") as handle:
        handle.write("# made by tests/reference/make_stability_reference.py (scipy quad in r; see its docstring)\n")
        writer = csv.writer(handle)
        writer.writerow(["double_layer_model", "van_der_waals_model", "hamaker_constant", "ionic_strength",
                         "surface_potential", "radius1", "radius2", "lubrication", "log10_stability_ratio",
                         "quad_error"])
        writer.writerows(rows)
    print(f"wrote {len(rows)} rows to {OUT}")


if __name__ == "__main__":
    main()
