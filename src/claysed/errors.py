"""Exceptions that mean "the user asked for something invalid".

The command line prints these as one message, without a traceback, and exits with
status 2.  Anything else escaping is a bug in claysed and keeps its traceback.
"""


class ClaysedError(Exception):
    """Base class of user-facing errors."""


class ConfigError(ClaysedError, ValueError):
    """A configuration value or argument is invalid; the message names the key."""


class SimulationError(ClaysedError, RuntimeError):
    """A run stopped on a numerical fault; the message gives time, particles, quantity."""


def describe_schema_error(error, root=None) -> str:
    """One line naming the key, the value and what is allowed, for a JSON-schema
    ``ValidationError`` (jsonschema's own message names neither the key nor the range).

    ``error`` needs jsonschema's attributes ``validator`` (the failed keyword),
    ``validator_value``, ``instance``, ``schema`` and ``absolute_path``.  Given the whole
    schema ``root`` (and the error's ``absolute_schema_path``), a range message also gives
    the unit, written "[unit]" in the nearest description, and the value a slip of unit
    most likely meant ("50 looks like mV: write 0.05 (V)").
    """
    path = _json_path(error.absolute_path)
    kind, schema, value = error.validator, error.schema, error.instance
    if kind == "additionalProperties":
        known = list(schema.get("properties", {}))
        extra = sorted(map(str, set(value) - set(known)))
        where = f"in {path}" if path else "at the top level"
        return f"unknown key(s) {where}: {', '.join(extra)}; known keys: {', '.join(known)}"
    name = path or "the config"
    if kind == "minItems":
        return f"{name} = {value!r} must hold at least {error.validator_value} value(s)"
    if kind == "uniqueItems":
        seen, repeated = [], None
        for item in value:
            if item in seen:
                repeated = item
                break
            seen.append(item)
        return f"{name} = {value!r} repeats {repeated!r}; each value may appear once"
    if kind == "enum":
        return f"{name} = {value!r} is not one of {', '.join(map(str, schema['enum']))}"
    if kind in ("minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum"):
        return _out_of_range(name, value, schema, _unit(root, getattr(error, "absolute_schema_path", ())))
    if kind == "type":
        unit = _unit(root, getattr(error, "absolute_schema_path", ()))
        shown = f" {unit}" if unit and unit != "1" and "number" in str(schema.get("type")) else ""
        return f"{name} = {value!r} must be {_schema_allowed(schema)}{shown}"
    return f"{name} = {value!r}: {error.message} (allowed: {_schema_allowed(schema)})"


def _unit(root, schema_path) -> str:
    """The unit "[...]" of the deepest description on the way to the failed keyword."""
    import re

    unit, node = "", root
    for part in schema_path:
        if not isinstance(node, (dict, list)):
            break
        if isinstance(node, dict):
            found = re.search(r"\[([^\]]+)\]", str(node.get("description", "")))
            unit = found[1] if found else unit
        try:
            node = node[part]
        except (KeyError, IndexError, TypeError):
            break
    return unit


def _out_of_range(name, value, schema, unit) -> str:
    from claysed import electrolyte, quantities

    shown = "" if unit in ("", "1") else f" {unit}"
    message = f"{name} = {value!r}{shown} is outside the allowed range {_schema_range(schema)}{shown}"
    if unit == "mol/L" and isinstance(value, (int, float)) and value > electrolyte.MAX_IONIC_STRENGTH:
        message += f"; {electrolyte.MAX_IONIC_STRENGTH_REASON}"

    def fits(x):
        ok = True
        for key, test in (("minimum", x.__ge__), ("maximum", x.__le__),
                          ("exclusiveMinimum", x.__gt__), ("exclusiveMaximum", x.__lt__)):
            if key in schema:
                ok &= bool(test(schema[key]))
        return ok

    hint = quantities.likely_meant(value, unit, fits) if unit else ""
    return message + (f"; {hint}" if hint else "")


def _json_path(parts) -> str:
    text = ""
    for part in parts:
        text += f"[{part}]" if isinstance(part, int) else (f".{part}" if text else str(part))
    return text


def _schema_range(schema) -> str:
    if "exclusiveMinimum" in schema:
        low = f"({schema['exclusiveMinimum']:g}"
    elif "minimum" in schema:
        low = f"[{schema['minimum']:g}"
    else:
        low = "(-inf"
    if "exclusiveMaximum" in schema:
        high = f"{schema['exclusiveMaximum']:g})"
    elif "maximum" in schema:
        high = f"{schema['maximum']:g}]"
    else:
        high = "inf)"
    return f"{low}, {high}"


_TYPE_WORDS = {"number": "a number", "integer": "a whole number", "string": "a string", "boolean": "true or false",
               "object": "a mapping of keys to values", "array": "a list", "null": "null"}


def _schema_allowed(schema) -> str:
    types = schema.get("type", [])
    types = [types] if isinstance(types, str) else list(types)
    words = []
    for t in types:
        word = _TYPE_WORDS.get(t, t)
        if t in ("number", "integer") and any(k in schema for k in ("minimum", "maximum", "exclusiveMinimum",
                                                                    "exclusiveMaximum")):
            word += f" in {_schema_range(schema)}"
        if t == "string" and "enum" in schema:
            word = f"one of {', '.join(map(str, schema['enum']))}"
        words.append(word)
    return " or ".join(words) or "a value the schema describes"
