"""Run one simulation: set up arrays, step through the frames, checkpoint, write netCDF.

This is the plain-Python side of the engine: it converts the validated
:class:`~claysed.engine.config.RunConfig` into the kernels' arrays (SI units throughout),
calls the integrator (:func:`claysed.engine.heun.advance`) once per stored frame, reports progress, and
writes checkpoints and the final trajectory atomically.
"""

from __future__ import annotations

import hashlib
import json
import logging
import math
import os
import sys
import time as wallclock
import zipfile
import zlib
from dataclasses import dataclass
from pathlib import Path

import numba
import numpy as np

from claysed import electrolyte
from claysed.engine import barrier, brownian, faults, heun, pairs
from claysed.engine import state as engine_state
from claysed.engine.config import RunConfig
from claysed.engine.initial import InitialState, check_initial_state, make_initial_state
from claysed.errors import ConfigError, SimulationError

log = logging.getLogger("claysed.simulate")

METHOD = "overdamped-rigid-capture"
BROWNIAN_METHOD = "brownian-rigid-clusters-splitting-probability"
CHECKPOINT_VERSION = 4  # 2: image_x per frame; 3: image_y per frame; 4: trap bonds and cores
# Fewer particles than this run serially whatever ``threads`` says: below it a parallel
# region's launch costs more than it saves (fixed-step mode, idle 2-core machine: 2 threads
# give 1.05x at 1,000 particles, 1.33x at 2,000 and 1.6x at 7,000).  The same chunks split
# the pair forces, the fixed-step Euler pass and the per-particle passes of a Brownian step.
PARALLEL_MIN_PARTICLES = 2000


def force_chunks(n: int, threads: int) -> np.ndarray:
    """Row chunks of the pair-force loop, of the fixed-step Euler pass and of the passes of
    a Brownian step (noise, moves, barrier candidates, list rebuilds, ...) for ``n``
    particles on ``threads`` threads (at most Numba's thread count, NUMBA_NUM_THREADS).
    Results are bit-identical for every chunking; only the wall time changes."""
    threads = max(1, min(int(threads), numba.get_num_threads()))
    return pairs.chunk_bounds(n, threads if n >= PARALLEL_MIN_PARTICLES else 1)


@dataclass
class Trajectory:
    """Everything a run produces, in SI units; see :func:`claysed.engine.output.to_dataset`."""

    config: RunConfig
    initial: InitialState
    times: np.ndarray  # (frames,) s
    x: np.ndarray  # (frames, N) m, wrapped into [0, box_width) when periodic
    y: np.ndarray  # (frames, N) m
    aggregate_id: np.ndarray  # (frames, N) int32, the engine's rigid-cluster label
    deposited: np.ndarray  # (frames, N) int8, 1 once the particle's cluster rests on the floor
    bond_time: np.ndarray  # (N,) s, when the particle first bonded to another (NaN: never)
    counters: dict[str, int]
    debye_length: float  # m
    wall_time: float  # s
    inner_gap: float = math.nan  # m, Brownian mode's inner gap (NaN: deterministic)
    # (frames, N) int32: periodic image of x, the engine's unwrapped x // box_width (0 with walls);
    # unwrapped x = x + image_x * box_width
    image_x: np.ndarray | None = None
    # (frames, N) int32: periodic image of y (domain.top_boundary: periodic; else 0), y wrapped
    # into [0, box_height) then; unwrapped y = y + image_y * box_height
    image_y: np.ndarray | None = None


@dataclass
class Continuation:
    """The frames of a finished run, to extend it (:func:`claysed.engine.output.read_continuation`).

    ``simulate(config, initial=...)`` keeps these frames as the first part of its
    trajectory and goes on from the last one: unwrapped x = x + image_x * box_width, y,
    the clusters (``aggregate_id``), their deposition, ``bond_time`` and the counters
    (whose step count keys Brownian mode's random numbers, so the stream continues).
    """

    state: InitialState  # radii, potentials, box, and the positions of frame 0
    times: np.ndarray  # (F,) s
    x: np.ndarray  # (F, N) m, wrapped
    y: np.ndarray  # (F, N) m
    aggregate_id: np.ndarray  # (F, N)
    deposited: np.ndarray  # (F, N)
    image_x: np.ndarray  # (F, N)
    bond_time: np.ndarray  # (N,) s
    counters: dict[str, int]
    image_y: np.ndarray | None = None  # (F, N); None: not periodic in y


