"""claysed against LAMMPS ``fix brownian`` with thermal noise on in both (issue 15).

    /root/.cache/claysed/venv-bench/bin/python benchmarks/lammps/compare_brownian.py [--keep DIR]

The Brownian counterpart of ``compare.py`` (issue 9, zero noise), from the same venv
(``pip install -e '.[bench]'``).  Same system (claysed's generator, diameters binned to
``--classes`` size classes in both codes), same pair forces, same dt and temperature,
gravity minus buoyancy, periodic x, reflecting floor and top wall in both.  Every number it
prints is measured in this invocation, with the 1-minute load average beside it; nothing
is asserted.  docs/benchmark-lammps.md, "Brownian motion on in both codes", explains the
choices.

* claysed: ``physics.brownian: true``, ``numerics.brownian_time_step`` = dt,
  ``numerics.bonding: false`` (no captures, reflecting floor: the inner zone below h_q is a
  hard core, a pair that reaches it is put back at 1.25 h_q), ``domain.top_boundary: wall``;
  timed as one ``claysed.engine.brownian.advance`` call of a fixed number of steps (it
  includes its first neighbour list), wall and CPU time, in a child process.
* LAMMPS: ``fix brownian T seed gamma_t zeta rng gaussian`` per class, ``fix gravity`` with
  the buoyant mass, ``fix wall/reflect`` at floor and top per class, ``fix enforce2d``,
  ``pair_style table linear``: one table per pair of classes holding claysed's
  ``net_force`` / ``net_energy`` at gaps >= h_q (claysed's inner gap for this dt) and, below
  h_q, a linear repulsive ramp that the step resolves (k (1/zeta_a + 1/zeta_b) dt =
  ``--core-stiffness``), LAMMPS's stand-in for claysed's hard core.  Timed by its
  ``Loop time`` (setup excluded) and its reported %CPU.

Parts (``--skip force,bench,stats,tts``):

1. force check: LAMMPS per-pair forces (``compute pair/local``) against
   ``claysed.forces.net_force`` on the N = 700 configuration;
2. throughput at each ``--sizes`` N: claysed 1 thread / LAMMPS 1 rank and claysed 2 threads
   / LAMMPS 2 ranks, medians of ``--repeats`` alternating runs;
3. statistics: the same N, time and temperature in both codes from the same start; per
   class the mean-square displacement over 2 D t (D = kT / 3 pi mu d) and the mean
   settling over v_s t, with standard errors, and their difference between the codes;
4. time to solution of the paper run (700 particles, 7 s at dt): full runs of both on one
   core, and LAMMPS on 2 ranks as its measured cost per step x steps.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import compare  # noqa: E402  (issue 9's driver: the system, data file, LAMMPS runner, dump reader)
from compare import AG, FRICTION, G_NANO, NM, NS, PN, ZJ  # noqa: E402

from claysed import constants, forces  # noqa: E402
from claysed.engine import load_config  # noqa: E402
from claysed.engine.initial import InitialState  # noqa: E402

BOLTZ_NANO = 0.013806504e-21  # J/K: LAMMPS's force->boltz in units nano (zJ/K), as LAMMPS has it


# --- claysed side ---------------------------------------------------------------------------
def claysed_config(args, sys_: dict, t_end: float = 1.0):
    """Brownian mode without bonding (hard core below h_q, reflecting floor), a top wall at
    the generator's box height; ``seed`` keys the Philox noise (the system is built already)."""
    return load_config({
        "seed": args.noise_seed,
        "physics": {"ionic_strength": args.ionic_strength, "surface_potential": args.surface_potential,
                    "brownian": True},
        "domain": {"box_width": sys_["box_w"], "box_height": sys_["box_h"], "side_boundary": "periodic",
                   "top_boundary": "wall"},
        "numerics": {"brownian_time_step": args.dt, "bonding": False, "interaction_cutoff": args.cutoff,
                     "neighbour_skin": args.skin, "duration": t_end, "frame_interval": t_end}})


def claysed_records(args, sys_: dict, t_end: float = 1.0):
    """The engine's records for this system in Brownian mode (run._setup chooses h_q)."""
    from claysed.engine.run import _setup

    state = InitialState(sys_["x"], sys_["y"], sys_["radius"], sys_["psi"], sys_["box_w"], sys_["box_h"])
    n = sys_["x"].size
    x, y = sys_["x"].copy(), sys_["y"].copy()
    params, bodies, work, _ = _setup(claysed_config(args, sys_, t_end), state, x, y, np.arange(n, dtype=np.int64),
                                     np.ones(n, np.bool_), np.full(n, np.nan))
    return params, bodies, work, x, y


