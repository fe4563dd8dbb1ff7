"""claysed against LAMMPS on the same 2-D overdamped DLVO system (issue 9).

    /root/.cache/claysed/venv-bench/bin/python benchmarks/lammps/compare.py [--quick]

Run it from an environment that has both claysed and the PyPI LAMMPS wheel
(``pip install -e '.[bench]'``); LAMMPS is run as the ``lmp`` executable under the
wheel's ``mpirun`` (MPICH), claysed in child processes of this interpreter.  Every number
it prints is measured in this invocation; nothing is asserted.  With thermal noise on in
both codes (issue 15): ``compare_brownian.py`` next to this file.

What it does (docs/benchmark-lammps.md explains the choices):

1. builds one system per N with claysed's own generator
   (``make_initial_state(load_config(...))``: uniform 0.05-1 um diameters, area fraction
   0.1, periodic sides, floor at y = 0) and bins the diameters into ``--classes`` size
   classes; every particle gets its class's diameter in *both* codes;
2. writes one LAMMPS ``pair_style table`` per pair of classes from claysed's force laws
   (``claysed.forces.net_force`` / ``net_energy``), on exactly LAMMPS's internal r^2 grid
   so the tabulated nodes are claysed's values;
3. force check: per-pair forces (LAMMPS ``compute pair/local``) against
   ``claysed.forces.net_force`` on the same pairs, and per-particle sums (LAMMPS ``dump``)
   against claysed's engine kernel ``pair_forces``, on the benchmark configuration and on a
   configuration of pairs in contact; then the displacements after the same steps;
4. fixed-step throughput: claysed ``numerics.fixed_time_step`` + ``bonding: false``
   (explicit Euler) against LAMMPS ``fix brownian`` (explicit Euler, rng none) per class,
   ``fix gravity`` with the buoyant mass, ``fix enforce2d``, a reflecting floor per class;
   serial and with 2 workers, median of ``--repeats`` alternating runs;
5. time to solution of the paper run: claysed's production method (700 particles,
   7 s) measured, against LAMMPS at its largest stable time step (measured on pairs in
   contact) times its measured cost per step.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from claysed import constants, electrolyte, forces
from claysed.engine import load_config
from claysed.engine.initial import InitialState, check_initial_state, make_initial_state

# --- units: LAMMPS "units nano" -----------------------------------------------------------
NM = 1e-9  # m per nm
PN = 1e-12  # N per force unit (attogram nm / ns^2)
ZJ = 1e-21  # J per energy unit (attogram nm^2 / ns^2)
NS = 1e-9  # s per ns
AG = 1e-21  # kg per attogram
FRICTION = AG / NS  # kg/s per (attogram / ns)
G_NANO = constants.STANDARD_GRAVITY * NS**2 / NM  # m/s^2 -> nm/ns^2

HERE = Path(__file__).resolve().parent


def chemistry(args) -> dict:
    return {"ionic_strength": args.ionic_strength, "surface_potential": args.surface_potential}


# --- the system -----------------------------------------------------------------------------
def class_edges(args) -> np.ndarray:
    return np.linspace(args.diameter_min, args.diameter_max, args.classes + 1)


def class_diameters(args) -> np.ndarray:
    e = class_edges(args)
    return 0.5 * (e[:-1] + e[1:])


def build_system(n: int, args) -> dict:
    """claysed's generator, diameters binned to the class midpoints (both codes use these)."""
    raw = {"physics": chemistry(args),
           "particles": {"num_particles": n, "diameter_min": args.diameter_min,
                         "diameter_max": args.diameter_max, "min_initial_gap": args.min_initial_gap},
           "domain": {"area_fraction": args.area_fraction, "side_boundary": "periodic"},
           "seed": args.seed}
    state = make_initial_state(load_config(raw))
    edges = class_edges(args)
    cls = np.clip(np.searchsorted(edges, 2 * state.radius, side="right") - 1, 0, args.classes - 1)
    radius = 0.5 * class_diameters(args)[cls]
    binned = InitialState(state.x, state.y, radius, state.surface_potential, state.box_width, state.box_height)
    check_initial_state(binned, True)
    return {"x": binned.x, "y": binned.y, "radius": radius, "cls": cls, "psi": binned.surface_potential,
            "box_w": binned.box_width, "box_h": binned.box_height}


def contact_system(args) -> dict:
    """One pair per pair of classes, side by side at gap ``args.contact_gap`` (in the Born
    wall's range), the pairs a cutoff plus 2 um apart, 5 um above the floor."""
    d = class_diameters(args)
    xs, ys, rs, cs = [], [], [], []
    spacing = 2 * d.max() + args.cutoff + 2e-6
    k = 0
    for a in range(args.classes):
        for b in range(a, args.classes):
            x0 = spacing * (k + 0.5)
            ra, rb = d[a] / 2, d[b] / 2
            xs += [x0 - (ra + rb + args.contact_gap) / 2, x0 + (ra + rb + args.contact_gap) / 2]
            ys += [5e-6, 5e-6]
            rs += [ra, rb]
            cs += [a, b]
            k += 1
    r = np.array(rs)
    return {"x": np.array(xs), "y": np.array(ys), "radius": r, "cls": np.array(cs),
            "psi": np.full_like(r, args.surface_potential), "box_w": spacing * k, "box_h": 10e-6}