def _setup(config: RunConfig, state: InitialState, x, y, label, mobile, bond_time, thermal_energy_scale=1.0):
    """The kernels' records (state.Params, state.Bodies, state.Work) and the Debye length.
    In Brownian mode this chooses and checks the inner gap (:func:`barrier.inner_gap`)."""
    params = engine_state.make_params(config, state.box_width, state.box_height)
    if config.physics.brownian:
        params = params._replace(kT=params.kT * thermal_energy_scale)
        h_q = barrier.inner_gap(config, state.radius, state.surface_potential, params)
        params = engine_state.make_params(config, state.box_width, state.box_height, inner_gap=h_q)
        params = params._replace(kT=params.kT * thermal_energy_scale)
    bodies = engine_state.make_bodies(config, state, x, y, label, mobile, bond_time)
    ph = config.physics
    debye = float(electrolyte.debye_length(ph.ionic_strength, ph.temperature, ph.relative_permittivity))
    return params, bodies, engine_state.new_work(label, params), debye


def preflight(config: RunConfig) -> None:
    """Every check that needs the initial state, done without running: the initial
    positions, and in Brownian mode the inner gap and the method's limits
    (:func:`claysed.engine.barrier.inner_gap`).  Raises ConfigError naming the key."""
    state = make_initial_state(config)
    check_initial_state(state, config.domain.side_boundary == "periodic",
                        config.physics.born_gap - config.numerics.max_born_penetration,
                        config.domain.top_boundary == "periodic")
    if config.physics.brownian:
        n = state.radius.size
        _setup(config, state, state.x.copy(), state.y.copy(), np.arange(n), np.ones(n, np.bool_), np.full(n, np.nan))


def frame_times(duration: float, interval: float) -> np.ndarray:
    """0, interval, 2 interval, ..., ending exactly at ``duration``."""
    count = int(math.floor(duration / interval * (1 + 1e-12)))
    times = interval * np.arange(count + 1)
    if duration - times[-1] > 1e-9 * interval:
        times = np.append(times, duration)
    times[-1] = min(times[-1], duration)
    return times