def claysed_run(args, sys_: dict, steps: int, t_end: float) -> dict:
    """``steps`` Brownian steps (or up to ``t_end``) of the engine; wall and CPU time of the
    one ``brownian.advance`` call, its counters and the final (unwrapped) positions."""
    import numba

    from claysed.engine import brownian, faults, state
    from claysed.engine.run import force_chunks

    params, bodies, work, x, y = claysed_records(args, sys_, t_end)
    bounds = force_chunks(x.size, numba.get_num_threads())  # what simulate() uses: serial below 2,000
    counters = np.zeros(state.NUM_COUNTERS, np.int64)
    fault = np.zeros(5)
    wall, cpu = time.perf_counter(), time.process_time()
    status, t = brownian.advance(bodies, params, work, 0.0, t_end, steps, counters, fault, bounds)
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    if status not in (faults.OK, faults.FAULT_STEP_LIMIT):
        raise RuntimeError(f"claysed Brownian run ended with status {status} at t = {t}: {fault}")
    names = dict(zip(state.COUNTER_NAMES, map(int, counters)))
    return {"wall": wall, "cpu": cpu, "steps": names["steps"], "t": t, "inner_gap": params.inner_gap,
            "rebuilds": names["neighbour_rebuilds"], "escapes": names["barrier_escapes"], "x": x, "y": y}


def claysed_child(args) -> None:
    """Child process: warm up the Numba cache on 50 particles, then one timed run; JSON on stdout."""
    import numba

    sys_ = compare.load_system(Path(args.child_system))
    warm = {k: (v[:50] if isinstance(v, np.ndarray) else v) for k, v in sys_.items()}
    claysed_run(args, warm, 5, 1.0)
    r = claysed_run(args, sys_, args.steps, args.t_end)
    if args.child_out:
        np.savez(args.child_out, x=r.pop("x"), y=r.pop("y"))
    else:
        r.pop("x"), r.pop("y")
    print(json.dumps(dict(r, numba_threads=numba.get_num_threads())))


def run_claysed(args, system_path: Path, steps: int, threads: int, t_end: float = 1.0,
                out: Path | None = None) -> dict:
    return compare.run_child(__file__, ["--child-system", str(system_path), "--steps", str(steps), "--t-end",
                                        repr(t_end)] + common_flags(args), threads, out)


def common_flags(args) -> list[str]:
    """The child's flags: what claysed_config reads (the system itself comes from the file)."""
    return ["--noise-seed", str(args.noise_seed), "--dt", repr(args.dt), "--ionic-strength",
            repr(args.ionic_strength), "--surface-potential", repr(args.surface_potential), "--cutoff",
            repr(args.cutoff), "--skin", repr(args.skin)]


# --- LAMMPS side ----------------------------------------------------------------------------
def pair_law(args, gap: np.ndarray, ra: float, rb: float, h_q: float) -> tuple[np.ndarray, np.ndarray]:
    """(F, U) in SI of the LAMMPS table: claysed's DLVO law at gap >= h_q, below it the ramp
    F(h_q) + k (h_q - gap) with k (1/zeta_a + 1/zeta_b) dt = core_stiffness."""
    kw = compare.force_kwargs(args)
    inside = gap < h_q
    f, u = np.empty_like(gap), np.empty_like(gap)
    f[~inside], u[~inside] = forces.net_force(gap[~inside], ra, rb, **kw), forces.net_energy(gap[~inside], ra, rb, **kw)
    mob = float(1 / forces.stokes_drag_coefficient(2 * ra) + 1 / forces.stokes_drag_coefficient(2 * rb))
    k = args.core_stiffness / (mob * args.dt)
    fq, uq = float(forces.net_force(h_q, ra, rb, **kw)), float(forces.net_energy(h_q, ra, rb, **kw))
    depth = h_q - gap[inside]
    f[inside] = fq + k * depth
    u[inside] = uq + fq * depth + 0.5 * k * depth**2
    return f, u