def min_gaps(sys_: dict, x: np.ndarray, y: np.ndarray) -> float:
    """Smallest surface gap among the consecutive (2k, 2k+1) pairs of a contact system."""
    i = np.arange(0, x.size, 2)
    dx = x[i + 1] - x[i]
    dx -= sys_["box_w"] * np.round(dx / sys_["box_w"])
    return float(np.min(np.hypot(dx, y[i + 1] - y[i]) - sys_["radius"][i] - sys_["radius"][i + 1]))


# --- claysed side ---------------------------------------------------------------------------
def claysed_config(args, dt: float, sys_: dict):
    return load_config({"physics": chemistry(args),
                        "domain": {"box_width": sys_["box_w"], "box_height": sys_["box_h"]},
                        "numerics": {"fixed_time_step": dt, "bonding": False, "min_time_step": 1e-16,
                                     "max_time_step": 1e-6, "interaction_cutoff": args.cutoff,
                                     "neighbour_skin": args.skin, "duration": 1.0, "frame_interval": 1.0}})


def claysed_records(args, dt, sys_, x, y):
    """The engine's records (state.Params, state.Bodies, state.Work) for this system."""
    from claysed.engine.run import _setup

    cfg = claysed_config(args, dt, sys_)
    state = InitialState(sys_["x"], sys_["y"], sys_["radius"], sys_["psi"], sys_["box_w"], sys_["box_h"])
    n = sys_["x"].size
    label = np.arange(n, dtype=np.int64)
    params, bodies, work, _ = _setup(cfg, state, x, y, label, np.ones(n, np.bool_), np.full(n, np.nan))
    return params, bodies, work


def claysed_fixed_steps(args, sys_, dt, steps):
    """``steps`` explicit-Euler steps of the engine's fixed-step mode; returns (wall, x, y)."""
    import numba

    from claysed.engine import faults, heun, state
    from claysed.engine.run import force_chunks

    n = sys_["x"].size
    x, y = sys_["x"].copy(), sys_["y"].copy()
    params, bodies, work = claysed_records(args, dt, sys_, x, y)
    bounds = force_chunks(n, numba.get_num_threads())  # what simulate() uses: serial below 2,000
    counters = np.zeros(state.NUM_COUNTERS, np.int64)
    fault = np.zeros(5)
    start = time.perf_counter()
    status, _ = heun.advance(bodies, params, work, 0.0, 1.0, steps, counters, fault, bounds)
    wall = time.perf_counter() - start
    if status != faults.FAULT_STEP_LIMIT or counters[state.C_STEPS] != steps:
        raise RuntimeError(f"claysed fixed-step run ended with status {status} after {counters[0]} steps: {fault}")
    return wall, x, y


def claysed_pair_forces(args, sys_):
    """Per-particle pair-force sums (N) from the engine's own kernel ``pair_forces``."""
    from claysed.engine import clusters, neighbours, pairs

    n = sys_["x"].size
    x, y = sys_["x"].copy(), sys_["y"].copy()
    params, bodies, work = claysed_records(args, 1e-10, sys_, x, y)
    nl = neighbours.neighbour_list(bodies, params, bodies.label, 0)
    rig = work.rig
    clusters.cluster_geometry(bodies, x, y, rig, True)
    fx, fy = np.zeros(n), np.zeros(n)
    pairs.pair_forces(bodies, x, y, rig.mobility, nl, params, fx, fy, nl.capture, pairs.chunk_bounds(n, 1), True)
    return fx, fy


def save_system(sys_: dict, path: Path) -> None:
    np.savez(path, **{k: np.asarray(v) for k, v in sys_.items()})


def load_system(path: Path) -> dict:
    data = np.load(path)
    out = {k: data[k] for k in data.files}
    out["box_w"], out["box_h"] = float(out["box_w"]), float(out["box_h"])
    return out


def claysed_child(args) -> None:
    """Child process: warm up the Numba cache, then time one fixed-step run; JSON on stdout."""
    sys_ = load_system(Path(args.child_system))
    warm = {k: (v[:50] if isinstance(v, np.ndarray) else v) for k, v in sys_.items()}
    claysed_fixed_steps(args, warm, args.dt, 2)
    wall, x, y = claysed_fixed_steps(args, sys_, args.dt, args.steps)
    if args.child_out:
        np.savez(args.child_out, x=x, y=y)
    import numba

    print(json.dumps({"wall": wall, "steps": args.steps, "numba_threads": numba.get_num_threads()}))


def run_child(script: str, flags: list[str], threads: int, out: Path | None = None) -> dict:
    """Run ``script`` as a claysed child process on ``threads`` Numba threads (its own
    process, so the thread count is fresh) and return the JSON of its last output line."""
    env = dict(os.environ, NUMBA_NUM_THREADS=str(threads), OMP_NUM_THREADS="1")
    cmd = [sys.executable, script, *flags] + (["--child-out", str(out)] if out is not None else [])
    done = subprocess.run(cmd, capture_output=True, text=True, env=env)
    if done.returncode != 0:
        raise RuntimeError(f"claysed child failed:\n{done.stderr[-3000:]}")
    return json.loads(done.stdout.strip().splitlines()[-1])


