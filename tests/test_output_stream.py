"""The trajectory written frame by frame (simulate(output=...), claysed.engine.output.FrameWriter):
the same file as the in-memory path writes, and a killed run resumes into it."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from claysed.engine import load_config, simulate
from claysed.engine.output import to_dataset, write_netcdf

CONFIGS = {
    "deterministic": {"particles": {"num_particles": 120}, "numerics": {"duration": 0.5, "frame_interval": 0.1}},
    "dlca": {"physics": {"brownian": True, "sticking": "contact", "double_layer_model": "none",
                         "van_der_waals_model": "none", "gravity": 0.0},
             "particles": {"num_particles": 200, "diameter_min": 2e-7, "diameter_max": 2e-7, "placement": "random",
                           "min_initial_gap": 1e-9},
             "domain": {"area_fraction": 0.05, "aspect_ratio": 1.0, "top_boundary": "periodic"},
             "numerics": {"duration": 0.05, "frame_interval": 0.01, "brownian_time_step": 1e-3,
                          "brownian_displacement": 1e-8, "interaction_cutoff": 2e-9, "neighbour_skin": 4e-7}},
}
IGNORED = {"history", "wall_time"}  # when each file was written, and how long it took


def _same_file(a, b):
    with xr.open_dataset(a, decode_times=False) as left, xr.open_dataset(b, decode_times=False) as right:
        assert set(left.variables) == set(right.variables)
        for name in left.variables:
            assert left[name].dtype == right[name].dtype, name
            assert np.array_equal(left[name].to_numpy(), right[name].to_numpy(), equal_nan=True), name
            assert left[name].attrs == right[name].attrs, name
        assert {k: v for k, v in left.attrs.items() if k not in IGNORED} == \
               {k: v for k, v in right.attrs.items() if k not in IGNORED}
        assert left.sizes == right.sizes


@pytest.mark.parametrize("name", CONFIGS)
def test_streamed_file_equals_the_in_memory_one(tmp_path, name):
    cfg = load_config(CONFIGS[name])
    whole = simulate(cfg, progress=False)
    write_netcdf(to_dataset(whole), tmp_path / "memory.nc")
    last = simulate(cfg, progress=False, output=tmp_path / "stream.nc")
    assert last.times.tolist() == [whole.times[-1]] and np.array_equal(last.x[0], whole.x[-1])
    assert not list(tmp_path.glob(".*partial"))
    _same_file(tmp_path / "memory.nc", tmp_path / "stream.nc")
    import netCDF4

    with netCDF4.Dataset(tmp_path / "stream.nc") as nc:  # one compressed chunk per frame
        assert nc["x"].chunking() == [1, whole.x.shape[1]] and nc["x"].filters()["zlib"]
        assert nc.dimensions["time"].isunlimited()


def test_killed_streamed_run_resumes_into_its_partial_file(tmp_path, monkeypatch):
    from claysed.engine import heun

    raw = dict(CONFIGS["deterministic"])
    raw["numerics"] = dict(raw["numerics"], checkpoint_interval=1e-6)
    cfg = load_config(raw)
    simulate(cfg, progress=False, output=tmp_path / "whole.nc")
    checkpoint, out = tmp_path / "run.checkpoint.npz", tmp_path / "run.nc"
    calls, real = {"n": 0}, heun.advance

    def crashing(*args):
        calls["n"] += 1
        if calls["n"] == 4:
            raise KeyboardInterrupt  # a kill between frames 3 and 4
        return real(*args)

    monkeypatch.setattr(heun, "advance", crashing)
    with pytest.raises(KeyboardInterrupt):
        simulate(cfg, progress=False, checkpoint=checkpoint, output=out)
    monkeypatch.setattr(heun, "advance", real)
    assert checkpoint.exists() and (tmp_path / ".run.nc.partial").exists() and not out.exists()
    with pytest.raises(Exception, match="kept its frames|streamed its frames"):
        simulate(cfg, progress=False, checkpoint=checkpoint, resume=True)
    simulate(cfg, progress=False, checkpoint=checkpoint, resume=True, output=out)
    assert out.exists() and not checkpoint.exists()
    _same_file(tmp_path / "whole.nc", out)


def test_streamed_frames_are_not_kept_in_memory(tmp_path):
    # a streamed run holds one frame: the writer's per-frame variables have no HDF5 chunk
    # cache (netCDF's default, 64 MiB per variable, would keep the written frames, nearly a
    # 10^5-particle 7 s trajectory), on a new file and on a partial file reopened to resume
    from claysed.engine.initial import make_initial_state
    from claysed.engine.output import FrameWriter

    initial = make_initial_state(load_config(CONFIGS["deterministic"]))
    frame = {name: np.zeros(initial.radius.size) for name in ("x", "y", "aggregate_id", "deposited", "image_x")}
    for resume in (False, True):
        writer = FrameWriter(tmp_path / "t.nc", initial, periodic_y=False, resume=resume)
        assert writer.names and set(writer.names) <= set(frame) | {"image_y"}
        for name in writer.names:
            assert writer.nc[name].get_var_chunk_cache()[0] == 0, name
        writer.write(int(resume), float(resume), frame)
        writer.abandon()
