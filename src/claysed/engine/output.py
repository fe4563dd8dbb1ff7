"""The trajectory file: an xarray Dataset written as compressed netCDF4, atomically.

Layout (docs/engine.md has the full list): dims ``time``, ``particle``; ``x``, ``y``,
``aggregate_id``, ``deposited``, ``image_x`` per frame and particle; ``radius``, ``surface_potential``
per particle; every physical and numerical parameter as a global attribute (flattened
``section.key`` names) plus the headline ones (``ionic_strength``, ``box_width``, ...)
that the analysis reads.  Units are CF/UDUNITS strings.
"""

from __future__ import annotations

import os
from datetime import datetime, timezone
from pathlib import Path

import numpy as np
import xarray as xr

from claysed import __version__, quantities
from claysed.engine.run import BROWNIAN_METHOD, METHOD, Trajectory

# The CF version the trajectory follows; tests/test_reliability_output.py checks each file
# written against this version's suite of the IOOS compliance-checker.
CONVENTIONS = "CF-1.11"

# CF requires a coordinate named time to be a date: "<unit> since <reference date>".  The
# simulated time is elapsed seconds from the start of the run, so the reference date is
# nominal.  Readers that want plain seconds open the file with decode_times=False
# (claysed.analysis.read_trajectory does); xarray's default decodes datetime64 values.
TIME_UNITS = "seconds since 1970-01-01 00:00:00"
TIME_ATTRS = {
    "units": TIME_UNITS, "calendar": "standard", "units_metadata": "leap_seconds: none",
    "standard_name": "time", "axis": "T",
    "long_name": "simulated time since the start of the run",
    "comment": "elapsed simulated seconds; the reference date is nominal (CF requires one)",
}

_PARAMETER_UNITS = {
    "physics.ionic_strength": "mol/L", "physics.surface_potential": "V", "physics.hamaker_constant": "J",
    "physics.temperature": "K", "physics.relative_permittivity": "1", "physics.viscosity": "Pa s",
    "physics.water_density": "kg m-3", "physics.solid_density": "kg m-3", "physics.gravity": "m s-2",
    "physics.born_gap": "m", "physics.born_stiffness": "N m-1", "physics.double_layer_prefactor_scale": "1",
    "particles.diameter_min": "m", "particles.diameter_max": "m", "particles.min_initial_gap": "m",
    "domain.area_fraction": "1", "domain.aspect_ratio": "1", "domain.box_width": "m", "domain.box_height": "m",
    "numerics.duration": "s", "numerics.frame_interval": "s", "numerics.capture_gap": "m",
    "numerics.interaction_cutoff": "m", "numerics.neighbour_skin": "m", "numerics.stiffness_factor": "1", "numerics.secondary_bond_rate": "s-1",
    "numerics.displacement_fraction": "1", "numerics.max_time_step": "s", "numerics.min_time_step": "s",
    "numerics.max_born_penetration": "m", "numerics.checkpoint_interval": "s", "numerics.fixed_time_step": "s", "numerics.bonding": "1",
    "physics.brownian": "1", "numerics.brownian_time_step": "s", "numerics.brownian_inner_gap": "m",
    "numerics.brownian_displacement": "m",
}


# Per-frame variables: (name, netCDF type, attributes)
_IMAGE_Y_ATTRS = {"units": "1", "long_name": "periodic image of y (domain.top_boundary: periodic)",
                  "comment": "unwrapped y = y + image_y * box_height"}


def _frame_variables(periodic_y: bool):
    out = [("x", "f8", quantities.attrs("x")), ("y", "f8", quantities.attrs("y")),
           ("aggregate_id", "i4", {"units": "1", "long_name": "rigid cluster label (lowest member index)"}),
           ("deposited", "i1", {"units": "1", "long_name": "1 once the particle's cluster rests on the floor"}),
           ("image_x", "i4", {"units": "1", "long_name": "periodic image of x (0 with side walls)",
                              "comment": "unwrapped x = x + image_x * box_width"})]
    return out + [("image_y", "i4", _IMAGE_Y_ATTRS)] if periodic_y else out