def write_tables(args, workdir: Path, h_q: float) -> Path:
    """One section per pair of classes on LAMMPS's own r^2 grid, a node exactly at h_q."""
    d = compare.class_diameters(args)
    path = workdir / "claysed_brownian_pairs.table"
    m1 = args.table_points - 1
    with open(path, "w") as handle:
        handle.write(f"# claysed.forces.net_force / net_energy at gap >= h_q = {h_q:.6g} m, linear core ramp below; "
                     "units nano\n")
        for a in range(args.classes):
            for b in range(a, args.classes):
                ra, rb = d[a] / 2, d[b] / 2
                s = (ra + rb) / NM
                rlo, rhi, rk = args.core_inner * s, s + args.cutoff / NM, s + h_q / NM
                m = round((rk * rk - rlo * rlo) / ((rhi * rhi - rlo * rlo) / m1))
                rlo = math.sqrt((rk * rk * m1 - m * rhi * rhi) / (m1 - m))  # a node on h_q (the ramp's kink)
                r = compare.lammps_r_grid(rlo, rhi, args.table_points)
                f, u = pair_law(args, (r - s) * NM, ra, rb, h_q)
                handle.write(f"\nP_{a + 1}_{b + 1}\nN {args.table_points} RSQ {rlo:.17g} {rhi:.17g}\n\n")
                handle.writelines(f"{k + 1} {r[k]:.17g} {u[k] / ZJ:.13g} {f[k] / PN:.13g}\n" for k in range(r.size))
    return path


def lammps_input(args, data: Path, table: Path, steps: int, kT: float, box_h: float, *, integrate=True,
                 dump_pairs: Path | None = None, dump_positions: Path | None = None) -> str:
    d = compare.class_diameters(args)
    wt, zeta = forces.buoyant_weight(d), forces.stokes_drag_coefficient(d)
    lines = ["units nano", "dimension 2", "boundary p f p", "atom_style sphere", "atom_modify map array",
             f"read_data {data}"]
    for k in range(args.classes):
        lines.append(f"set type {k + 1} mass {wt[k] / constants.STANDARD_GRAVITY / AG:.17g}")  # buoyant mass
        lines.append(f"group c{k + 1} type {k + 1}")
    lines.append(f"pair_style table linear {args.table_points}")
    lines += [f"pair_coeff {a + 1} {b + 1} {table} P_{a + 1}_{b + 1}"
              for a in range(args.classes) for b in range(a, args.classes)]
    lines += [f"neighbor {args.skin / NM:.17g} bin", "neigh_modify every 1 delay 0 check yes",
              f"fix grav all gravity {G_NANO:.17g} vector 0 -1 0"]
    if integrate:
        temp = kT / BOLTZ_NANO  # the temperature at which LAMMPS's kT equals claysed's
        for k in range(args.classes):
            lines.append(f"fix bd{k + 1} c{k + 1} brownian {temp:.17g} {args.lammps_seed + k} "
                         f"gamma_t {zeta[k] / FRICTION:.17g} rng {args.rng}")
            lines.append(f"fix wall{k + 1} c{k + 1} wall/reflect ylo {d[k] / 2 / NM:.17g} "
                         f"yhi {(box_h - d[k] / 2) / NM:.17g}")
    lines += ["fix twod all enforce2d", f"timestep {args.dt / NS:.17g}"]
    if dump_pairs is not None:
        lines += ["compute pl all pair/local dist force", "compute pp all property/local patom1 patom2",
                  f"dump dp all local 1 {dump_pairs} c_pp[1] c_pp[2] c_pl[1] c_pl[2]",
                  "dump_modify dp format float %.17g"]
    if dump_positions is not None:
        lines += [f"dump dx all custom {max(steps, 1)} {dump_positions} id xu yu",
                  "dump_modify dx format float %.17g sort id"]
    lines += [f"thermo {max(steps, 1)}", f"run {steps}"]
    return "\n".join(lines) + "\n"


