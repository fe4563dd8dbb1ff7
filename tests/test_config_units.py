"""Range messages give units and the value a slip of unit most likely meant; ionic
strengths beyond the model's validity are refused with the reason; strings from
``snakemake --config`` are read as the type the schema asks for."""

from __future__ import annotations

from pathlib import Path

import jsonschema
import pytest
import yaml

from claysed import electrolyte, quantities
from claysed.engine import load_config
from claysed.errors import ConfigError, describe_schema_error
from claysed.schema import coerce_to_schema

ROOT = Path(__file__).resolve().parents[1]
SCHEMA = yaml.safe_load((ROOT / "workflow/schemas/config.schema.yaml").read_text())


@pytest.mark.parametrize("section, key, value, expected", [
    ("physics", "surface_potential", 50,
     "physics.surface_potential = 50.0 V is outside the allowed range [-1, 1] V; 50 looks like mV: write 0.05 (V)"),
    ("physics", "temperature", 25, "25 looks like °C: write 298.15 (K)"),
    ("physics", "solid_density", 2.65, "2.65 looks like g/cm³: write 2650 (kg m-3)"),
    ("particles", "diameter_max", 2, "2 looks like µm or nm or Å: write 2e-06 or 2e-09 or 2e-10 (m)"),
    ("numerics", "duration", -1, "numerics.duration = -1.0 s is outside the allowed range (0, 10000] s"),
])
def test_engine_range_message_has_units_and_likely_value(section, key, value, expected):
    with pytest.raises(ConfigError) as error:
        load_config({section: {key: value}})
    assert expected in str(error.value)


def test_ionic_strength_beyond_validity_is_refused_with_the_reason():
    with pytest.raises(ConfigError) as error:
        load_config({"physics": {"ionic_strength": 10}})
    message = str(error.value)
    assert "(0, 5] mol/L" in message and "model is not valid" in message
    assert "10 looks like mM: write 0.01 (mol/L)" in message
    # the reason's number is the Debye length at the limit
    assert f"{electrolyte.debye_length(electrolyte.MAX_IONIC_STRENGTH) * 1e9:.2f} nm" in message
    assert load_config({"physics": {"ionic_strength": 5}}).physics.ionic_strength == 5.0


def test_no_hint_when_no_slip_explains_the_value():
    assert quantities.likely_meant(-3, "V", lambda x: -1 <= x <= 1) == "-3 looks like mV: write -0.003 (V)"
    assert quantities.likely_meant(5e6, "V", lambda x: -1 <= x <= 1) == ""
    assert quantities.likely_meant(1.0, "1", lambda x: x < 0.6) == ""


def _schema_error(config):
    errors = list(jsonschema.Draft202012Validator(SCHEMA).iter_errors(config))
    assert errors, config
    return describe_schema_error(errors[0], SCHEMA)


@pytest.mark.parametrize("config, expected", [
    ({"sweeps": {"surface_potential": {"values": [0.05, 50]}}},
     "sweeps.surface_potential.values[1] = 50 V is outside the allowed range [-1, 1] V; "
     "50 looks like mV: write 0.05 (V)"),
    ({"sweeps": {"ionic_strength": {"values": [10]}}},
     "sweeps.ionic_strength.values[0] = 10 mol/L is outside the allowed range (0, 5] mol/L; "
     f"{electrolyte.MAX_IONIC_STRENGTH_REASON}; 10 looks like mM: write 0.01 (mol/L)"),
    ({"force_study": {"grid": {"surface_potential": [100]}}}, "100 looks like mV: write 0.1 (V)"),
    ({"force_study": {"grid": {"critical_ionic_strength": [20]}}}, "model is not valid"),
    ({"figures": {"dpi": 5}}, "figures.dpi = 5 dots per inch is outside the allowed range [10, 2400] dots per inch"),
    ({"simulation": {"physics": {"ionic_strength": "salty"}}},
     "simulation.physics.ionic_strength = 'salty' must be a number in (0, 5] mol/L"),
])
def test_schema_range_message_has_units_and_likely_value(config, expected):
    assert expected in _schema_error(config)


def test_every_ionic_strength_of_the_schema_stops_at_the_validity_limit():
    found = []

    def walk(node, path):
        if isinstance(node, dict):
            if "[mol/L]" in str(node.get("description", "")):
                target = node.get("items", node)
                found.append(path)
                assert target.get("maximum") == electrolyte.MAX_IONIC_STRENGTH, path
            for k, v in node.items():
                walk(v, f"{path}.{k}")

    walk(SCHEMA, "")
    assert len(found) >= 6  # sweeps (3), simulation, force_study grid (2), figure5 rows


def test_config_strings_become_the_schema_types():
    # what `snakemake --config seeds=[1,2] figures={"dpi": 100} ...` hands the workflow
    given = {"seeds": ["1", "2"], "figures": {"dpi": "100", "experimental_overlay": "false",
                                               "figure5": {"seed": "null", "times": ["0", "0.5", "1e-1"]}},
             "preset": "123", "simulation": {"numerics": {"duration": "2.0", "fixed_time_step": "null"}},
             "sweeps": {"mode": "cross", "ionic_strength": {"values": ["0.001", "1"]}}}
    out = coerce_to_schema(given, SCHEMA)
    assert out["seeds"] == [1, 2] and out["figures"]["dpi"] == 100
    assert out["figures"]["experimental_overlay"] is False and out["figures"]["figure5"]["seed"] is None
    assert out["figures"]["figure5"]["times"] == [0, 0.5, 0.1]
    assert out["preset"] == "123"  # a string key keeps its string
    assert out["simulation"]["numerics"] == {"duration": 2.0, "fixed_time_step": None}
    assert out["sweeps"] == {"mode": "cross", "ionic_strength": {"values": [0.001, 1]}}
    assert coerce_to_schema({"seeds": ["one"]}, SCHEMA) == {"seeds": ["one"]}  # left for validation
    assert coerce_to_schema({"results_dir": "null", "preset_note": ""}, SCHEMA) == {
        "results_dir": None, "preset_note": ""}