_BOND_TIME_ATTRS = {"units": "s", "long_name": "time the particle first bonded to another (NaN: never)"}
_PARTICLE_ATTRS = {"long_name": "particle index", "units": "1"}


def to_dataset(traj: Trajectory) -> xr.Dataset:
    """The trajectory as a self-describing Dataset (SI units, CF-style attributes)."""
    n = traj.initial.radius.size
    ds = xr.Dataset(
        {
            "x": (("time", "particle"), traj.x, quantities.attrs("x")),
            "y": (("time", "particle"), traj.y, quantities.attrs("y")),
            "aggregate_id": (("time", "particle"), traj.aggregate_id,
                             {"units": "1", "long_name": "rigid cluster label (lowest member index)"}),
            "deposited": (("time", "particle"), traj.deposited,
                          {"units": "1", "long_name": "1 once the particle's cluster rests on the floor"}),
            "image_x": (("time", "particle"),
                        traj.image_x if traj.image_x is not None else np.zeros(traj.x.shape, np.int32),
                        {"units": "1", "long_name": "periodic image of x (0 with side walls)",
                         "comment": "unwrapped x = x + image_x * box_width"}),
            "radius": (("particle",), traj.initial.radius, quantities.attrs("radius")),
            "bond_time": (("particle",), traj.bond_time, _BOND_TIME_ATTRS),
            "surface_potential": (("particle",), traj.initial.surface_potential, quantities.attrs("surface_potential")),
        },
        coords={
            "time": ("time", traj.times, TIME_ATTRS),
            "particle": ("particle", np.arange(n, dtype=np.int32), _PARTICLE_ATTRS),
        },
    )
    if traj.image_y is not None:
        ds["image_y"] = (("time", "particle"), traj.image_y, _IMAGE_Y_ATTRS)
    ds.attrs.update(global_attributes(traj))
    return ds


def global_attributes(traj: Trajectory) -> dict:
    """The file's global attributes: conventions, provenance, the headline values the
    analysis reads, the counters and every config value (``section.key``) with units."""
    cfg = traj.config
    attrs = {
        "Conventions": CONVENTIONS,
        "title": "claysed trajectory: kaolinite particles settling with DLVO forces",
        "source": f"claysed {__version__}",
        "history": f"{datetime.now(timezone.utc).strftime('%Y-%m-%dT%H:%M:%SZ')} claysed {__version__} simulate",
        "claysed_version": __version__,
        "method": BROWNIAN_METHOD if cfg.physics.brownian else METHOD,
        "seed": cfg.seed,
        "box_width": traj.initial.box_width,
        "box_height": traj.initial.box_height,
        "periodic_x": int(cfg.domain.side_boundary == "periodic"),
        "periodic_y": int(cfg.domain.top_boundary == "periodic"),
        "ionic_strength": cfg.physics.ionic_strength,
        "surface_potential": cfg.physics.surface_potential,
        "solid_density": cfg.physics.solid_density,
        "water_density": cfg.physics.water_density,
        "debye_length": traj.debye_length,
        "wall_time": traj.wall_time,
    }
    if cfg.physics.brownian:
        attrs["brownian_inner_gap_used"] = traj.inner_gap
    attrs.update({f"counter.{k}": v for k, v in traj.counters.items()})
    attrs.update(cfg.flat_attributes())
    attrs["units"] = "; ".join(f"{k}: {u}" for k, u in _PARAMETER_UNITS.items()) + (
        "; box_width: m; box_height: m; ionic_strength: mol/L; surface_potential: V; solid_density: kg m-3;"
        " water_density: kg m-3; debye_length: m; wall_time: s; brownian_inner_gap_used: m")
    return attrs