def run_lammps(args, script: str, workdir: Path, ranks: int, name: str) -> dict:
    """compare.run_lammps plus the CPU time of the loop: Loop time x LAMMPS's %CPU x ranks."""
    r = compare.run_lammps(args, script, workdir, ranks, name)
    if not r["ok"]:
        raise RuntimeError(f"LAMMPS run {name} failed: {r['error']}")
    log = (workdir / f"{name}.log").read_text()
    pct = [float(s.split("%")[0].split()[-1]) for s in log.splitlines() if "% CPU use with" in s]
    r["cpu"] = r["loop"] * (pct[-1] / 100 if pct else math.nan) * r["procs"]
    builds = [s.split("=")[1].strip() for s in log.splitlines() if s.startswith("Neighbor list builds")]
    r["builds"] = int(builds[-1]) if builds else -1
    return r


# --- the parts ------------------------------------------------------------------------------
def gaps_and_pairs(sys_: dict, x: np.ndarray, y: np.ndarray, reach: float):
    """(i, j, gap) of every pair with gap < reach (minimum image in x), by a KD-tree."""
    from scipy.spatial import cKDTree

    w = sys_["box_w"]
    pts = np.column_stack([np.mod(x, w), y])
    tree = cKDTree(pts, boxsize=[w, 1e9])  # periodic in x only (y far larger than the box)
    pairs = tree.query_pairs(2 * sys_["radius"].max() + reach, output_type="ndarray")
    i, j = pairs[:, 0], pairs[:, 1]
    dx = pts[j, 0] - pts[i, 0]
    dx -= w * np.round(dx / w)
    gap = np.hypot(dx, pts[j, 1] - pts[i, 1]) - sys_["radius"][i] - sys_["radius"][j]
    keep = gap < reach
    return i[keep], j[keep], gap[keep]


def force_check(args, sys_: dict, workdir: Path, table: Path, h_q: float, kT: float, name: str, label: str) -> None:
    """LAMMPS's per-pair forces (``compute pair/local``, run 0) on the configuration ``sys_``
    against :func:`pair_law` (claysed's net_force at gap >= h_q, the ramp below)."""
    data = workdir / f"{name}.data"
    compare.write_data(sys_, args, data, args.top_margin)
    pdump = workdir / f"{name}.pairs"
    run_lammps(args, lammps_input(args, data, table, 0, kT, sys_["box_h"], integrate=False, dump_pairs=pdump),
               workdir, 1, name)
    p = compare.read_dump(pdump, 4)[0]
    i, j = p[:, 0].astype(int) - 1, p[:, 1].astype(int) - 1
    dx = sys_["x"][j] - sys_["x"][i]
    dx -= sys_["box_w"] * np.round(dx / sys_["box_w"])
    gap = np.hypot(dx, sys_["y"][j] - sys_["y"][i]) - sys_["radius"][i] - sys_["radius"][j]
    keep = gap < args.cutoff  # LAMMPS lists pairs out to the neighbour cutoff, with force 0 beyond the table
    gap, f_lmp, i, j = gap[keep], p[keep, 3] * PN, i[keep], j[keep]
    ref = np.array([pair_law(args, np.array([g]), sys_["radius"][a], sys_["radius"][b], h_q)[0][0]
                    for g, a, b in zip(gap, i, j)])
    dev = np.abs(f_lmp - ref)
    rel = dev / np.abs(ref)
    core = gap < h_q
    print(f"  {label}: {gap.size} pairs inside the cutoff, gaps {gap.min() / NM:.1f}-{gap.max() / NM:.0f} nm, "
          f"{core.sum()} below h_q; |F_LAMMPS - F_claysed|/|F_claysed| max {rel.max():.2e}, median "
          f"{np.median(rel):.2e}; max |dF| / max |F| {dev.max() / np.abs(ref).max():.2e}", flush=True)


