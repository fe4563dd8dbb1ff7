"""The well rule: pair energies of the run's force laws (U = -∫F) and the aggregates
they define, against adaptive quadrature and a brute-force double loop."""

import itertools

import numpy as np
import pytest
from scipy.integrate import quad

from test_analysis_helpers import make_trajectory
from claysed import constants, electrolyte, forces
from claysed.analysis.aggregates import aggregate_table
from claysed.analysis.clusters import describe_source, minimum_image
from claysed.analysis.energy import PairPhysics, pair_energies, pair_energy, well_labels
from claysed.analysis.io import analyse_dataset
from claysed.errors import ConfigError

KT = constants.BOLTZMANN * constants.TEMPERATURE


def physics(dl="hhf", vdw="hamaker", scale=1.0, ionic=0.1, cutoff=1e-6):
    return PairPhysics(double_layer_model=dl, van_der_waals_model=vdw, hamaker_constant=3.1e-20,
                       born_gap=6e-10, born_stiffness=100.0, double_layer_prefactor_scale=scale,
                       debye_length=float(electrolyte.debye_length(ionic)),
                       interaction_cutoff=cutoff)


def engine_force(s, r1, r2, psi1, psi2, p):
    """The engine's pair force at gap s: the laws with the prefactor-scaled permittivity of
    the double layer (kappa unscaled), zero from the cut-off on."""
    if s >= p.interaction_cutoff:
        return 0.0
    dl = forces.double_layer_force(s, r1, r2, psi1, psi2, p.debye_length, p.double_layer_model,
                                   p.temperature,
                                   p.relative_permittivity * p.double_layer_prefactor_scale)
    return (dl + forces.van_der_waals_force(s, r1, r2, p.hamaker_constant, p.van_der_waals_model)
            + forces.born_force(s, p.born_gap, p.born_stiffness))


def minus_integral_of_force(d, r1, r2, psi1, psi2, p):
    """U(d) = ∫_d^cutoff F(s) ds by adaptive quadrature in ln s (the reference)."""
    lo, hi = np.log(d), np.log(p.interaction_cutoff)
    points = [np.log(p.born_gap)] if d < p.born_gap else None
    value, _ = quad(lambda t: engine_force(np.exp(t), r1, r2, psi1, psi2, p) * np.exp(t),
                    lo, hi, points=points, limit=400, epsabs=0.0, epsrel=1e-11)
    return value


@pytest.mark.parametrize("dl,vdw,scale", [
    ("hhf", "hamaker", 1.0), ("paper_eq1", "hamaker", 1.0), ("lsa", "hamaker", 1.0),
    ("hhf", "hamaker", 1 / 78.36), ("hhf", "paper_eq2", 1.0), ("none", "paper_eq2", 1.0),
    ("hhf", "none", 1.0), ("lsa", "retarded", 1.0),
])
def test_energy_is_minus_integral_of_the_engine_force(dl, vdw, scale):
    p = physics(dl, vdw, scale, ionic=0.01)
    r1, r2, psi1, psi2 = 0.5e-6, 0.1e-6, 0.05, 0.08
    gaps = np.array([4e-10, 6e-10, 1e-9, 3e-9, 2e-8, 3e-7, 9.9e-7])
    ours = pair_energy(gaps, r1, r2, psi1, psi2, p)
    ref = np.array([minus_integral_of_force(d, r1, r2, psi1, psi2, p) for d in gaps])
    np.testing.assert_allclose(ours, ref, rtol=1e-7, atol=1e-9 * KT)
    # zero at and beyond the cut-off, as the engine's force is
    np.testing.assert_array_equal(pair_energy([1e-6, 2e-6], r1, r2, psi1, psi2, p), 0.0)


def brute_force_energies(x, y, radius, psi, width, periodic, p):
    """Every pair within the cut-off by a double loop, its energy [J] by quadrature."""
    out = {}
    for i, j in itertools.combinations(range(len(x)), 2):
        dx = x[j] - x[i]
        if periodic:
            dx -= width * round(dx / width)
        gap = np.hypot(dx, y[j] - y[i]) - radius[i] - radius[j]
        if gap < p.interaction_cutoff:
            out[i, j] = minus_integral_of_force(max(gap, 1e-11), radius[i], radius[j], psi[i],
                                                psi[j], p)
    return out