def run_claysed(args, system_path: Path, steps: int, threads: int, out: Path | None = None) -> dict:
    return run_child(__file__, ["--child-system", str(system_path), "--steps", str(steps), "--dt", repr(args.dt),
                                "--ionic-strength", repr(args.ionic_strength), "--surface-potential",
                                repr(args.surface_potential), "--cutoff", repr(args.cutoff), "--skin",
                                repr(args.skin)], threads, out)


# --- LAMMPS side ----------------------------------------------------------------------------
def lammps_r_grid(rlo: float, rhi: float, n: int) -> np.ndarray:
    """The r values of LAMMPS's internal linear table (uniform in r^2, inner..cut)."""
    return np.sqrt(rlo * rlo + (rhi * rhi - rlo * rlo) * np.arange(n) / (n - 1))


def force_kwargs(args) -> dict:
    return {"potential1": args.surface_potential, "potential2": args.surface_potential,
            "debye_length": float(electrolyte.debye_length(args.ionic_strength)),
            "hamaker_constant": constants.KAOLINITE_HAMAKER}


def write_tables(args, workdir: Path) -> Path:
    """One section per pair of classes: F and U of claysed's force laws, in nano units."""
    d = class_diameters(args)
    path = workdir / "claysed_pairs.table"
    kw = force_kwargs(args)
    with open(path, "w") as handle:
        handle.write("# claysed.forces.net_force / net_energy (hhf + hamaker + Born), units nano\n")
        for a in range(args.classes):
            for b in range(a, args.classes):
                ra, rb = d[a] / 2 / NM, d[b] / 2 / NM
                rlo, rhi = ra + rb + args.table_inner_gap / NM, ra + rb + args.cutoff / NM
                # move the inner bound (by less than one interval) so that a node falls exactly on
                # the Born wall's kink at born_gap: linear interpolation across the kink would
                # otherwise soften the wall (and shift the resting gap) inside that interval
                m1 = args.table_points - 1
                rk = ra + rb + forces.BORN_GAP / NM
                m = round((rk * rk - rlo * rlo) / ((rhi * rhi - rlo * rlo) / m1))
                rlo = math.sqrt((rk * rk * m1 - m * rhi * rhi) / (m1 - m))
                r = lammps_r_grid(rlo, rhi, args.table_points)
                gap = (r - ra - rb) * NM
                f = forces.net_force(gap, ra * NM, rb * NM, **kw) / PN
                u = forces.net_energy(gap, ra * NM, rb * NM, **kw) / ZJ
                handle.write(f"\nP_{a + 1}_{b + 1}\nN {args.table_points} RSQ {rlo:.17g} {rhi:.17g}\n\n")
                for k in range(r.size):
                    handle.write(f"{k + 1} {r[k]:.17g} {u[k]:.13g} {f[k]:.13g}\n")
    return path


def write_data(sys_: dict, args, path: Path, top_margin: float = 2e-6) -> None:
    n = sys_["x"].size
    with open(path, "w") as handle:
        handle.write("claysed system\n\n")
        handle.write(f"{n} atoms\n{args.classes} atom types\n\n")
        handle.write(f"0 {sys_['box_w'] / NM:.17g} xlo xhi\n0 {(sys_['box_h'] + top_margin) / NM:.17g} ylo yhi\n")
        handle.write("-1e4 1e4 zlo zhi\n\nAtoms # sphere\n\n")  # 2-D; z extent only sizes the bins
        for i in range(n):
            handle.write(f"{i + 1} {int(sys_['cls'][i]) + 1} {2 * sys_['radius'][i] / NM:.17g} 1.0 "
                         f"{sys_['x'][i] / NM:.17g} {sys_['y'][i] / NM:.17g} 0.0\n")


