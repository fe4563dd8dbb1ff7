"""Diffusion-limited cluster-cluster aggregation in a box periodic in x and y
(docs/engine.md, "Diffusion-limited aggregation"; ../shared/BROWNIAN.md section 3).

The references are independent of the engine: brute-force minimum-image pair lists,
closed-form radii of gyration of chains and compact discs, and the literature value of the
2-D off-lattice DLCA fractal dimension (1.42 ± 0.03, Jullien, Kolb & Botet 1984; ≈ 1.45,
Meakin 1983).  The large system is benchmarks/dlca.py.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from claysed.analysis import fractal
from claysed.engine import load_config, neighbours, pairs, run, simulate
from claysed.engine.output import to_dataset, write_netcdf
from claysed.errors import ConfigError

DLCA = {"physics": {"brownian": True, "sticking": "contact", "double_layer_model": "none",
                    "van_der_waals_model": "none", "gravity": 0.0},
        "domain": {"top_boundary": "periodic"}}


def _dlca(n, duration, d=2e-7, step=0.1, seed=3, **domain):
    raw = {"physics": dict(DLCA["physics"]),
           "particles": {"num_particles": n, "diameter_min": d, "diameter_max": d, "placement": "random",
                         "min_initial_gap": 1e-9},
           "domain": {"area_fraction": 0.05, "aspect_ratio": 1.0, "top_boundary": "periodic", **domain},
           "numerics": {"duration": duration, "frame_interval": duration / 2, "brownian_time_step": min(1e-2, duration / 2),
                        "brownian_displacement": step * d, "interaction_cutoff": 2e-9, "neighbour_skin": 2 * d},
           "seed": seed}
    return load_config(raw)


@pytest.mark.parametrize("periodic", [(True, True), (False, True)])
def test_periodic_y_neighbour_list_is_the_minimum_image_brute_force(periodic):
    px, py = periodic
    rng = np.random.default_rng(5)
    n, w, h, reach = 300, 4e-5, 2e-5, 1e-6
    x, y = rng.uniform(0, w, n), rng.uniform(0, h, n)
    x[:30], y[:30] = rng.uniform(0, 2e-6, 30), rng.uniform(-1e-6, 1e-6, 30) % h  # a patch on the y seam
    x[30:40] += 3 * w  # unwrapped images
    y[40:50] -= 2 * h
    radius = np.full(n, 2e-7)
    start, idx = neighbours.build_neighbours(x, y, radius, np.arange(n), w, px, reach, h, py)
    found = {(i, int(j)) for i in range(n) for j in idx[start[i]:start[i + 1]]}
    dx = x[None, :] - x[:, None]
    if px:
        dx -= w * np.round(dx / w)
    dy = y[None, :] - y[:, None]
    dy -= h * np.round(dy / h)
    gap = np.hypot(dx, dy) - 4e-7
    expected = {(i, j) for i in range(n) for j in range(i + 1, n) if gap[i, j] < reach}
    assert found == expected and sum(1 for i, j in expected if abs(y[i] - y[j]) > h / 2) > 5


def test_fractal_fit_recovers_chains_and_compact_discs():
    # straight chains of N touching unit discs: R_g^2 = (N^2 - 1) / 3 (d = 2), D_f -> 1;
    # compact hexagonal patches: R_g ∝ N^(1/2), D_f -> 2 (closed forms, no engine)
    sizes = np.arange(20, 200, 10)
    chains = np.sqrt((sizes**2 - 1) / 3.0)
    fit = fractal.fractal_dimension(sizes, chains)
    assert abs(fit.dimension - 1.0) < 0.01 and fit.num_clusters == sizes.size
    x, y, labels = [], [], []
    for k, target in enumerate(sizes):
        a, b = np.meshgrid(np.arange(-20, 21), np.arange(-20, 21))
        px, py = (a + 0.5 * b).ravel() * 2.0, (b * np.sqrt(3.0)).ravel()
        order = np.argsort(px**2 + py**2, kind="stable")[:target]
        x.append(px[order] + 1e3 * k)
        y.append(py[order])
        labels.append(np.full(target, k))
    _, n, rg = fractal.cluster_gyration(np.concatenate(x), np.concatenate(y), np.ones(sizes.sum()),
                                        np.concatenate(labels))
    assert np.array_equal(n, sizes)
    assert abs(fractal.fractal_dimension(n, rg).dimension - 2.0) < 0.05
    with pytest.raises(ValueError, match="at least 4 clusters"):
        fractal.fractal_dimension(sizes[:3], chains[:3])


def test_pair_across_the_y_seam_sticks_and_unwraps(tmp_path):
    # two 1 um spheres 20 nm apart across y = 0 of a periodic box: the minimum image sees
    # them, they stick at contact, and the file's image_y puts them back in one piece
    path = tmp_path / "seam.csv"
    h = 2e-5
    pd.DataFrame({"x": [1e-5, 1e-5], "y": [0.51e-6, h - 0.51e-6], "diameter": [1e-6, 1e-6]}).to_csv(path, index=False)
    raw = {"physics": dict(DLCA["physics"]),
           "particles": {"initial_state_csv": str(path), "min_initial_gap": 1e-9},
           "domain": {"box_width": 2e-5, "box_height": h, "top_boundary": "periodic"},
           "numerics": {"duration": 0.2, "frame_interval": 0.1, "brownian_time_step": 1e-4,
                        "interaction_cutoff": 2e-9}}
    traj = simulate(load_config(raw), progress=False)
    assert traj.counters["barrier_captures"] == 1 and traj.aggregate_id[-1].tolist() == [0, 0]
    out = write_netcdf(to_dataset(traj), tmp_path / "seam.nc")
    import xarray as xr

    with xr.open_dataset(out, decode_times=False) as ds:
        assert int(ds.attrs["periodic_y"]) == 1
        assert np.all((ds["y"].to_numpy() >= 0) & (ds["y"].to_numpy() < h))
        _, sizes, rg = fractal.trajectory_clusters(ds)
    # touching at the capture move's gap (the Born gap: no forces): R_g = (d + gap) / 2
    assert sizes.tolist() == [2] and abs(rg[0] - 0.5e-6) < 1e-9
    # the exports: box periodic in y (Ly = box_height), y images, the bond across the seam
    import gsd.hoomd

    from claysed.export import export

    with gsd.hoomd.open(str(export(out, tmp_path / "seam.gsd")), "r") as frames:
        last = frames[-1]
        assert last.configuration.box[1] == pytest.approx(h / 1e-10, rel=1e-6)
        assert last.bonds.group.tolist() == [[0, 1]]
        box = np.asarray(last.configuration.box[:2], float)
        unwrapped = last.particles.position[:, :2].astype(float) + last.particles.image[:, :2] * box
        # centre distance d + Born gap = 10,006 angstrom (single precision: ~0.1 angstrom), not ~h
        assert abs(np.hypot(*(unwrapped[1] - unwrapped[0])) - 1.0006e4) < 1.0
    header = (export(out, tmp_path / "seam.xyz")).read_text().splitlines()[1]
    assert 'pbc="T T F"' in header and "image_x:I:1:image_y:I:1" in header


def test_periodic_y_and_contact_sticking_need_brownian_mode():
    with pytest.raises(ConfigError, match="physics.sticking"):
        load_config({"physics": {"sticking": "contact"}})
    with pytest.raises(ConfigError, match="domain.top_boundary"):
        load_config({"domain": {"top_boundary": "periodic"}})


def test_dlca_is_bit_identical_for_any_chunking(monkeypatch):
    monkeypatch.setattr(run, "force_chunks", lambda n, threads: pairs.chunk_bounds(n, threads))
    cfg = _dlca(400, 0.05)
    runs = [simulate(cfg, progress=False, threads=t) for t in (1, 3)]
    assert runs[0].counters["barrier_captures"] > 30
    for name in ("x", "y", "aggregate_id", "image_y"):
        assert np.array_equal(getattr(runs[0], name), getattr(runs[1], name)), name


def test_small_dlca_has_a_fractal_dimension_near_1_42():
    # 3,000 monodisperse 0.2 um discs at area fraction 0.05 for 2 s (120 diffusion times
    # d^2/D), the fastest cluster stepping 0.05 d rms: mean cluster ~17 members, ~120
    # clusters of >= 10.  The fit range starts at 10 members (the benchmark's 20 leaves too
    # few clusters here), so the band is wide: D_f must be compatible with 1.42 within 3
    # standard errors, and that error small enough (< 0.08) to tell cluster-cluster
    # aggregation from compact growth (2) and from particle-cluster DLA (1.71):
    # D_f + 3 SE < 1.71.  The 10^4-particle run with clusters >= 20 is benchmarks/dlca.py.
    traj = simulate(_dlca(3000, 2.0, step=0.05, seed=2), progress=False)
    x = traj.x[-1] + traj.image_x[-1] * traj.initial.box_width
    y = traj.y[-1] + traj.image_y[-1] * traj.initial.box_height
    _, sizes, rg = fractal.cluster_gyration(x, y, traj.initial.radius, traj.aggregate_id[-1])
    fit = fractal.fractal_dimension(sizes, rg, min_size=10)
    print(fit)
    assert fit.num_clusters >= 80 and fit.standard_error < 0.08
    assert abs(fit.dimension - 1.42) < 3 * fit.standard_error
    assert fit.dimension + 3 * fit.standard_error < 1.71