def throughput(args, workdir: Path, table: Path, systems: dict, kT: float) -> list[dict]:
    print(f"{'N':>7} {'workers':>10} {'claysed s/st':>12} {'claysed p-s/s':>13} {'LAMMPS s/st':>12} "
          f"{'LAMMPS p-s/s':>13} {'ratio wall':>10} {'ratio CPU':>9}  steps  load(1-min)")
    rows = []
    for n, (sys_, path, steps) in systems.items():
        data = workdir / f"bench{n}.data"
        compare.write_data(sys_, args, data, args.top_margin)
        script = lammps_input(args, data, table, steps, kT, sys_["box_h"])
        runs = {(c, w): [] for w in (1, 2) for c in ("claysed", "LAMMPS")}
        for _ in range(args.repeats):  # alternate the four variants within each repeat
            for code, workers in runs:
                load = os.getloadavg()[0]
                if code == "claysed":
                    r = run_claysed(args, path, steps, workers)
                    wall, cpu, got = r["wall"], r["cpu"], r["steps"]
                    extra = f"{r['rebuilds']} list builds, {r['escapes']} hard-core escapes"
                else:
                    r = run_lammps(args, script, workdir, workers, f"bench{n}_{workers}")
                    wall, cpu, got = r["loop"], r["cpu"], r["steps"]
                    extra = f"{r['builds']} list builds"
                runs[(code, workers)].append({"wall": wall / got, "cpu": cpu / got, "load": load, "extra": extra})
        row = {"n": n, "steps": steps, "runs": runs}
        for key, v in runs.items():
            row[key] = {q: statistics.median(e[q] for e in v) for q in ("wall", "cpu")}
        rows.append(row)
        loads = [e["load"] for v in runs.values() for e in v]
        for w in (1, 2):
            c, lm = row[("claysed", w)], row[("LAMMPS", w)]
            print(f"{n:>7d} {'1 core' if w == 1 else '2 workers':>10} {c['wall']:>12.3e} {n / c['wall']:>13.3e} "
                  f"{lm['wall']:>12.3e} {n / lm['wall']:>13.3e} {lm['wall'] / c['wall']:>10.2f} "
                  f"{lm['cpu'] / c['cpu']:>9.2f}  {steps:>5d}  {min(loads):.2f}-{max(loads):.2f}", flush=True)
        for (code, w), v in runs.items():
            print(f"{'':>7} {code} {w}: " + "; ".join(f"{e['wall']:.3e} s/st wall, {e['cpu']:.3e} CPU (load "
                                                      f"{e['load']:.2f}, {e['extra']})" for e in v), flush=True)
    return rows


def displacement_stats(sys_: dict, ends: list, sel: np.ndarray, t: float, kT: float, args) -> list[tuple]:
    """Per class: (class, particles, MSD/(2 D t) and its SE, <dy>/(-v_s t) and its SE), over
    the particles ``sel`` and every end state (x unwrapped) in ``ends``; both axes for the
    MSD, y about its mean displacement."""
    d = compare.class_diameters(args)
    zeta = forces.stokes_drag_coefficient(d)
    vs = forces.buoyant_weight(d) / zeta
    out = []
    for k in range(args.classes):
        m = sel & (sys_["cls"] == k)
        dx = np.concatenate([x1[m] - sys_["x"][m] for x1, _ in ends])
        dy = np.concatenate([y1[m] - sys_["y"][m] for _, y1 in ends])
        two_dt, drift = 2 * kT / zeta[k] * t, -vs[k] * t
        sq = np.concatenate([dx**2, (dy - dy.mean()) ** 2]) / two_dt
        out.append((k, int(m.sum()), sq.mean(), sq.std(ddof=1) / math.sqrt(sq.size), dy.mean() / drift,
                    dy.std(ddof=1) / math.sqrt(dy.size) / abs(drift)))
    return out