def lammps_input(args, data: Path, table: Path, dt: float, steps: int, *, gravity=True, integrate=True,
                 dump_forces: Path | None = None, dump_pairs: Path | None = None,
                 dump_positions: Path | None = None, dump_every: int = 0) -> str:
    d = class_diameters(args)
    wt = forces.buoyant_weight(d)  # N
    zeta = forces.stokes_drag_coefficient(d)  # kg/s
    lines = ["units nano", "dimension 2", "boundary p f p", "atom_style sphere", "atom_modify map array",
             f"read_data {data}"]
    for k in range(args.classes):
        # fix gravity applies m g: the buoyant mass (rho_s - rho_w) V gives the buoyant weight
        lines.append(f"set type {k + 1} mass {wt[k] / constants.STANDARD_GRAVITY / AG:.17g}")
        lines.append(f"group c{k + 1} type {k + 1}")
    lines.append(f"pair_style table linear {args.table_points}")
    for a in range(args.classes):
        for b in range(a, args.classes):
            lines.append(f"pair_coeff {a + 1} {b + 1} {table} P_{a + 1}_{b + 1}")
    lines += [f"neighbor {args.skin / NM:.17g} bin", "neigh_modify every 1 delay 0 check yes"]
    if gravity:
        lines.append(f"fix grav all gravity {G_NANO:.17g} vector 0 -1 0")
    if integrate:
        for k in range(args.classes):
            lines.append(f"fix bd{k + 1} c{k + 1} brownian 1.0 {1000 + k} gamma_t {zeta[k] / FRICTION:.17g} rng none")
            lines.append(f"fix wall{k + 1} c{k + 1} wall/reflect ylo {d[k] / 2 / NM:.17g}")
    lines.append("fix twod all enforce2d")
    lines.append(f"timestep {dt / NS:.17g}")
    if dump_forces is not None:
        lines.append(f"dump df all custom 1 {dump_forces} id fx fy")
        lines.append("dump_modify df format float %.17g sort id")
    if dump_pairs is not None:
        lines += ["compute pl all pair/local dist force", "compute pp all property/local patom1 patom2",
                  f"dump dp all local 1 {dump_pairs} c_pp[1] c_pp[2] c_pl[1] c_pl[2]",
                  "dump_modify dp format float %.17g"]
    if dump_positions is not None:
        lines.append(f"dump dx all custom {dump_every or steps} {dump_positions} id x y")
        lines.append("dump_modify dx format float %.17g sort id")
    lines += [f"thermo {max(steps, 1)}", f"run {steps}"]  # thermo (energies) only at the first and last step
    return "\n".join(lines) + "\n"