def brute_force_labels(n, energies, n_kT):
    """Union-find over the pairs with U < -n kT; labels numbered by lowest member."""
    parent = list(range(n))

    def root(i):
        while parent[i] != i:
            i = parent[i]
        return i

    for (i, j), u in energies.items():
        if u < -n_kT * KT:
            parent[root(j)] = root(i)
    roots = [root(i) for i in range(n)]
    # canonical: numbered by lowest member
    order = {r: k for k, r in enumerate(dict.fromkeys(roots))}
    return np.array([order[r] for r in roots])


def random_system(rng, n=40, width=12e-6):
    """Discs placed one by one without overlap, many at nanometre gaps of a neighbour."""
    x, y, r = [], [], []
    while len(x) < n:
        radius = rng.uniform(0.05e-6, 0.5e-6)
        if x and rng.random() < 0.7:  # next to an existing disc, at a small gap
            k = rng.integers(len(x))
            gap = 10 ** rng.uniform(-9.3, -7.0)
            ang = rng.uniform(0, 2 * np.pi)
            cx = x[k] + (r[k] + radius + gap) * np.cos(ang)
            cy = y[k] + (r[k] + radius + gap) * np.sin(ang)
        else:
            cx, cy = rng.uniform(0, width), rng.uniform(1e-6, 10e-6)
        cx = cx % width
        dx = minimum_image(np.array(x) - cx, width, True) if x else np.array([])
        gaps = np.hypot(dx, np.array(y) - cy) - np.array(r) - radius if x else np.array([1.0])
        if np.all(gaps > 3e-10):
            x.append(cx), y.append(cy), r.append(radius)
    return np.array(x), np.array(y), np.array(r)


@pytest.mark.parametrize("seed,dl,ionic,psi_max", [
    (1, "hhf", 1.0, 0.12), (2, "hhf", 0.01, 0.02), (3, "lsa", 0.1, 0.12)])
def test_well_rule_matches_brute_force(seed, dl, ionic, psi_max):
    rng = np.random.default_rng(seed)
    x, y, r = random_system(rng)
    psi = rng.uniform(0.005, psi_max, size=x.size)
    p = physics(dl, "hamaker", ionic=ionic)
    energies = brute_force_energies(x, y, r, psi, 12e-6, True, p)
    for n_kT in (3.0, 10.0, 100.0):
        ours = well_labels(x, y, r, psi, 12e-6, True, p, n_kT)
        np.testing.assert_array_equal(ours, brute_force_labels(x.size, energies, n_kT))
    # the system is not trivial: some aggregates, some singletons at 10 kT
    counts = np.bincount(well_labels(x, y, r, psi, 12e-6, True, p, 10.0))
    assert (counts > 1).any() and (counts == 1).any()


def test_pair_energies_report_every_pair_within_the_cutoff():
    rng = np.random.default_rng(4)
    x, y, r = random_system(rng, n=25)
    p = physics(ionic=1.0)
    pairs, gaps, energy = pair_energies(x, y, r, 0.05, 12e-6, True, p)
    want = []
    for i, j in itertools.combinations(range(x.size), 2):
        dx = minimum_image(x[j] - x[i], 12e-6, True)
        if np.hypot(dx, y[j] - y[i]) - r[i] - r[j] < p.interaction_cutoff:
            want.append((i, j))
    assert [tuple(q) for q in pairs] == want
    i, j = pairs[:, 0], pairs[:, 1]
    np.testing.assert_allclose(energy * KT, pair_energy(gaps, r[i], r[j], 0.05, 0.05, p))