def statistics_check(args, sys_: dict, path: Path, workdir: Path, table: Path, kT: float, h_q: float) -> None:
    """Both codes from the same start for the same time, ``--stats-seeds`` independent noise
    seeds each; per class MSD/(2 D t) and settling pooled over the seeds, with SEs."""
    steps = round(args.stats_time / args.dt)
    t = steps * args.dt
    data, pos = workdir / "stats.data", workdir / "stats.positions"
    compare.write_data(sys_, args, data, args.top_margin)
    seeds = [int(v) for v in args.stats_seeds.split(",")]
    ends = {"claysed": [], "LAMMPS": []}
    for s in seeds:
        load = os.getloadavg()[0]
        out = workdir / f"stats_claysed_{s}.npz"
        r = run_claysed(argparse.Namespace(**dict(vars(args), noise_seed=s)), path, steps, 1, t_end=10.0, out=out)
        c = np.load(out)
        ends["claysed"].append((c["x"], c["y"]))
        if pos.exists():
            pos.unlink()
        seeded = argparse.Namespace(**dict(vars(args), lammps_seed=args.lammps_seed + 100 * s))
        run_lammps(args, lammps_input(seeded, data, table, steps, kT, sys_["box_h"], dump_positions=pos), workdir, 1,
                   "stats")
        last = compare.read_dump(pos, 3)[-1]
        last = last[np.argsort(last[:, 0])]
        ends["LAMMPS"].append((last[:, 1] * NM, last[:, 2] * NM))
        print(f"  noise seed {s}: claysed seed {s}, LAMMPS fix brownian seeds {args.lammps_seed + 100 * s}+class; "
              f"claysed {r['escapes']} hard-core escapes (pairs put back at 1.25 h_q); load {load:.2f}", flush=True)
    margin = args.stats_margin  # far from floor and top: the walls do not shape these displacements
    sel = (sys_["y"] > margin) & (sys_["y"] < sys_["box_h"] - margin)
    print(f"  N = {sys_['x'].size}, {steps} steps = {t:g} s from the same start, {len(seeds)} seeds per code; "
          f"{sel.sum()} particles starting > {margin * 1e6:g} um from floor and top")
    print("  MSD/(2Dt): both axes (y about its mean), D = kT/(3 pi mu d); settling <dy>/(-v_s t), v_s = buoyant "
          "weight/(3 pi mu d); mean +- standard error over particles x seeds; z = (claysed - LAMMPS)/sqrt(SE_c^2 + "
          "SE_L^2)")
    print(f"  {'class d (um)':>12} {'n':>5} {'claysed MSD/2Dt':>17} {'LAMMPS MSD/2Dt':>17} {'z':>6} "
          f"{'claysed settle':>16} {'LAMMPS settle':>16} {'z':>6}")
    d = compare.class_diameters(args)
    sc, sl = (displacement_stats(sys_, ends[code], sel, t, kT, args) for code in ("claysed", "LAMMPS"))
    for a, b in zip(sc, sl):
        z1 = (a[2] - b[2]) / math.hypot(a[3], b[3])
        z2 = (a[4] - b[4]) / math.hypot(a[5], b[5])
        print(f"  {d[a[0]] * 1e6:>12.3f} {a[1]:>5d} {a[2]:>9.4f} +- {a[3]:.4f} {b[2]:>9.4f} +- {b[3]:.4f} "
              f"{z1:>6.2f} {a[4]:>8.3f} +- {a[5]:.3f} {b[4]:>8.3f} +- {b[5]:.3f} {z2:>6.2f}")
    for name in ("claysed", "LAMMPS"):
        x1, y1 = ends[name][-1]
        _, _, gap = gaps_and_pairs(sys_, x1, y1, args.cutoff)
        print(f"  {name} end state (seed {seeds[-1]}): {gap.size} pairs within the cutoff, {np.sum(gap < h_q)} inside "
              f"h_q = {h_q / NM:.1f} nm (smallest gap {gap.min() / NM:.1f} nm)")
    lx, ly = ends["LAMMPS"][-1]
    end = dict(sys_, x=np.mod(lx, sys_["box_w"]), y=ly)  # LAMMPS's end state: pairs at every gap
    force_check(args, end, workdir, table, h_q, kT, "fc_end", "force check on LAMMPS's end state")


