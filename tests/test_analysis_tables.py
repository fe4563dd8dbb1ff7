"""Per-aggregate tables, settling velocity, trajectory reading and the CLI end to end."""

import json

import numpy as np
import pandas as pd
import pytest

from test_analysis_helpers import make_trajectory
from claysed.analysis.aggregates import aggregate_table, final_frame
from claysed.analysis.io import analyse_dataset, read_trajectory
from claysed.cli import main
from claysed.errors import ConfigError

R = 0.5e-6
RHO_S, RHO_W = 2650.0, 997.0


def hexagon(x0, y0, r=R):
    ang = np.arange(6) * np.pi / 3
    return (np.concatenate([[x0], x0 + 2 * r * np.cos(ang)]),
            np.concatenate([[y0], y0 + 2 * r * np.sin(ang)]))


def test_rigid_translation_settling_velocity_and_properties():
    # a packed hexagon (7 discs) falling rigidly 0.2 µm per 0.1 s, drifting sideways,
    # plus one free disc far away: v = 2 µm/s downward at every frame after the first
    t = np.array([0.0, 0.1, 0.2, 0.3])
    hx, hy = hexagon(4e-6, 10e-6)
    xs = np.array([np.append(hx + 0.05e-6 * k, 9e-6) for k in range(4)])
    ys = np.array([np.append(hy - 0.2e-6 * k, 3e-6) for k in range(4)])
    agg, ts = aggregate_table(xs, ys, np.full(8, R), t, 12e-6, True, RHO_S, RHO_W,
                              run_info={"run": "r"})
    assert len(agg) == 4 and agg["num_particles"].eq(7).all()
    assert np.isnan(agg["settling_velocity"].iloc[0])
    np.testing.assert_allclose(agg["settling_velocity"].iloc[1:], 2e-6, rtol=1e-9)
    assert agg["parent_label"].iloc[1:].eq(0).all()
    np.testing.assert_allclose(agg["aggregate_size"], 6 * R, rtol=1e-12)
    np.testing.assert_allclose(agg["solid_fraction_area2d"], 7 / 9, rtol=1e-12)
    np.testing.assert_allclose(agg["aggregate_density"], RHO_W + 7 / 9 * (RHO_S - RHO_W))
    np.testing.assert_allclose(agg["solid_mass"], 7 * RHO_S * 4 / 3 * np.pi * R**3)
    np.testing.assert_allclose(agg["lowest_height"], 10e-6 - np.sqrt(3) * R - R
                               - 0.2e-6 * np.arange(4), rtol=1e-12)
    np.testing.assert_allclose(agg["centroid_y"], 10e-6 - 0.2e-6 * np.arange(4))
    assert ts["num_aggregates"].tolist() == [1, 1, 1, 1]
    np.testing.assert_allclose(ts["fraction_aggregated"], 7 / 8)
    np.testing.assert_allclose(ts["mean_aggregate_size"], 6 * R)


def test_hexagon_across_periodic_seam_has_same_size():
    W = 12e-6
    hx, hy = hexagon(0.2e-6, 5e-6)  # centre disc near x = 0: members wrap to x ≈ W
    x = np.mod(hx, W)
    assert x.max() > W - 2e-6  # really split by the seam
    agg, _ = aggregate_table(x[None], hy[None], np.full(7, R), [0.0], W, True, RHO_S, RHO_W)
    assert len(agg) == 1
    assert agg["aggregate_size"].iloc[0] == pytest.approx(6 * R, rel=1e-12)
    assert agg["centroid_x"].iloc[0] == pytest.approx(0.2e-6, rel=1e-9)
    # without periodic sides the same positions are two groups (5 + 2 discs) far apart
    agg2, _ = aggregate_table(x[None], hy[None], np.full(7, R), [0.0], W, False, RHO_S, RHO_W)
    assert sorted(agg2["num_particles"]) == [2, 5] or sorted(agg2["num_particles"]) == [3, 4]


def test_min_particles_and_density_definition():
    x = np.array([1e-6, 1e-6 + 2 * R, 1e-6 + 4 * R, 8e-6])
    y = np.full(4, 3e-6)
    common = dict(box_width=12e-6, periodic_x=False, solid_density=RHO_S, water_density=RHO_W)
    a2, _ = aggregate_table(x[None], y[None], np.full(4, R), [0.0], **common)
    assert a2["num_particles"].tolist() == [3]
    a1, ts1 = aggregate_table(x[None], y[None], np.full(4, R), [0.0], min_particles=1, **common)
    assert sorted(a1["num_particles"].tolist()) == [1, 3]
    a4, ts4 = aggregate_table(x[None], y[None], np.full(4, R), [0.0], min_particles=4, **common)
    assert a4.empty and ts4["num_aggregates"].tolist() == [0]
    assert np.isnan(ts4["mean_aggregate_size"].iloc[0])
    a3d, _ = aggregate_table(x[None], y[None], np.full(4, R), [0.0],
                             density_definition="sphere3d", **common)
    # three collinear touching discs: R_circle = 3r, φ3d = 3/27
    assert a3d["aggregate_density"].iloc[0] == pytest.approx(RHO_W + 3 / 27 * (RHO_S - RHO_W))
    with pytest.raises(ConfigError):
        aggregate_table(x[None], y[None], np.full(4, R), [0.0], density_definition="foo", **common)