class FrameWriter:
    """The trajectory file written frame by frame: netCDF4 with an unlimited ``time``
    dimension, each per-frame variable zlib-compressed in chunks of one frame, so a run
    never holds more than its current frame.  The file is built as ``.<name>.partial``
    beside ``path`` and renamed onto it by :meth:`close` (atomic); a resumed run reopens
    the partial file and writes on from its checkpoint's frame.  The layout, variables and
    attributes are those of :func:`to_dataset` (tests/test_output_stream.py compares them)."""

    def __init__(self, path, initial, periodic_y: bool, resume: bool = False):
        import netCDF4

        self.path = Path(path)
        self.partial = self.path.with_name(f".{self.path.name}.partial")
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.names = [name for name, _, _ in _frame_variables(periodic_y)]
        if resume and self.partial.exists():
            self.nc = netCDF4.Dataset(self.partial, "a")
            self._uncached()
            return
        n = initial.radius.size
        nc = self.nc = netCDF4.Dataset(self.partial, "w", format="NETCDF4")
        nc.createDimension("time", None)
        nc.createDimension("particle", n)
        time = nc.createVariable("time", "f8", ("time",), fill_value=False)  # CF 2.5.1: no fill on coordinates
        time.setncatts(TIME_ATTRS)
        particle = nc.createVariable("particle", "i4", ("particle",), fill_value=False)
        particle.setncatts(_PARTICLE_ATTRS)
        particle[:] = np.arange(n, dtype=np.int32)
        for name, kind, attrs in _frame_variables(periodic_y):
            fill = np.nan if kind == "f8" else False  # as xarray writes floats: NaN fill
            var = nc.createVariable(name, kind, ("time", "particle"), zlib=True, complevel=4,
                                    chunksizes=(1, n), fill_value=fill)
            var.setncatts(attrs)
        for name, values, attrs in (("radius", initial.radius, quantities.attrs("radius")),
                                    ("surface_potential", initial.surface_potential,
                                     quantities.attrs("surface_potential"))):
            var = nc.createVariable(name, "f8", ("particle",), zlib=True, complevel=4, fill_value=np.nan)
            var.setncatts(attrs)
            var[:] = values
        var = nc.createVariable("bond_time", "f8", ("particle",), zlib=True, complevel=4, fill_value=np.nan)
        var.setncatts(_BOND_TIME_ATTRS)
        self._uncached()

    def _uncached(self) -> None:
        """No chunk cache for the per-frame variables: each write fills one whole chunk (a
        frame), which HDF5 then compresses and writes at once.  netCDF's default cache
        (64 MiB per variable with netCDF-C 4.10) would keep up to 64 MiB of written frames
        of each variable in memory: at 10^4-10^5 particles, about the whole uncompressed
        trajectory of a 7 s run (docs/engine.md, "Scale", session 9)."""
        for name in self.names:
            self.nc[name].set_var_chunk_cache(size=0, nelems=1, preemption=1.0)

    def write(self, k: int, t: float, frame: dict) -> None:
        """Frame k at time t (s): ``frame`` maps each per-frame variable to its (N,) values."""
        self.nc["time"][k] = t
        for name in self.names:
            self.nc[name][k, :] = frame[name]

    def sync(self) -> None:
        """Flush the frames written so far to disk (before a checkpoint that counts them)."""
        self.nc.sync()

    def close(self, traj: Trajectory, frames: int) -> Path:
        """Write the per-particle ``bond_time`` and the global attributes of ``traj``, keep
        the first ``frames`` frames, and rename the file onto its path."""
        if self.nc["time"].size != frames:
            raise RuntimeError(f"{self.partial}: {self.nc['time'].size} frames written, {frames} expected")
        self.nc["bond_time"][:] = traj.bond_time
        self.nc.setncatts({k: (np.int64(v) if isinstance(v, (bool, int)) and not isinstance(v, np.generic) else v)
                           for k, v in global_attributes(traj).items()})
        self.nc.close()
        os.replace(self.partial, self.path)
        return self.path

    def abandon(self) -> None:
        """Close the partial file and leave it for a resume (the run stopped early)."""
        if self.nc.isopen():
            self.nc.sync()
            self.nc.close()