def time_to_solution(args, sys_: dict, path: Path, workdir: Path, table: Path, kT: float, rows: list) -> None:
    steps = round(args.tts_time / args.dt)
    load = os.getloadavg()[0]
    r = run_claysed(args, path, steps + 10, 1, t_end=args.tts_time)
    print(f"  claysed, 1 thread: {r['steps']} steps to t = {r['t']:g} s in {r['wall']:.1f} s wall, {r['cpu']:.1f} s "
          f"CPU ({r['cpu'] / r['steps'] * 1e6:.1f} us CPU/step; {r['rebuilds']} neighbour builds, {r['escapes']} "
          f"hard-core escapes), load {load:.2f} -> {os.getloadavg()[0]:.2f}", flush=True)
    data = workdir / "tts.data"
    compare.write_data(sys_, args, data, args.top_margin)
    load = os.getloadavg()[0]
    lm = run_lammps(args, lammps_input(args, data, table, steps, kT, sys_["box_h"]), workdir, 1, "tts")
    log = (workdir / "tts.log").read_text()
    builds = [s for s in log.splitlines() if s.startswith("Neighbor list builds")]
    print(f"  LAMMPS, 1 rank: {lm['steps']} steps in {lm['loop']:.1f} s loop time, {lm['cpu']:.1f} s CPU "
          f"({lm['cpu'] / lm['steps'] * 1e6:.1f} us CPU/step; {builds[-1] if builds else ''}), load {load:.2f} -> "
          f"{os.getloadavg()[0]:.2f}")
    print(f"  time to solution LAMMPS / claysed (1 core; > 1: claysed sooner): wall {lm['loop'] / r['wall']:.2f}, "
          f"CPU {lm['cpu'] / r['cpu']:.2f}")
    for row in rows:
        if row["n"] == sys_["x"].size:
            for code in ("claysed", "LAMMPS"):
                per = row[(code, 2)]["wall"]
                print(f"  {code} with 2 workers, extrapolated: {steps} steps x {per:.3e} s/step (throughput median) "
                      f"= {steps * per:.1f} s wall")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    compare.add_executable_arguments(parser)
    parser.add_argument("--sizes", default="700,7000,70000")
    parser.add_argument("--particle-steps", type=float, default=5e6, help="steps per run = this / N (at least 20)")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--classes", type=int, default=5)
    parser.add_argument("--table-points", type=int, default=20_000)
    parser.add_argument("--core-stiffness", type=float, default=0.5,
                        help="k (1/zeta_a + 1/zeta_b) dt of LAMMPS's ramp below h_q")
    parser.add_argument("--core-inner", type=float, default=0.25, help="table inner r / (r_a + r_b)")
    parser.add_argument("--dt", type=float, default=1e-5, help="s, both codes")
    parser.add_argument("--rng", default="gaussian", choices=("gaussian", "uniform"), help="fix brownian's rng")
    parser.add_argument("--lammps-seed", type=int, default=4242)
    parser.add_argument("--ionic-strength", type=float, default=1e-3, help="mol/L")
    parser.add_argument("--surface-potential", type=float, default=0.05, help="V")
    parser.add_argument("--cutoff", type=float, default=1e-6, help="m, surface-gap cutoff")
    parser.add_argument("--skin", type=float, default=2e-7, help="m, both codes")
    parser.add_argument("--diameter-min", type=float, default=5e-8)
    parser.add_argument("--diameter-max", type=float, default=1e-6)
    parser.add_argument("--area-fraction", type=float, default=0.1)
    parser.add_argument("--min-initial-gap", type=float, default=1.5e-7)
    parser.add_argument("--top-margin", type=float, default=2e-6, help="m of LAMMPS box above claysed's top wall")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--stats-n", type=int, default=7000)
    parser.add_argument("--stats-time", type=float, default=0.05, help="s")
    parser.add_argument("--stats-seeds", default="1,2,3", help="noise seeds of the statistics runs (both codes)")
    parser.add_argument("--noise-seed", type=int, default=1, help="claysed's seed (its Philox noise)")
    parser.add_argument("--stats-margin", type=float, default=3e-6, help="m from floor and top")
    parser.add_argument("--tts-time", type=float, default=7.0, help="s, the paper run's duration")
    parser.add_argument("--skip", default="", help="comma list of parts to skip: force,bench,stats,tts")
    parser.add_argument("--keep", help="directory for the LAMMPS inputs, logs and tables (default: temporary)")
    parser.add_argument("--child-system", help=argparse.SUPPRESS)
    parser.add_argument("--child-out", help=argparse.SUPPRESS)
    parser.add_argument("--steps", type=int, help=argparse.SUPPRESS)
    parser.add_argument("--t-end", type=float, default=1.0, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child_system:
        claysed_child(args)
        return
    run(args)


def run(args) -> None:
    import numba

    skip = set(filter(None, args.skip.split(",")))
    workdir = Path(args.keep) if args.keep else Path(tempfile.mkdtemp(prefix="claysed-lammps-bd-"))
    workdir.mkdir(parents=True, exist_ok=True)
    import claysed

    source = Path(claysed.__file__).resolve().parent  # the engine measured: where claysed is imported from
    commit = subprocess.run(["git", "-C", str(source), "log", "-1", "--format=%H %cI"],
                            capture_output=True, text=True).stdout.strip() or "(not a git checkout)"
    commit = f"{commit}, from {source}"
    print(f"claysed vs LAMMPS, Brownian motion on in both; {time.strftime('%Y-%m-%d %H:%M:%S UTC', time.gmtime())}; "
          f"claysed commit {commit}; {os.cpu_count()} cores; load at start {os.getloadavg()}; Python "
          f"{sys.version.split()[0]}, Numba {numba.__version__}; lmp {args.lmp}; work dir {workdir}")
    t0 = time.perf_counter()
    sizes = [int(s) for s in args.sizes.split(",")]
    wanted = sorted(set(sizes) | ({700} if "tts" not in skip else set()) | ({args.stats_n} if "stats" not in skip
                                                                          else set()))
    systems, h_qs = {}, {}
    for n in wanted:
        sys_ = compare.build_system(n, args)
        path = workdir / f"system{n}.npz"
        compare.save_system(sys_, path)
        systems[n] = (sys_, path, max(20, int(args.particle_steps / n)))
        params = claysed_records(args, sys_)[0]
        h_qs[n], kT = params.inner_gap, params.kT
        print(f"  N = {n}: box {sys_['box_w'] * 1e6:.2f} x {sys_['box_h'] * 1e6:.2f} um, {systems[n][2]} steps per "
              f"throughput run, class counts {np.bincount(sys_['cls'], minlength=args.classes).tolist()}, claysed "
              f"inner gap {h_qs[n] / NM:.3f} nm", flush=True)
    h_q = h_qs[wanted[0]]
    if any(abs(v - h_q) > 1e-15 for v in h_qs.values()):
        raise RuntimeError(f"the inner gap differs between the sizes ({h_qs}); one table cannot serve them all")
    d = compare.class_diameters(args)
    print(f"system: uniform diameters {args.diameter_min * 1e6:g}-{args.diameter_max * 1e6:g} um binned into "
          f"{args.classes} classes ({', '.join(f'{x * 1e6:.3f}' for x in d)} um, both codes); area fraction "
          f"{args.area_fraction}; periodic x, reflecting floor and top wall; I = {args.ionic_strength} M, psi = "
          f"{args.surface_potential * 1e3:g} mV; kT = {kT:.6e} J (LAMMPS temperature {kT / BOLTZ_NANO:.6f} K in "
          f"its boltz); dt = {args.dt:g} s; cutoff {args.cutoff * 1e6:g} um, skin {args.skin * 1e6:g} um (both); "
          f"claysed: brownian, bonding false, inner gap h_q = {h_q / NM:.3f} nm (hard core, release 1.25 h_q); "
          f"LAMMPS: fix brownian rng {args.rng} per class, pair_style table linear {args.table_points}, DLVO at "
          f"gap >= h_q, ramp below (k mob dt = {args.core_stiffness:g}, table from r = {args.core_inner:g} "
          f"(r_a + r_b))")
    table = write_tables(args, workdir, h_q)
    print(f"tables written ({time.perf_counter() - t0:.1f} s since start)", flush=True)
    if "force" not in skip:
        print("\n== force check ==")
        force_check(args, systems[min(wanted)][0], workdir, table, h_q, kT, "fc", f"N = {min(wanted)} start")
    rows = []
    if "bench" not in skip:
        print(f"\n== throughput: Brownian, dt = {args.dt:g} s, same N, forces, dt, steps; medians of {args.repeats} "
              "alternating runs ==")
        print("claysed: wall/CPU time of one brownian.advance (includes its first neighbour list); 2 workers = "
              "NUMBA_NUM_THREADS=2 (the pair loop and the per-particle passes threaded, serial below 2,000 "
              "particles, as simulate()).  LAMMPS: "
              "Loop time (setup excluded), CPU = loop x %CPU x ranks.  ratio = LAMMPS time / claysed time = "
              "claysed particle-steps/s over LAMMPS's (target >= 2 on 1 core, >= 1 with 2 workers)")
        rows = throughput(args, workdir, table, {n: systems[n] for n in sizes}, kT)
    if "stats" not in skip:
        print("\n== statistics: do both codes sample the same Brownian motion? ==")
        sys_, path, _ = systems[args.stats_n]
        statistics_check(args, sys_, path, workdir, table, kT, h_q)
    if "tts" not in skip:
        print(f"\n== time to solution: the paper run, 700 particles, {args.tts_time:g} s at dt = {args.dt:g} s ==")
        sys_, path, _ = systems[700]
        time_to_solution(args, sys_, path, workdir, table, kT, rows)
    print(f"\ndone in {time.perf_counter() - t0:.0f} s; load at end {os.getloadavg()}")


if __name__ == "__main__":
    main()