def test_final_frame_uses_timeseries():
    hx, hy = hexagon(4e-6, 5e-6)
    far = np.array([0.5e-6, 2e-6, 3.5e-6, 5e-6, 6.5e-6, 8e-6, 9.5e-6])  # apart
    xs = np.array([hx, far])
    ys = np.array([hy, np.full(7, 5e-6)])
    agg, ts = aggregate_table(xs, ys, np.full(7, R), [0.0, 1.0], 12e-6, True, RHO_S, RHO_W,
                              run_info={"run": "a"})
    assert agg["frame"].tolist() == [0]
    assert final_frame(agg, ts).empty
    assert len(final_frame(agg)) == 1  # without the time series it cannot know


def test_truncated_netcdf_is_config_error(tmp_path):
    ds = make_trajectory(np.zeros((2, 3)), np.ones((2, 3)) * 1e-6, np.full(3, R), [0, 1], 10e-6)
    good = tmp_path / "good.nc"
    ds.to_netcdf(good)
    bad = tmp_path / "truncated.nc"
    bad.write_bytes(good.read_bytes()[: len(good.read_bytes()) // 2])
    with pytest.raises(ConfigError, match="truncated.nc"):
        read_trajectory(bad)
    with pytest.raises(ConfigError, match="not found"):
        read_trajectory(tmp_path / "missing.nc")
    ds.drop_vars("radius").to_netcdf(tmp_path / "noradius.nc")
    with pytest.raises(ConfigError, match="radius"):
        read_trajectory(tmp_path / "noradius.nc")


def test_analysis_ignores_engine_aggregate_id():
    hx, hy = hexagon(4e-6, 5e-6)
    ds = make_trajectory(hx[None], hy[None], np.full(7, R), [0.0], 12e-6)
    ds["aggregate_id"][:] = np.arange(7)  # an engine claiming 7 singletons
    agg, _ = analyse_dataset(ds)
    assert agg["num_particles"].tolist() == [7]
    agg2, _ = analyse_dataset(ds.drop_vars("aggregate_id"))
    pd.testing.assert_frame_equal(agg, agg2)


def test_trajectory_periodic_in_y_is_refused_by_the_tables():
    # the tables unwrap aggregates across x only: a periodic-y run (DLCA) must not get
    # silently split aggregates; the error names the setting
    hx, hy = hexagon(4e-6, 5e-6)
    ds = make_trajectory(hx[None], hy[None], np.full(7, R), [0.0], 12e-6)
    agg, _ = analyse_dataset(ds)
    ds.attrs["periodic_y"] = 0  # a run with a floor or a top wall: the same tables
    pd.testing.assert_frame_equal(analyse_dataset(ds)[0], agg)
    ds.attrs["periodic_y"] = 1
    with pytest.raises(ConfigError, match="top_boundary"):
        analyse_dataset(ds)


def test_cli_end_to_end(tmp_path, capsys):
    # two frames: a hexagon across the seam plus a pair 5 Å apart plus a lone disc
    W = 12e-6
    hx, hy = hexagon(0.3e-6, 6e-6)
    x0 = np.concatenate([np.mod(hx, W), [5e-6, 5e-6 + 2 * R + 5e-10, 9e-6]])
    y0 = np.concatenate([hy, [2e-6, 2e-6, 8e-6]])
    xs = np.array([x0, x0])
    ys = np.array([y0, y0 - 0.1e-6])
    ds = make_trajectory(xs, ys, np.full(10, R), [0.0, 0.5], W, ionic_strength=1.0,
                         surface_potential=0.05, seed=3)
    path = tmp_path / "I1_psi50_s3.nc"
    ds.to_netcdf(path)
    out = tmp_path / "tables"
    assert main(["aggregates", str(path), "-o", str(out)]) == 0
    agg = pd.read_csv(out / "aggregates.csv")
    ts = pd.read_csv(out / "timeseries.csv")
    meta = json.loads((out / "aggregates.json").read_text())
    assert sorted(agg[agg.frame == 0]["num_particles"]) == [2, 7]
    assert ts["num_aggregates"].tolist() == [2, 2]
    np.testing.assert_allclose(agg[agg.frame == 1]["settling_velocity"], 0.2e-6)
    assert agg["run"].eq("I1_psi50_s3").all() and agg["ionic_strength"].eq(1.0).all()
    assert agg["density_definition"].eq("area2d").all()
    assert meta["tables"]["aggregates.csv"]["aggregate_size"]["units"] == "m"
    assert set(meta["tables"]["aggregates.csv"]) == set(agg.columns)
    assert meta["parameters"]["gap_threshold"] == 1e-9
    # the pair is 5 Å apart: with a 4 Å threshold it is no longer an aggregate
    assert main(["aggregates", str(path), "-o", str(out), "--gap-threshold", "4e-10",
                 "--density-definition", "gyration"]) == 0
    agg = pd.read_csv(out / "aggregates.csv")
    assert sorted(agg[agg.frame == 0]["num_particles"]) == [7]
    assert agg["density_definition"].eq("gyration").all()
    # a broken file is a one-line error naming the file, exit status 2
    (tmp_path / "junk.nc").write_text("not netcdf")
    assert main(["aggregates", str(tmp_path / "junk.nc"), "-o", str(out)]) == 2
    assert "junk.nc" in capsys.readouterr().err
