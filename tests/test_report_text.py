"""The report's introduction (workflow/report/workflow.rst) is generated from the config
actually run: the grid of the sweep mode, the force laws, the seeds and sizes."""

from __future__ import annotations

import copy
import re
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]


def render(config: dict) -> str:
    """The introduction as Snakemake renders it (its Jinja settings, then docutils), as text."""
    from docutils.core import publish_parts
    from jinja2 import Environment
    from snakemake.utils import validate

    config = copy.deepcopy(config)
    validate(config, str(ROOT / "workflow/schemas/config.schema.yaml"))  # fills defaults

    class Snakemake:
        pass

    Snakemake.config = config
    source = (ROOT / "workflow/report/workflow.rst").read_text()
    rst = Environment(trim_blocks=True, lstrip_blocks=True).from_string(source).render(
        snakemake=Snakemake)
    html = publish_parts(rst, writer="html", settings_overrides={"report_level": 2,
                                                                     "halt_level": 2})["body"]
    return " ".join(re.sub(r"<[^>]+>", " ", html).split())


def test_paper_mode_names_both_sweeps():
    text = render({})
    assert "the paper's two sweeps: ionic strengths 0.001, 0.01, 0.1, 1.0 mol/L at ψ = 0.05 V" in text
    assert "surface potentials 0.05, 0.1, 0.15, 0.2, 0.25 V at I = 1.0 mol/L" in text
    assert "seeds 1, 2, 3" in text and "constant-potential (Hogg–Healy–Fuerstenau)" in text


def test_cross_mode_names_only_what_was_run():
    text = render({"sweeps": {"mode": "cross", "ionic_strength": {"values": [0.01, 0.1],
                                                                  "surface_potential": 0.2},
                              "surface_potential": {"values": [0.05, 0.1], "ionic_strength": 3.0}},
                   "seeds": [4]})
    assert "every pair (cross mode) of the ionic strengths 0.01, 0.1 mol/L and the surface " \
           "potentials 0.05, 0.1 V" in text
    # the fixed values of paper mode are not run in cross mode, so not named
    assert "0.2 V" not in text and "3.0 mol/L" not in text
    assert "seeds 4;" in text


def test_preset_laws_reach_the_text():
    preset = yaml.safe_load((ROOT / "config/presets/literal.yaml").read_text())
    text = render(preset)
    assert "paper's Eq. 1 as printed (constant charge)" in text
    assert "Hogg–Healy–Fuerstenau" not in text
    assert "(preset literal :" in text and preset["preset_note"] in text


def test_every_law_has_a_sentence():
    schema = yaml.safe_load((ROOT / "workflow/schemas/config.schema.yaml").read_text())
    laws = schema["properties"]["simulation"]["properties"]["physics"]["properties"]
    for key in ("double_layer_model", "van_der_waals_model"):
        for law in laws[key]["enum"]:
            text = render({"simulation": {"physics": {key: law}}})  # a law without one fails
            assert "Stokes drag, buoyant weight" in text