def run_lammps(args, script: str, workdir: Path, ranks: int, name: str) -> dict:
    path = workdir / f"{name}.in"
    path.write_text(script)
    env = dict(os.environ, OMP_NUM_THREADS="1")
    cmd = [args.mpirun, "-np", str(ranks), args.lmp, "-in", str(path), "-log", str(workdir / f"{name}.log"),
           "-screen", "none"]
    done = subprocess.run(cmd, capture_output=True, text=True, env=env, cwd=workdir)
    log = (workdir / f"{name}.log").read_text() if (workdir / f"{name}.log").exists() else ""
    m = re.search(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", log)
    err = re.findall(r"ERROR.*", log + done.stdout + done.stderr)
    return {"ok": done.returncode == 0 and m is not None, "loop": float(m.group(1)) if m else math.nan,
            "procs": int(m.group(2)) if m else ranks, "steps": int(m.group(3)) if m else 0,
            "error": err[0] if err else (done.stderr[-500:] if done.returncode else "")}


def read_dump(path: Path, cols: int) -> list[np.ndarray]:
    """Frames of a LAMMPS custom/local dump as arrays (rows, cols)."""
    frames, lines = [], path.read_text().splitlines()
    k = 0
    while k < len(lines):
        if lines[k].startswith("ITEM: NUMBER OF"):
            count = int(lines[k + 1])
            while not lines[k].startswith("ITEM: ATOMS") and not lines[k].startswith("ITEM: ENTRIES"):
                k += 1
            rows = [list(map(float, s.split()[:cols])) for s in lines[k + 1: k + 1 + count]]
            frames.append(np.array(rows).reshape(count, cols))
            k += 1 + count
        else:
            k += 1
    return frames


# --- the parts of the comparison ------------------------------------------------------------
def force_check(args, sys_: dict, workdir: Path, table: Path, name: str) -> dict:
    data = workdir / f"{name}.data"
    write_data(sys_, args, data)
    fdump, pdump = workdir / f"{name}.forces", workdir / f"{name}.pairs"
    res = run_lammps(args, lammps_input(args, data, table, args.dt, 0, gravity=False, integrate=False,
                                        dump_forces=fdump, dump_pairs=pdump), workdir, 1, name)
    if not res["ok"]:
        raise RuntimeError(f"LAMMPS force check failed: {res['error']}")
    atoms = read_dump(fdump, 3)[0]
    order = np.argsort(atoms[:, 0])
    lfx, lfy = atoms[order, 1] * PN, atoms[order, 2] * PN
    cfx, cfy = claysed_pair_forces(args, sys_)
    pairs = read_dump(pdump, 4)[0]
    i, j = pairs[:, 0].astype(int) - 1, pairs[:, 1].astype(int) - 1
    dx = sys_["x"][j] - sys_["x"][i]
    dx -= sys_["box_w"] * np.round(dx / sys_["box_w"])
    gap = np.hypot(dx, sys_["y"][j] - sys_["y"][i]) - sys_["radius"][i] - sys_["radius"][j]
    inside = gap < args.cutoff  # LAMMPS lists pairs out to the neighbour cutoff with force 0
    f_ref = forces.net_force(gap[inside], sys_["radius"][i][inside], sys_["radius"][j][inside], **force_kwargs(args))
    f_lmp = pairs[inside, 3] * PN
    pair_rel = np.abs(f_lmp - f_ref) / np.abs(f_ref)
    mag = np.hypot(cfx, cfy)
    atom_dev = np.hypot(lfx - cfx, lfy - cfy)
    has = mag > 0  # particles with no partner inside the cutoff feel no pair force in either code
    mag, atom_dev = mag[has], atom_dev[has]
    return {"pairs": int(inside.sum()), "pair_rel_max": float(pair_rel.max()),
            "pair_rel_median": float(np.median(pair_rel)), "gap_min_nm": float(gap[inside].min() / NM),
            "atom_rel_max": float(np.max(atom_dev / mag)), "atom_rel_median": float(np.median(atom_dev / mag)),
            "atom_dev_over_max": float(atom_dev.max() / mag.max())}


def trajectory_check(args, sys_: dict, system_path: Path, workdir: Path, table: Path, steps: int) -> dict:
    data = workdir / "traj.data"
    write_data(sys_, args, data)
    pos = workdir / "traj.positions"
    res = run_lammps(args, lammps_input(args, data, table, args.dt, steps, dump_positions=pos), workdir, 1, "traj")
    if not res["ok"]:
        raise RuntimeError(f"LAMMPS trajectory run failed: {res['error']}")
    last = read_dump(pos, 3)[-1]
    last = last[np.argsort(last[:, 0])]
    out = workdir / "traj_claysed.npz"
    run_claysed(args, system_path, steps, 1, out)
    c = np.load(out)
    dc = np.hypot(c["x"] - sys_["x"], c["y"] - sys_["y"])
    ddx = last[:, 1] * NM - c["x"]
    ddx -= sys_["box_w"] * np.round(ddx / sys_["box_w"])
    dev = np.hypot(ddx, last[:, 2] * NM - c["y"])
    return {"steps": steps, "disp_median_m": float(np.median(dc)), "dev_over_disp_max": float(np.max(dev / dc)),
            "dev_over_disp_median": float(np.median(dev / dc))}


def throughput(args, workdir: Path, table: Path, systems: dict) -> list[dict]:
    rows = []
    for n, (sys_, path, steps) in systems.items():
        data = workdir / f"bench{n}.data"
        write_data(sys_, args, data)
        script = lammps_input(args, data, table, args.dt, steps)
        times = {("claysed", 1): [], ("claysed", 2): [], ("LAMMPS", 1): [], ("LAMMPS", 2): []}
        loads = []
        for rep in range(args.repeats):  # alternate the four variants within each repeat
            for code, workers in times:
                loads.append(os.getloadavg()[0])
                if code == "claysed":
                    r = run_claysed(args, path, steps, workers)
                    times[(code, workers)].append(r["wall"] / r["steps"])
                else:
                    r = run_lammps(args, script, workdir, workers, f"bench{n}_{workers}")
                    if not r["ok"]:
                        raise RuntimeError(f"LAMMPS N={n} failed: {r['error']}")
                    times[(code, workers)].append(r["loop"] / r["steps"])
        med = {k: statistics.median(v) for k, v in times.items()}
        row = {"n": n, "steps": steps, "load_min": min(loads), "load_max": max(loads)}
        for (code, workers), t in med.items():
            row[f"{code}{workers}"] = t
            row[f"{code}{workers}_all"] = times[(code, workers)]
        rows.append(row)
        print_throughput_row(row)
    return rows


def print_throughput_row(r: dict) -> None:
    n = r["n"]
    for w in (1, 2):
        c, lm = r[f"claysed{w}"], r[f"LAMMPS{w}"]
        label = "serial" if w == 1 else "2 workers"
        print(f"{n:>7d} {label:>10} {c:>11.3e} {n / c:>12.3e} {lm:>11.3e} {n / lm:>12.3e} {lm / c:>8.2f}"
              f"   {r['steps']:>5d}  {r['load_min']:.2f}-{r['load_max']:.2f}", flush=True)
    print(f"{'':>7} {'all runs':>10} claysed1 {fmt(r['claysed1_all'])} claysed2 {fmt(r['claysed2_all'])} "
          f"LAMMPS1 {fmt(r['LAMMPS1_all'])} LAMMPS2 {fmt(r['LAMMPS2_all'])}", flush=True)


def fmt(values) -> str:
    return "[" + ", ".join(f"{v:.3e}" for v in values) + "]"


def stable(args, sys_: dict, workdir: Path, table: Path, dt: float) -> tuple[bool, str]:
    """LAMMPS run of the contact system at ``dt``, positions dumped every step.  Stable means:
    no LAMMPS error, every pair gap >= born_gap - max_penetration at every step, and at the end
    every pair still in contact (gap <= born_gap + max_penetration) and at rest (its gap moved
    by < 1e-3 nm in the last step): an explicit step that overshoots the wall would throw the
    pair outwards or keep it oscillating."""
    data = workdir / "contact.data"
    write_data(sys_, args, data)
    pos = workdir / "contact.positions"
    if pos.exists():
        pos.unlink()
    res = run_lammps(args, lammps_input(args, data, table, dt, args.stability_steps, dump_positions=pos,
                                        dump_every=1), workdir, 1, "contact")
    if not res["ok"]:
        return False, f"LAMMPS stopped: {res['error'][:120]}"
    worst, final, previous = np.inf, None, None
    for frame in read_dump(pos, 3):
        frame = frame[np.argsort(frame[:, 0])]
        if not np.all(np.isfinite(frame)):
            return False, "non-finite positions"
        worst = min(worst, min_gaps(sys_, frame[:, 1] * NM, frame[:, 2] * NM))
        previous, final = final, frame

    def pair_gaps(frame):
        i = np.arange(0, frame.shape[0], 2)
        dx = (frame[i + 1, 1] - frame[i, 1]) * NM
        dx -= sys_["box_w"] * np.round(dx / sys_["box_w"])
        return np.hypot(dx, (frame[i + 1, 2] - frame[i, 2]) * NM) - sys_["radius"][i] - sys_["radius"][i + 1]

    end_gap = pair_gaps(final)
    last_move = np.max(np.abs(end_gap - pair_gaps(previous)))
    limit = forces.BORN_GAP - args.max_penetration
    ok = worst >= limit and end_gap.max() <= forces.BORN_GAP + args.max_penetration and last_move < 1e-12
    return ok, (f"min gap over all steps {worst / NM:.4f} nm (limit {limit / NM:.2f}), final gaps "
                f"{end_gap.min() / NM:.4f}-{end_gap.max() / NM:.4f} nm (limit "
                f"{(forces.BORN_GAP + args.max_penetration) / NM:.2f}), last-step change {last_move / NM:.1e} nm")


def largest_stable_dt(args, sys_, workdir, table) -> tuple[float, list]:
    """Scan dt downward by factors of 2 from 1e-9 s, then bisect (geometrically) 4 times."""
    log = []
    dt, hi = 1e-9, None
    while dt > 1e-15:
        ok, why = stable(args, sys_, workdir, table, dt)
        log.append((dt, ok, why))
        print(f"    dt = {dt:.3e} s: {'stable' if ok else 'UNSTABLE'} ({why})", flush=True)
        if ok:
            break
        hi, dt = dt, dt / 2
    lo = dt
    if hi is None:
        return lo, log
    for _ in range(4):
        mid = math.sqrt(lo * hi)
        ok, why = stable(args, sys_, workdir, table, mid)
        log.append((mid, ok, why))
        print(f"    dt = {mid:.3e} s: {'stable' if ok else 'UNSTABLE'} ({why})", flush=True)
        lo, hi = (mid, hi) if ok else (lo, mid)
    return lo, log


def claysed_production(args, sys_: dict, workdir: Path) -> list[float]:
    """The paper run (N = 700, 7 s) with claysed's production method on the binned system."""
    csv = workdir / "paper700.csv"
    with open(csv, "w") as handle:
        handle.write("x,y,diameter\n")
        for x, y, r in zip(sys_["x"], sys_["y"], sys_["radius"]):
            handle.write(f"{x:.17g},{y:.17g},{2 * r:.17g}\n")
    cfg = {"physics": chemistry(args),
           "particles": {"initial_state_csv": str(csv)},
           "domain": {"box_width": sys_["box_w"], "box_height": sys_["box_h"]},
           "numerics": {"interaction_cutoff": args.cutoff, "neighbour_skin": args.skin}}
    code = ("import json,sys,time;from claysed.engine import load_config, simulate;"
            f"cfg=load_config(json.loads({json.dumps(json.dumps(cfg))}));"
            "simulate(load_config({'particles':{'num_particles':50},'numerics':{'duration':0.2}}),progress=False);"
            "t=time.perf_counter();tr=simulate(cfg,progress=False);w=time.perf_counter()-t;"
            "print(json.dumps({'wall':w,'steps':tr.counters['steps'],'primary':tr.counters['primary_bonds'],"
            "'secondary':tr.counters['secondary_bonds'],'sim':float(tr.times[-1])}))")
    walls = []
    for rep in range(args.repeats):
        load = os.getloadavg()[0]
        done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                              env=dict(os.environ, NUMBA_NUM_THREADS="1"))
        if done.returncode != 0:
            raise RuntimeError(done.stderr[-3000:])
        r = json.loads(done.stdout.strip().splitlines()[-1])
        walls.append(r["wall"])
        print(f"    claysed production run {rep + 1}: {r['wall']:.2f} s wall, {r['steps']} steps, "
              f"{r['sim']:.2f} s simulated, bonds {r['primary']} primary / {r['secondary']} secondary, "
              f"load {load:.2f}", flush=True)
    return walls