def write_netcdf(ds: xr.Dataset, path: str | Path) -> Path:
    """Write ``ds`` with zlib compression to a temporary file, then rename onto ``path``."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
    encoding = {name: {"zlib": True, "complevel": 4} for name in ds.data_vars}
    # CF 2.5.1: coordinate variables must not have a _FillValue (xarray adds NaN to floats)
    encoding.update({name: {"_FillValue": None} for name in ds.coords})
    try:
        ds.to_netcdf(tmp, engine="netcdf4", format="NETCDF4", encoding=encoding)
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()
    return path


def raw_config_from_attributes(attrs) -> dict:
    """The nested run config (for :func:`claysed.engine.load_config`) that a trajectory's
    global attributes record (the inverse of ``RunConfig.flat_attributes``)."""
    import dataclasses

    from claysed.engine.config import RunConfig

    def plain(value):
        value = value.item() if isinstance(value, np.generic) or (isinstance(value, np.ndarray) and value.size == 1) \
            else value
        return None if isinstance(value, str) and value == "" else value

    raw: dict = {"seed": plain(attrs["seed"])}
    defaults = RunConfig()
    for section in ("physics", "particles", "domain", "numerics"):
        raw[section] = {}
        for field in dataclasses.fields(getattr(defaults, section)):
            value = plain(attrs[f"{section}.{field.name}"])
            if isinstance(field.default, bool):
                value = bool(value)
            raw[section][field.name] = value
    return raw


def read_continuation(path):
    """``(raw_config, Continuation, attributes)`` of a finished claysed trajectory, or
    ConfigError naming the file.  The Continuation holds every frame;
    :func:`claysed.engine.simulate` with ``initial=`` goes on from the last one."""
    from claysed.analysis.io import read_trajectory
    from claysed.engine.initial import InitialState
    from claysed.engine.run import Continuation
    from claysed.errors import ConfigError

    ds = read_trajectory(path)
    missing = [v for v in ("aggregate_id", "deposited", "bond_time", "surface_potential") if v not in ds]
    missing += [a for a in ("seed", "method", "box_height", "numerics.duration") if a not in ds.attrs]
    if int(np.asarray(ds.attrs["periodic_x"]).item()) and "image_x" not in ds:
        missing.append("image_x (periodic sides: the unwrapped x)")
    if missing:
        raise ConfigError(f"{path}: cannot be continued, it lacks {', '.join(missing)}")
    if str(ds.attrs["method"]) != METHOD:
        raise ConfigError(f"{path}: made by the method {ds.attrs['method']!r}; this claysed continues {METHOD!r}")
    try:
        raw = raw_config_from_attributes(ds.attrs)
    except KeyError as error:
        raise ConfigError(f"{path}: cannot be continued, it lacks the attribute {error.args[0]}") from None
    x, y = ds["x"].to_numpy(), ds["y"].to_numpy()
    image = ds["image_x"].to_numpy().astype(np.int32) if "image_x" in ds else np.zeros(x.shape, np.int32)
    state = InitialState(x[0].copy(), y[0].copy(), ds["radius"].to_numpy(), ds["surface_potential"].to_numpy(),
                         float(ds.attrs["box_width"]), float(ds.attrs["box_height"]))
    counters = {k.removeprefix("counter."): int(v) for k, v in ds.attrs.items() if k.startswith("counter.")}
    return raw, Continuation(state, ds["time"].to_numpy().astype(float), x, y,
                             ds["aggregate_id"].to_numpy().astype(np.int32), ds["deposited"].to_numpy().astype(np.int8),
                             image, ds["bond_time"].to_numpy().astype(float), counters,
                             ds["image_y"].to_numpy().astype(np.int32) if "image_y" in ds else None), dict(ds.attrs)