def config_digest(config: RunConfig) -> str:
    """SHA-256 of the canonical JSON of the config: ties checkpoints to their run."""
    text = json.dumps(config.to_dict(), sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()


_COUNTER_NAMES = engine_state.COUNTER_NAMES

_FAULTS = {
    faults.FAULT_NONFINITE_FORCE: "non-finite force",
    faults.FAULT_BORN_PENETRATION: "Born-wall penetration beyond numerics.max_born_penetration",
    faults.FAULT_STEP_COLLAPSE: "time step collapsed below numerics.min_time_step",
    faults.FAULT_LEFT_DOMAIN: "particle left the domain",
    faults.FAULT_STEP_LIMIT: "step limit reached",
}


def _who(i: float, j: float) -> str:
    """The parties of a fault record: particles, a particle and the floor, or nobody."""
    i, j = int(i), int(j)
    if j == faults.WALL_FLOOR:
        return f"particle {i} and the floor"
    if j >= 0:
        return f"particles {i} and {j}"
    return f"particle {i}" if i >= 0 else "no particle pair or wall limits the step"


def _raise_fault(status: int, fault: np.ndarray) -> None:
    t, i, j, value, dt = fault
    what = _FAULTS.get(status, f"fault {status}")
    parts = [f"simulation stopped at t = {t:.6g} s: {what}", _who(i, j)]
    if status == faults.FAULT_STEP_COLLAPSE:
        parts.append(f"dt = {dt:.3g} s, limiting gap {value:.3g} m")
    elif status == faults.FAULT_BORN_PENETRATION:
        parts.append(f"gap = {value:.4g} m")
    elif status == faults.FAULT_LEFT_DOMAIN:  # above 100 box heights, or a non-finite position
        parts.append(f"y = {value:.4g} m")
    elif status == faults.FAULT_NONFINITE_FORCE:
        parts.append(f"force value = {value:.4g} N")
    raise SimulationError("; ".join(parts))


class _Progress:
    """tqdm bar in simulated seconds on a terminal; plain log lines every 10 % otherwise."""

    def __init__(self, total: float, enabled: bool):
        self.total, self.done, self.next_report = total, 0.0, 0.1
        self.bar = None
        self.enabled = enabled
        self.start = wallclock.perf_counter()
        if enabled and sys.stderr.isatty():
            from tqdm import tqdm

            self.bar = tqdm(total=total, unit="sim s", unit_scale=False, dynamic_ncols=True,
                            bar_format="{l_bar}{bar}| {n:.3f}/{total:.3f} sim s [{elapsed}<{remaining}]")

    def update(self, t: float, info: str) -> None:
        if self.bar is not None:
            self.bar.update(t - self.done)
            self.bar.set_postfix_str(info, refresh=False)
        elif self.enabled and t >= self.next_report * self.total - 1e-12:
            elapsed = wallclock.perf_counter() - self.start
            eta = elapsed * (self.total - t) / max(t, 1e-300)
            print(f"claysed simulate: t = {t:.3f}/{self.total:.3f} s ({100 * t / self.total:.0f} %), "
                  f"{info}, elapsed {elapsed:.1f} s, ETA {eta:.1f} s", file=sys.stderr, flush=True)
            while self.next_report * self.total <= t + 1e-12:
                self.next_report += 0.1
        self.done = t

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


_TRAP_FIELDS = ("core", "i", "j", "release", "fate", "count")  # traps.Traps arrays a checkpoint carries


def _write_checkpoint(path: Path, digest: str, frame: int, t: float, x, y, label, mobile,
                      xs, ys, ids, dep, counters, bond_time, img, img_y, traps, streamed=False) -> None:
    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
    with open(tmp, "wb") as handle:
        np.savez(handle, version=CHECKPOINT_VERSION, digest=digest, frame=frame, t=t, x=x, y=y,
                 label=label, mobile=mobile, xs=xs[: frame + 1], ys=ys[: frame + 1], ids=ids[: frame + 1],
                 dep=dep[: frame + 1], counters=counters, bond_time=bond_time, img=img[: frame + 1],
                 img_y=img_y[: frame + 1], streamed=streamed,
                 **{f"trap_{name}": getattr(traps, name) for name in _TRAP_FIELDS})
    os.replace(tmp, path)


def _read_checkpoint(path: Path, digest: str):
    try:
        data = np.load(path, allow_pickle=False)
        if int(data["version"]) != CHECKPOINT_VERSION or str(data["digest"]) != digest:
            raise ConfigError(f"checkpoint {str(path)!r} belongs to a different config; delete it to start over")
        return {k: data[k] for k in data.files}
    except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile, zlib.error) as error:  # truncated, garbled
        raise ConfigError(f"checkpoint {str(path)!r} cannot be read ({error}); delete it to start over") from None


def _store_frame(k, x, y, label, mobile, xs, ys, ids, dep, img, img_y, state, periodic, periodic_y) -> None:
    """Frame k of the engine's state: coordinates wrapped into the box along each periodic
    axis, with their image numbers (the engine keeps them unwrapped)."""
    xs[k] = np.mod(x, state.box_width) if periodic else x
    ys[k] = np.mod(y, state.box_height) if periodic_y else y
    ids[k], dep[k] = label, ~mobile[label]
    img[k] = np.floor_divide(x, state.box_width) if periodic else 0
    img_y[k] = np.floor_divide(y, state.box_height) if periodic_y else 0


_FRAME_NAMES = ("x", "y", "aggregate_id", "deposited", "image_x", "image_y")


def _row(k, xs, ys, ids, dep, img, img_y) -> dict:
    return dict(zip(_FRAME_NAMES, (xs[k], ys[k], ids[k], dep[k], img[k], img_y[k])))


def _frame_writer(output, state, periodic_y: bool, resume: bool = False):
    from claysed.engine.output import FrameWriter  # output imports this module

    writer = FrameWriter(output, state, periodic_y, resume=resume)
    if resume and writer.nc["time"].size == 0:
        raise ConfigError(f"the partial trajectory {str(writer.partial)!r} of the checkpoint is missing or empty; "
                          "delete the checkpoint to start over")
    return writer