def test_energy_source_in_the_tables_reads_the_run_physics():
    # two 1 µm discs 1.5 nm apart at 1 M (deep well, beyond the 10 Å rule) and a far one
    R = 0.5e-6
    x = np.array([[2e-6, 2e-6 + 2 * R + 1.5e-9, 8e-6]])
    y = np.array([[3e-6, 3e-6, 3e-6]])
    ds = make_trajectory(x, y, np.full(3, R), [0.0], 12e-6, ionic_strength=1.0,
                         surface_potential=0.05)
    with pytest.raises(ConfigError, match="physics.double_layer_model"):
        analyse_dataset(ds, "r", aggregate_source="energy")
    attrs = {"physics.double_layer_model": "hhf", "physics.van_der_waals_model": "hamaker",
             "physics.hamaker_constant": 3.1e-20, "physics.born_gap": 6e-10,
             "physics.born_stiffness": 100.0, "physics.temperature": 298.15,
             "physics.relative_permittivity": 78.36, "physics.double_layer_prefactor_scale": 1.0,
             "physics.ionic_strength": 1.0, "numerics.interaction_cutoff": 1e-6}
    ds.attrs.update(attrs)
    agg, ts = analyse_dataset(ds, "r", aggregate_source="energy", well_depth_kT=10.0)
    assert len(agg) == 1 and agg["num_particles"].iloc[0] == 2
    assert agg["aggregate_definition"].iloc[0] == describe_source("energy", well_depth_kT=10.0)
    gap_agg, _ = analyse_dataset(ds, "r", aggregate_source="gap")
    assert gap_agg.empty  # 1.5 nm is beyond the 10 Å rule
    # the physics read from the file are the run's: a prefactor scale changes the energy
    p = PairPhysics.from_attrs(ds.attrs)
    assert p.debye_length == pytest.approx(float(electrolyte.debye_length(1.0)))
    with pytest.raises(ConfigError, match="well_depth_kT"):
        aggregate_table(x, y, np.full(3, R), [0.0], 12e-6, True, 2650.0, 997.0,
                        aggregate_source="energy", pair_physics=p, surface_potential=0.05,
                        well_depth_kT=-1.0)


def test_one_pass_unwrap_equals_the_per_aggregate_walk():
    # the well rule's tables unwrap every aggregate in one walk along its bonds; the
    # result must be the per-aggregate walk's (sizes, centroids, spans), seam included
    rng = np.random.default_rng(7)
    x, y, r = random_system(rng, n=60, width=6e-6)
    p = physics(ionic=1.0)
    labels = well_labels(x, y, r, 0.05, 6e-6, True, p, 10.0)
    assert (np.bincount(labels) >= 3).any()
    from claysed.analysis.aggregates import frame_aggregates
    from claysed.analysis.energy import well_bonds
    ids, bonds = well_bonds(x, y, r, 0.05, 6e-6, True, p, 10.0)
    fast, _ = frame_aggregates(x, y, r, 6e-6, True, 2650.0, 997.0, aggregate_ids=ids, bonds=bonds)
    slow, _ = frame_aggregates(x, y, r, 6e-6, True, 2650.0, 997.0, aggregate_ids=ids)
    assert len(fast) == len(slow) > 0
    assert fast["spans_box"].tolist() == slow["spans_box"].tolist()
    ok = ~fast["spans_box"].to_numpy()
    for column in ("aggregate_size", "centroid_x", "centroid_y", "aggregate_density"):
        np.testing.assert_allclose(fast[column].to_numpy()[ok], slow[column].to_numpy()[ok],
                                   rtol=1e-12, err_msg=column)


def test_cli_well_rule(tmp_path, capsys):
    from claysed.cli import main
    R = 0.5e-6
    x = np.array([[2e-6, 2e-6 + 2 * R + 1.5e-9, 8e-6]])
    ds = make_trajectory(x, np.full((1, 3), 3e-6), np.full(3, R), [0.0], 12e-6, ionic_strength=1.0)
    ds.attrs.update({"physics.double_layer_model": "hhf", "physics.van_der_waals_model": "hamaker",
                     "physics.hamaker_constant": 3.1e-20, "physics.born_gap": 6e-10,
                     "physics.born_stiffness": 100.0, "physics.temperature": 298.15,
                     "physics.relative_permittivity": 78.36,
                     "physics.double_layer_prefactor_scale": 1.0, "physics.ionic_strength": 1.0,
                     "numerics.interaction_cutoff": 1e-6})
    path = tmp_path / "t.nc"
    ds.to_netcdf(path)
    assert main(["aggregates", str(path), "-o", str(tmp_path / "out"), "--aggregate-source",
                 "energy", "--well-depth-kT", "10"]) == 0
    import pandas as pd
    table = pd.read_csv(tmp_path / "out/timeseries.csv")
    assert table["num_aggregates"].tolist() == [1]
    assert table["aggregate_definition"].tolist() == ["well rule: U < −10 kT"]
    assert main(["aggregates", str(path), "-o", str(tmp_path / "out"), "--aggregate-source",
                 "energy", "--well-depth-kT", "0"]) == 2
    assert "well_depth_kT" in capsys.readouterr().err
