"""`--set section.key=VALUE` overrides, applied to a scenario's TOML table before the one validator
runs, so an override is checked exactly like the file (type, unit, range) and a bad one names
itself.

VALUE is a TOML value (`3`, `"min_time"`, `[1, 2]`, `true`), a bare word (`min_time`), or a number
with a unit (`60mm`, `0.06m`, `20deg`): a unit is converted to the unit the key is written in.
"""

from __future__ import annotations

import dataclasses
import math
import re
import tomllib
from collections.abc import Sequence
from typing import Any

from scenarios.errors import ScenarioError
from scenarios.fields import UNIT_TO_SI, to_si
from scenarios.schema import SECTIONS

_WITH_UNIT = re.compile(
    r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*([A-Za-z][A-Za-z0-9/^]*)\s*$"
)


def field_meta(section: str, key: str) -> dict:
    """The spec of `section.key`; ScenarioError naming the allowed sections or keys otherwise."""
    if section not in SECTIONS:
        raise ScenarioError(
            f"--set {section}.{key}: unknown section; allowed sections are {', '.join(SECTIONS)}"
        )
    fields = {f.name: f for f in dataclasses.fields(SECTIONS[section][0])}
    if key not in fields:
        raise ScenarioError(
            f"--set {section}.{key}: unknown key; allowed keys of [{section}] are "
            f"{', '.join(sorted(fields))}"
        )
    return dict(fields[key].metadata)


def from_si(x: float, unit: str) -> float:
    """The inverse of `scenarios.fields.to_si`: an SI value in the unit a key is written in."""
    if unit in ("mm", "ms"):
        return x * 1000.0
    if unit == "deg":
        return math.degrees(x)
    return x / UNIT_TO_SI[unit][1]


def parse_value(text: str, meta: dict, where: str) -> Any:
    m = _WITH_UNIT.match(text)
    if m is not None:
        value, unit = float(m.group(1)), m.group(2)
        if unit not in UNIT_TO_SI:
            raise ScenarioError(
                f"--set {where}={text}: unknown unit {unit!r}; known units are "
                f"{', '.join(UNIT_TO_SI)}"
            )
        want = meta["unit"]
        if UNIT_TO_SI[unit][0] != UNIT_TO_SI[want][0]:
            raise ScenarioError(
                f"--set {where}={text}: {unit} is not a unit of {where} (written in {want})"
            )
        return from_si(to_si(value, unit), want)
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text  # a bare word: a choice such as min_time


def apply_overrides(data: dict, overrides: Sequence[str]) -> dict:
    """`data` (the parsed TOML) with every `section.key=VALUE` applied; the validator checks the
    result."""
    out = {k: dict(v) if isinstance(v, dict) else v for k, v in data.items()}
    for item in overrides:
        name, sep, text = item.partition("=")
        section, dot, key = name.strip().partition(".")
        if not sep or not dot or not key or not text.strip():
            raise ScenarioError(
                f"--set {item}: must be section.key=VALUE, e.g. container.fill_depth=60mm"
            )
        meta = field_meta(section, key)
        out.setdefault(section, {})[key] = parse_value(text.strip(), meta, f"{section}.{key}")
    return out
