"""``claysed simulate CONFIG.yaml -o trajectory.nc``: one run of the DEM engine."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path


def add_parser(subparsers) -> None:
    parser = subparsers.add_parser(
        "simulate",
        help="run one DEM simulation and write its trajectory (netCDF)",
        description="Run one DEM simulation described by a YAML config (sections physics, particles, "
        "domain, numerics, and seed; see docs/engine.md) and write the trajectory as netCDF. With "
        "--continue-from TRAJ instead of a config, extend a finished run: its frames are kept and the run "
        "goes on from its last frame to a longer --set numerics.duration=...",
    )
    parser.add_argument("config", type=Path, nargs="?", default=None,
                        help="run config (YAML; example: config/run.yaml); not with --continue-from, which "
                             "takes the run's own config")
    parser.add_argument("-o", "--output", type=Path, default=None,
                        help="trajectory file to write (.nc); its directory is created if missing")
    parser.add_argument("--print-config", action="store_true",
                        help="print the complete run config (every key; the defaults without CONFIG, else CONFIG "
                        "with --set applied) as YAML and exit without running")
    parser.add_argument("--checkpoint", type=Path, default=None,
                        help="checkpoint file (default: OUTPUT with suffix .checkpoint.npz)")
    parser.add_argument("--resume", action="store_true",
                        help="continue a killed run from its checkpoint (an error if there is none)")
    parser.add_argument("--continue-from", type=Path, default=None, metavar="TRAJ",
                        help="extend the finished run TRAJ (a claysed trajectory) to a longer "
                        "--set numerics.duration=...; OUTPUT may be TRAJ itself (replaced atomically)")
    parser.add_argument("--quiet", action="store_true", help="no progress output")
    parser.add_argument("--threads", type=_threads, default=1,
                        help="threads of the pair-force loop (default 1; used from 2,000 particles on; at most "
                        "the cores Numba sees, NUMBA_NUM_THREADS). The trajectory does not depend on it; use "
                        "more than 1 only on otherwise idle cores (docs/engine.md, Threads)")
    parser.add_argument("--set", metavar="SECTION.KEY=VALUE", action="append", default=[],
                        help="override one config value (YAML syntax), e.g. --set physics.ionic_strength=0.01")
    parser.set_defaults(func=run)


def _check_writable(path: Path, what: str) -> None:
    """Refuse, before a long run, an output that could not be written at its end."""
    import tempfile

    from claysed.errors import ConfigError

    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=path.parent, prefix=f".{path.name}.probe"):
            pass
    except OSError as error:
        raise ConfigError(f"cannot write the {what} {str(path)!r}: {error.strerror or error}") from None
    if path.is_dir():
        raise ConfigError(f"the {what} {str(path)!r} is a directory")


def _threads(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f"--threads must be a whole number >= 1, got {text!r}")
    return value


def _apply_overrides(raw: dict, overrides: list[str]) -> dict:
    import yaml

    from claysed.errors import ConfigError

    for item in overrides:
        key, sep, value = item.partition("=")
        if not sep:
            raise ConfigError(f"--set needs SECTION.KEY=VALUE, got {item!r}")
        parts = key.split(".")
        target = raw
        for part in parts[:-1]:
            target = target.setdefault(part, {})
            if not isinstance(target, dict):
                raise ConfigError(f"--set {key}: {part} is not a section")
        try:
            target[parts[-1]] = yaml.safe_load(value)
        except yaml.YAMLError as error:
            raise ConfigError(f"--set {key}: value {value!r} is not valid YAML: {' '.join(str(error).split())}") from None
    return raw


# What --set may change when a run is continued: anything else would make the frames before
# and after the continuation belong to different runs.
CONTINUE_KEYS = ("numerics.duration", "numerics.checkpoint_interval")


def _continuation(path: Path, overrides: list[str]):
    """(config, Continuation, attributes) of a finished run extended by ``overrides``."""
    from claysed.engine.config import load_config
    from claysed.engine.output import read_continuation
    from claysed.errors import ConfigError

    raw, initial, attrs = read_continuation(path)
    before = load_config(raw).flat_attributes()
    config = load_config(_apply_overrides(raw, overrides))
    changed = sorted(k for k, v in config.flat_attributes().items() if v != before[k] and k not in CONTINUE_KEYS)
    if changed:
        raise ConfigError(f"--continue-from: only {' and '.join(CONTINUE_KEYS)} may change, not "
                          f"{', '.join(changed)} (the frames of {str(path)!r} were made with its own value)")
    last = float(initial.times[-1])
    if config.numerics.duration <= last * (1 + 1e-12):
        raise ConfigError(f"--continue-from: numerics.duration = {config.numerics.duration:g} s must exceed the last "
                          f"frame of {str(path)!r}, t = {last:g} s (give --set numerics.duration=...)")
    return config, initial, attrs


# top-level keys of the study config (config/config.yaml, read by Snakemake), not of a run
_STUDY_KEYS = {"simulation", "sweeps", "seeds", "force_study", "analysis", "figures", "reproduction"}


def _read_run_config(path: Path) -> dict:
    import yaml

    from claysed.engine.config import yaml_error_message
    from claysed.errors import ConfigError

    if not path.is_file():
        raise ConfigError(f"config file {str(path)!r} does not exist")
    try:
        raw = yaml.safe_load(path.read_text()) or {}
    except yaml.YAMLError as error:
        raise ConfigError(yaml_error_message(path, error)) from None
    if not isinstance(raw, dict):
        raise ConfigError(f"config file {str(path)!r} must hold a mapping")
    if _STUDY_KEYS & set(raw):
        raise ConfigError(
            f"config file {str(path)!r} is a study config for snakemake (it has "
            f"{', '.join(sorted(_STUDY_KEYS & set(raw)))}); a run config has the sections physics, particles, "
            "domain, numerics and seed: see config/run.yaml or `claysed simulate --print-config`")
    return raw


def run(args: argparse.Namespace) -> int:
    import yaml

    from claysed.engine import simulate
    from claysed.engine.config import load_config
    from claysed.engine.output import to_dataset, write_netcdf
    from claysed.errors import ConfigError

    initial = previous = None
    if args.continue_from is not None:
        if args.config is not None:
            raise ConfigError("give a run config or --continue-from TRAJ, not both (a continued run keeps "
                              "the config its trajectory records)")
        if args.output is None:
            raise ConfigError("claysed simulate --continue-from needs -o OUTPUT (it may be the same file)")
        config, initial, previous = _continuation(args.continue_from, args.set)
    else:
        raw = {} if args.config is None else _read_run_config(args.config)
        config = load_config(_apply_overrides(raw, args.set))
        if args.print_config:
            sys.stdout.write(yaml.safe_dump(config.to_dict(), sort_keys=False))
            return 0
        if args.config is None or args.output is None:
            raise ConfigError("claysed simulate needs a run config and -o OUTPUT (or --print-config); "
                              "example: claysed simulate config/run.yaml -o trajectory.nc")
    checkpoint = args.checkpoint or args.output.with_suffix(".checkpoint.npz")
    if args.resume and not checkpoint.exists():
        hint = (f"{str(args.output)!r} is a finished run: extend it with --continue-from {args.output} "
                "--set numerics.duration=..." if args.output.exists() else "run without --resume to start")
        raise ConfigError(f"--resume: there is no checkpoint {str(checkpoint)!r} to resume from; {hint}")
    _check_writable(args.output, "output")
    _check_writable(checkpoint, "checkpoint")
    import numba

    if args.threads > numba.get_num_threads():
        print(f"claysed simulate: --threads {args.threads} is more than the {numba.get_num_threads()} threads "
              f"Numba has (NUMBA_NUM_THREADS); using {numba.get_num_threads()}", file=sys.stderr)
    # a new run streams its frames into the file (never all in memory); a continued one
    # already holds the old frames, and its history and wall time add up
    stream = previous is None
    traj = simulate(config, checkpoint=checkpoint, resume=args.resume, progress=not args.quiet,
                    threads=args.threads, initial=initial, output=args.output if stream else None)
    if not stream:
        dataset = to_dataset(traj)
        dataset.attrs["history"] = (f"{previous.get('history', '')}\n{dataset.attrs['history']} "
                                    f"--continue-from {args.continue_from} (from t = {initial.times[-1]:g} s)")
        dataset.attrs["wall_time"] = float(previous.get("wall_time", 0.0)) + traj.wall_time
        write_netcdf(dataset, args.output)
    if not args.quiet:
        from claysed.engine.run import frame_times

        c = traj.counters
        frames = frame_times(config.numerics.duration, config.numerics.frame_interval).size if stream \
            else traj.times.size
        print(f"claysed simulate: wrote {args.output} ({frames} frames, {traj.initial.radius.size} particles; "
              f"{c['steps']} steps, {c['primary_bonds']} primary and {c['secondary_bonds']} secondary bonds, "
              f"{c['depositions']} depositions, "
              f"{traj.wall_time:.1f} s wall)", file=sys.stderr)
    return 0
