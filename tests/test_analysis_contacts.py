"""Per-frame contacts, the clustered fraction under each definition, the notes for empty
conditions, and the sensitivity summary, on hand-built trajectories."""

import numpy as np
import pandas as pd
import pytest

from test_analysis_helpers import make_trajectory
from claysed import constants, electrolyte
from claysed.analysis.contacts import contact_series, dataset_contacts, empty_notes
from claysed.analysis.energy import PairPhysics, pair_energy
from claysed.analysis.sensitivity import run_summary

R = 0.5e-6
KT = constants.BOLTZMANN * constants.TEMPERATURE
ATTRS = {"physics.double_layer_model": "hhf", "physics.van_der_waals_model": "hamaker",
         "physics.hamaker_constant": 3.1e-20, "physics.born_gap": 6e-10,
         "physics.born_stiffness": 100.0, "physics.temperature": 298.15,
         "physics.relative_permittivity": 78.36, "physics.double_layer_prefactor_scale": 1.0,
         "physics.ionic_strength": 1.0, "numerics.interaction_cutoff": 1e-6}


def frames():
    """Frame 0: five free discs.  Frame 1: A-B at 0.7 nm (primary), C-D at 1.5 nm
    (beyond 10 Å), E free."""
    x0 = np.array([1e-6, 4e-6, 7e-6, 10e-6, 13e-6])
    y0 = np.full(5, 5e-6)
    x1 = np.array([1e-6, 1e-6 + 2 * R + 0.7e-9, 7e-6, 7e-6 + 2 * R + 1.5e-9, 13e-6])
    return np.array([x0, x1]), np.array([y0, y0 - 1e-6])


def physics():
    return PairPhysics(debye_length=float(electrolyte.debye_length(1.0)))


def test_contacts_count_primary_and_secondary_pairs():
    x, y = frames()
    p = physics()
    table = contact_series(x, y, np.full(5, R), 0.05, [0.0, 0.1], 16e-6, True, p,
                           gap_threshold=1e-9, well_depth_kT=10.0,
                           aggregate_id=np.array([[0, 1, 2, 3, 4], [0, 0, 2, 3, 4]]))
    first, last = table.iloc[0], table.iloc[1]
    assert first["primary_contacts"] == first["bound_pairs"] == 0
    assert np.isnan(first["bound_gap_min"])
    assert last["primary_contacts"] == 1 and last["secondary_contacts"] == 1
    assert last["bound_pairs"] == 2
    assert last["bound_gap_min"] == pytest.approx(0.7e-9, rel=1e-6)
    assert last["bound_gap_max"] == pytest.approx(1.5e-9, rel=1e-6)
    depths = -pair_energy(np.array([0.7e-9, 1.5e-9]), R, R, 0.05, 0.05, p) / KT
    assert last["bound_depth_min"] == pytest.approx(depths.min(), rel=1e-6)
    assert last["bound_depth_max"] == pytest.approx(depths.max(), rel=1e-6)
    assert depths.min() > 10  # both wells are deep at 1 M: the test is not vacuous
    # gap rule: A-B only; well rule: A-B and C-D; engine: the ids given
    assert last["num_aggregates_gap"] == 1 and last["fraction_aggregated_gap"] == 0.4
    assert last["num_aggregates_energy"] == 2 and last["fraction_aggregated_energy"] == 0.8
    assert last["num_aggregates_engine"] == 1
    np.testing.assert_allclose(table["mean_height"], [5e-6, 4e-6])


def test_empty_notes_say_why_in_numbers():
    x, y = frames()
    x[1, 1] += 0.8e-9  # A-B now at 1.5 nm too: nothing within 10 Å
    ds = make_trajectory(x, y, np.full(5, R), [0.0, 0.1], 16e-6, ionic_strength=1.0)
    ds.attrs.update(ATTRS)
    table = dataset_contacts(ds, "r", gap_threshold=1e-9, well_depth_kT=10.0)
    notes = empty_notes(table)
    depth = -pair_energy(1.5e-9, R, R, 0.05, 0.05, physics()) / KT
    assert notes == {(1.0, 0.05): f"0 pairs within 10 Å; 2 pairs bound below −10 kT at 1.5 nm, "
                                  f"wells {depth:.0f} kT"}


def test_sensitivity_summary_per_definition():
    x, y = frames()
    ds = make_trajectory(x, y, np.full(5, R), [0.0, 0.1], 16e-6, ionic_strength=1.0)
    ds.attrs.update(ATTRS)
    summary = run_summary(ds, 1e-9, 10.0, 2, "area2d", {"run": "r"}).set_index("aggregate_source")
    assert summary.loc["gap", "fraction_aggregated"] == 0.4
    assert summary.loc["energy", "fraction_aggregated"] == 0.8
    # make_trajectory's aggregate_id is 0 for every particle: one cluster of all five
    assert summary.loc["engine", "num_aggregates"] == 1
    assert summary.loc["engine", "fraction_aggregated"] == 1.0
    assert summary.loc["gap", "aggregate_definition"] == "gap rule: gap < 10 Å"
    assert np.isfinite(summary.loc["energy", "max_aggregate_density"])