def next_to_python(name: str, venv_bin: Path) -> str:
    """The executable ``name`` in this interpreter's bin directory, else the one on PATH."""
    return str(venv_bin / name) if (venv_bin / name).exists() else (shutil.which(name) or name)


def add_executable_arguments(parser: argparse.ArgumentParser) -> None:
    """--lmp and --mpirun, defaulting to the wheel's executables next to this interpreter:
    a system LAMMPS (e.g. Debian's /usr/bin/lmp, 2021) and its MPI may be on PATH too."""
    venv_bin = Path(sys.executable).parent
    parser.add_argument("--lmp", default=next_to_python("lmp", venv_bin))
    parser.add_argument("--mpirun", default=next_to_python("mpirun", venv_bin))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_executable_arguments(parser)
    parser.add_argument("--sizes", default="700,7000,70000")
    parser.add_argument("--particle-steps", type=float, default=1e7,
                        help="steps per run = this / N (at least 20)")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--classes", type=int, default=5)
    parser.add_argument("--table-points", type=int, default=250_000)
    parser.add_argument("--table-inner-gap", type=float, default=2e-11, help="m")
    parser.add_argument("--dt", type=float, default=1e-10, help="s, fixed step of the throughput runs")
    parser.add_argument("--ionic-strength", type=float, default=1.0, help="mol/L")
    parser.add_argument("--surface-potential", type=float, default=0.05, help="V")
    parser.add_argument("--cutoff", type=float, default=1e-6, help="m, surface-gap cutoff")
    parser.add_argument("--skin", type=float, default=2e-7, help="m")
    parser.add_argument("--diameter-min", type=float, default=5e-8)
    parser.add_argument("--diameter-max", type=float, default=1e-6)
    parser.add_argument("--area-fraction", type=float, default=0.1)
    parser.add_argument("--min-initial-gap", type=float, default=1.5e-7,
                        help="m, before binning (binning moves surfaces by up to half a class width)")
    parser.add_argument("--contact-gap", type=float, default=5.5e-10, help="m, start gap of the contact pairs")
    parser.add_argument("--max-penetration", type=float, default=1e-10, help="m below the Born gap")
    parser.add_argument("--stability-steps", type=int, default=5000)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--skip", default="", help="comma list of parts to skip: force,traj,bench,tts")
    parser.add_argument("--keep", help="directory for the LAMMPS inputs, logs and tables (default: temporary)")
    parser.add_argument("--child-system", help=argparse.SUPPRESS)
    parser.add_argument("--child-out", help=argparse.SUPPRESS)
    parser.add_argument("--steps", type=int, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child_system:
        claysed_child(args)
        return
    skip = set(filter(None, args.skip.split(",")))
    workdir = Path(args.keep) if args.keep else Path(tempfile.mkdtemp(prefix="claysed-lammps-"))
    workdir.mkdir(parents=True, exist_ok=True)
    import numba

    print(f"claysed vs LAMMPS, {time.strftime('%Y-%m-%d %H:%M:%S UTC', time.gmtime())}; "
          f"{os.cpu_count()} cores; load at start {os.getloadavg()}; Python {sys.version.split()[0]}, "
          f"Numba {numba.__version__}; lmp {args.lmp}; mpirun {args.mpirun}; work dir {workdir}")
    d = class_diameters(args)
    print(f"system: uniform diameters {args.diameter_min * 1e6:g}-{args.diameter_max * 1e6:g} um binned into "
          f"{args.classes} classes, class diameters {', '.join(f'{x * 1e6:.3f}' for x in d)} um (used by both codes); "
          f"area fraction {args.area_fraction}; periodic x, floor at y = 0; I = {args.ionic_strength} M, "
          f"psi = {args.surface_potential * 1e3:g} mV, HHF + exact Hamaker + Born ({forces.BORN_STIFFNESS:g} N/m at "
          f"{forces.BORN_GAP * 1e9:g} nm); surface-gap cutoff {args.cutoff * 1e6:g} um, skin {args.skin * 1e6:g} um; "
          f"LAMMPS: units nano, pair_style table linear {args.table_points} ({args.classes * (args.classes + 1) // 2} "
          f"tables, inner gap {args.table_inner_gap * 1e9:g} nm), fix brownian (rng none) per class, fix gravity "
          f"with buoyant mass, fix wall/reflect per class, fix enforce2d")
    t0 = time.perf_counter()
    table = write_tables(args, workdir)
    print(f"tables written in {time.perf_counter() - t0:.1f} s", flush=True)
    sizes = [int(s) for s in args.sizes.split(",")]
    systems = {}
    for n in sizes:
        sys_ = build_system(n, args)
        path = workdir / f"system{n}.npz"
        save_system(sys_, path)
        steps = max(20, int(args.particle_steps / n))
        systems[n] = (sys_, path, steps)
        x, y, r = sys_["x"], sys_["y"], sys_["radius"]
        print(f"  N = {n}: box {sys_['box_w'] * 1e6:.2f} x {sys_['box_h'] * 1e6:.2f} um, {steps} steps per run, "
              f"class counts {np.bincount(sys_['cls'], minlength=args.classes).tolist()}", flush=True)
    contact = contact_system(args)

    if "force" not in skip:
        print("\n== force check (LAMMPS tables vs claysed force laws, same configuration) ==")
        for name, s in (("benchmark N=700", systems[sizes[0]][0]), ("pairs in contact", contact)):
            fc = force_check(args, s, workdir, table, "fc" + name.split()[0])
            verdict = "<= 1e-4" if fc["pair_rel_max"] <= 1e-4 else "> 1e-4"
            print(f"  {name}: {fc['pairs']} pairs inside the cutoff (smallest gap {fc['gap_min_nm']:.3f} nm); "
                  f"per-pair |F_LAMMPS - F_claysed|/|F_claysed| max {fc['pair_rel_max']:.2e} ({verdict}), "
                  f"median {fc['pair_rel_median']:.2e}; per-particle sums |dF|/|F| max {fc['atom_rel_max']:.2e}, "
                  f"median {fc['atom_rel_median']:.2e}, max |dF| / max |F| {fc['atom_dev_over_max']:.2e}", flush=True)

    if "traj" not in skip:
        n0 = sizes[0]
        tc = trajectory_check(args, systems[n0][0], systems[n0][1], workdir, table, systems[n0][2])
        print(f"  trajectory: after {tc['steps']} steps of {args.dt:g} s (N = {n0}), median displacement "
              f"{tc['disp_median_m'] * 1e9:.3e} nm; |x_LAMMPS - x_claysed| / displacement max "
              f"{tc['dev_over_disp_max']:.2e}, median {tc['dev_over_disp_median']:.2e}", flush=True)

    rows = []
    if "bench" not in skip:
        print(f"\n== fixed-step throughput: explicit Euler, dt = {args.dt:g} s, same N, cutoff, dt and steps; "
              f"median of {args.repeats} alternating runs ==")
        print("claysed: numerics.fixed_time_step + bonding: false, wall time of heun.advance (includes its one "
              "neighbour-list build); '2 workers' = NUMBA_NUM_THREADS=2: pair forces and the Euler pass in 2 "
              "chunks (serial below 2,000 particles, as simulate() does).  LAMMPS: 'Loop time' of the run "
              "(excludes setup), 1 or 2 MPI ranks.")
        print(f"{'N':>7} {'workers':>10} {'claysed s/st':>11} {'claysed p-s/s':>12} {'LAMMPS s/st':>11} "
              f"{'LAMMPS p-s/s':>12} {'cs/LMP':>8}   steps  load(1-min)")
        rows = throughput(args, workdir, table, systems)
        for r in rows:
            print(f"  N = {r['n']}: claysed serial / LAMMPS serial = {r['LAMMPS1'] / r['claysed1']:.2f} "
                  f"(target >= 1.5 at 7k, 70k); claysed 2 threads / LAMMPS 2 ranks = "
                  f"{r['LAMMPS2'] / r['claysed2']:.2f} (target >= 1)")

    if "tts" not in skip:
        print("\n== time to solution: the paper run (700 particles, 7 s physical) ==")
        print(f"  LAMMPS largest stable dt: contact system ({contact['x'].size // 2} pairs, one per pair of classes, "
              f"start gap {args.contact_gap * 1e9:g} nm), {args.stability_steps} steps of explicit Euler; stable = "
              f"no LAMMPS error, every pair gap >= born_gap - {args.max_penetration * 1e9:g} nm at every step, "
              f"and at the end every pair in contact (gap <= born_gap + {args.max_penetration * 1e9:g} nm) and at "
              f"rest (gap change < 1e-3 nm in the last step)")
        gg = np.linspace(forces.BORN_GAP - args.max_penetration, forces.BORN_GAP + args.max_penetration, 200_001)
        rest = []
        for k in range(0, contact["x"].size, 2):
            f = forces.net_force(gg, contact["radius"][k], contact["radius"][k + 1], **force_kwargs(args))
            rest.append(gg[np.flatnonzero(np.diff(np.sign(f)) != 0)[0]])
        print(f"  exact resting gaps of these pairs (zero of claysed's net force): {min(rest) / NM:.4f}-"
              f"{max(rest) / NM:.4f} nm", flush=True)
        dt_max, _ = largest_stable_dt(args, contact, workdir, table)
        walls = claysed_production(args, systems[sizes[0]][0] if sizes[0] == 700 else build_system(700, args), workdir)
        cs = statistics.median(walls)
        print(f"  claysed production method: median {cs:.2f} s wall (target < 30 s)")
        per_step = None
        for r in rows:
            if r["n"] == 700:
                per_step = {1: r["LAMMPS1"], 2: r["LAMMPS2"]}
        if per_step is None and 700 in systems:
            print("  LAMMPS cost per step at N = 700 (bench part skipped, measured here):")
            r = throughput(args, workdir, table, {700: systems[700]})[0]
            per_step = {1: r["LAMMPS1"], 2: r["LAMMPS2"]}
        if per_step is None:
            print("  (no N = 700 system in --sizes: no LAMMPS cost per step to extrapolate)")
        else:
            steps = 7.0 / dt_max
            for w, t in per_step.items():
                total = steps * t
                print(f"  LAMMPS {w} rank(s): 7 s / {dt_max:.3e} s = {steps:.3e} steps x {t:.3e} s/step = "
                      f"{total:.3e} s = {total / 86400:.1f} days = {total / (86400 * 30.44):.1f} months; "
                      f"claysed is {total / cs:.2e}x sooner")
            print("  ASSUMPTION: LAMMPS's cost per step over the whole 7 s equals its measured fixed-step cost on the "
                  "N = 700 benchmark configuration (same N, cutoff, skin; neighbour rebuilds and denser aggregates "
                  "later in the run are not charged), and the largest stable dt measured on pairs in contact holds "
                  "for the whole run (it is an upper bound: particles at the true 0.05 um lower size limit, not "
                  "binned to the smallest class, relax faster still).")
    print(f"\ndone; load at end {os.getloadavg()}")


if __name__ == "__main__":
    main()
