"""Config values typed as text, read as the type the JSON schema asks for.

``snakemake --config`` reads nested values with YAML's base loader, which keeps every
scalar as a string: ``--config seeds=[1,2]`` gives ``["1", "2"]`` and
``figures={"dpi": 100}`` gives ``{"dpi": "100"}``.  :func:`coerce_to_schema` turns such
strings into the integer, number, boolean or null the schema asks for at that key, so the
``--config`` route accepts what a config file accepts.  A string that spells no such value
is left as it is, for the schema validation to refuse with its usual message.
"""

from __future__ import annotations

import re
from typing import Any

_INTEGER = re.compile(r"[+-]?\d+")
_NUMBER = re.compile(r"[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?")
_BOOLEANS = {"true": True, "false": False}
_NULLS = {"null", "~", ""}


def _types(schema: dict) -> list[str]:
    kinds = schema.get("type", [])
    return [kinds] if isinstance(kinds, str) else list(kinds)


def _scalar(text: str, kinds: list[str]) -> Any:
    stripped = text.strip()
    if "null" in kinds and stripped.lower() in _NULLS:
        return None
    if "integer" in kinds and _INTEGER.fullmatch(stripped):
        return int(stripped)
    if "number" in kinds and _NUMBER.fullmatch(stripped):
        number = float(stripped)
        return int(number) if _INTEGER.fullmatch(stripped) else number
    if "boolean" in kinds and stripped.lower() in _BOOLEANS:
        return _BOOLEANS[stripped.lower()]
    return text


def coerce_to_schema(node: Any, schema: dict) -> Any:
    """``node`` with every string read as the scalar type its schema asks for.

    Walks ``properties`` of objects and ``items`` of arrays; strings where the schema also
    allows a string are kept (``"1"`` stays a string for a ``type: string`` key), except
    "null" and "~" where the schema also allows null.
    """
    if not isinstance(schema, dict):
        return node
    kinds = _types(schema)
    if isinstance(node, dict):
        properties = schema.get("properties", {})
        return {k: coerce_to_schema(v, properties.get(k, {})) for k, v in node.items()}
    if isinstance(node, list):
        return [coerce_to_schema(v, schema.get("items", {})) for v in node]
    if isinstance(node, str) and "string" not in kinds:
        return _scalar(node, kinds)
    if isinstance(node, str) and "null" in kinds and node.strip().lower() in ("null", "~"):
        return None  # `--config results_dir=null`: null, not a directory named "null"
    return node