def simulate(config: RunConfig, *, checkpoint: str | Path | None = None, resume: bool = False,
             progress: bool = True, max_steps_per_frame: int = 2_000_000_000,
             threads: int = 1, initial: Continuation | None = None,
             thermal_energy_scale: float = 1.0, output: str | Path | None = None) -> Trajectory:
    """Run the simulation described by ``config``.

    Parameters
    ----------
    config : RunConfig
    checkpoint : path, optional
        Where to write a checkpoint every ``numerics.checkpoint_interval`` seconds of wall
        time (and to read it from with ``resume``).  Removed when the run completes.
    resume : bool
        Continue from ``checkpoint`` if it exists; the result is identical to an
        uninterrupted run's.
    progress : bool
        Show a progress bar (terminal) or log lines (otherwise) on stderr.
    threads : int
        Threads of the pair-force loop, of the fixed-step Euler pass and of the
        per-particle passes of a Brownian step (serial below ``PARALLEL_MIN_PARTICLES``
        particles).  The trajectory does not depend on it.
        Default 1: on a machine whose cores are busy with other jobs (parallel Snakemake
        jobs), a thread that waits for a core stalls every parallel region, and 2 threads
        then run several times slower than 1.
    initial : Continuation, optional
        Extend a finished run: its frames are kept and the run goes on from the last one
        to ``numerics.duration`` (the frame times continue the run's own grid).
    thermal_energy_scale : float
        Brownian mode only, for tests of the zero-temperature limit: multiplies kT in the
        noise and in the barrier's splitting probabilities (the temperature itself, which
        also sets the Debye length, is refused outside 273-373 K).  1 is physics.
    output : path, optional
        Write the trajectory file frame by frame (:class:`claysed.engine.output.FrameWriter`:
        chunked, compressed, renamed onto ``output`` when the run completes; a resumed run
        writes on into the partial file).  The run then holds one frame, not all: the
        returned Trajectory has the last frame only.  Without it, every frame is kept and
        the caller writes the file (:func:`claysed.engine.output.write_netcdf`).
    """
    started = wallclock.perf_counter()
    state = make_initial_state(config) if initial is None else initial.state
    periodic = config.domain.side_boundary == "periodic"
    periodic_y = config.domain.top_boundary == "periodic"
    check_initial_state(state, periodic, config.physics.born_gap - config.numerics.max_born_penetration,
                        periodic_y)
    n = state.radius.size
    times = frame_times(config.numerics.duration, config.numerics.frame_interval)
    if initial is not None:
        times = np.concatenate([initial.times, times[times > initial.times[-1] + 1e-9 * config.numerics.frame_interval]])
    streaming = output is not None
    rows = 1 if streaming else times.size  # streaming: row 0 holds the current frame
    xs = np.empty((rows, n))
    ys = np.empty((rows, n))
    ids = np.empty((rows, n), np.int32)
    dep = np.empty((rows, n), np.int8)
    img = np.zeros((rows, n), np.int32)
    img_y = np.zeros((rows, n), np.int32)
    x = state.x.astype(np.float64).copy()
    y = state.y.astype(np.float64).copy()
    label = np.arange(n, dtype=np.int64)
    mobile = np.ones(n, dtype=np.bool_)
    bond_time = np.full(n, np.nan)
    counters = np.zeros(engine_state.NUM_COUNTERS, np.int64)
    first = 0
    digest = config_digest(config)
    checkpoint = Path(checkpoint) if checkpoint is not None else None
    saved = None
    writer = None
    if resume and checkpoint is not None and checkpoint.exists():
        saved = _read_checkpoint(checkpoint, digest)
        first = int(saved["frame"])
        if bool(saved["streamed"]) != streaming:
            raise ConfigError(f"checkpoint {str(checkpoint)!r} was written by a run that "
                              f"{'streamed its frames to a file' if saved['streamed'] else 'kept its frames'}; "
                              "resume it the same way, or delete it to start over")
        x, y, label, mobile = saved["x"], saved["y"], saved["label"], saved["mobile"].astype(np.bool_)
        if streaming:  # the frames are in the partial file, synced before the checkpoint
            writer = _frame_writer(output, state, periodic_y, resume=True)
        else:
            xs[: first + 1], ys[: first + 1] = saved["xs"], saved["ys"]
            ids[: first + 1], dep[: first + 1] = saved["ids"], saved["dep"]
            img[: first + 1], img_y[: first + 1] = saved["img"], saved["img_y"]
        counters[: saved["counters"].size] = saved["counters"]
        bond_time = saved["bond_time"]
        log.info("resumed from %s at t = %.6g s", checkpoint, times[first])
    elif initial is not None:
        first = initial.times.size - 1
        frames = (initial.x, initial.y, initial.aggregate_id, initial.deposited, initial.image_x,
                  initial.image_y if initial.image_y is not None else np.zeros(initial.x.shape, np.int32))
        if streaming:
            writer = _frame_writer(output, state, periodic_y)
            for k in range(first + 1):
                writer.write(k, float(times[k]), dict(zip(_FRAME_NAMES, (a[k] for a in frames))))
        else:
            for target, values in zip((xs, ys, ids, dep, img, img_y), frames):
                target[: first + 1] = values
        x = initial.x[-1] + initial.image_x[-1] * state.box_width
        y = initial.y[-1].astype(np.float64).copy()
        if initial.image_y is not None:
            y = y + initial.image_y[-1] * state.box_height
        label = initial.aggregate_id[-1].astype(np.int64)
        mobile = initial.deposited[-1] == 0  # every member of a cluster carries its root's flag
        bond_time = initial.bond_time.astype(np.float64).copy()
        counters = np.array([initial.counters.get(name, 0) for name in _COUNTER_NAMES], np.int64)
        log.info("continuing from t = %.6g s", times[first])
    else:
        _store_frame(0, x, y, label, mobile, xs, ys, ids, dep, img, img_y, state, periodic, periodic_y)
        if streaming:
            writer = _frame_writer(output, state, periodic_y)
            writer.write(0, float(times[0]), _row(0, xs, ys, ids, dep, img, img_y))
    params, bodies, work, debye = _setup(config, state, x, y, label, mobile, bond_time, thermal_energy_scale)
    if saved is not None:
        for name in _TRAP_FIELDS:
            getattr(work.traps, name)[:] = saved[f"trap_{name}"]
    integrator = brownian.advance if config.physics.brownian else heun.advance
    fault = np.zeros(5)
    bounds = force_chunks(n, threads)
    bar = _Progress(float(times[-1]), progress)
    bar.update(float(times[first]), "")
    last_checkpoint = wallclock.perf_counter()
    done = False
    try:
        for k in range(first + 1, times.size):
            status, _ = integrator(bodies, params, work, float(times[k - 1]), float(times[k]),
                                     max_steps_per_frame, counters, fault, bounds)
            if status != faults.OK:
                _raise_fault(status, fault)
            row = 0 if streaming else k
            _store_frame(row, x, y, label, mobile, xs, ys, ids, dep, img, img_y, state, periodic, periodic_y)
            if streaming:
                writer.write(k, float(times[k]), _row(0, xs, ys, ids, dep, img, img_y))
            clusters = np.unique(label).size
            bar.update(float(times[k]), f"{clusters} clusters, {int(counters[0])} steps")
            if checkpoint is not None and wallclock.perf_counter() - last_checkpoint > config.numerics.checkpoint_interval:
                if streaming:
                    writer.sync()  # the checkpoint counts the frames on disk
                _write_checkpoint(checkpoint, digest, k, float(times[k]), x, y, label, mobile, xs, ys, ids, dep,
                                  counters, bond_time, img, img_y, work.traps, streaming)
                last_checkpoint = wallclock.perf_counter()
        done = True
    finally:
        bar.close()
        if writer is not None and not done:
            writer.abandon()  # the partial file stays for --resume
    names = engine_state.COUNTER_NAMES
    traj = Trajectory(config, state, times[-1:] if streaming else times, xs, ys, ids, dep, bond_time,
                      dict(zip(names, map(int, counters))), debye, wallclock.perf_counter() - started,
                      inner_gap=params.inner_gap if config.physics.brownian else math.nan, image_x=img,
                      image_y=img_y if periodic_y else None)
    if streaming:
        writer.close(traj, times.size)
    if checkpoint is not None and checkpoint.exists():
        checkpoint.unlink()
    return traj
