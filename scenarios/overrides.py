"""`--set section.key=VALUE` overrides, applied to a scenario's TOML table before the one validator
runs, so an override is checked exactly like the file (type, unit, range) and a bad one names
itself.

VALUE is a TOML value (`3`, `"min_time"`, `[1, 2]`, `true`), a bare word (`min_time`), or a number
with a unit (`60mm`, `0.06m`, `20deg`): a unit is converted to the unit the key is written in.
"""

from __future__ import annotations

import dataclasses
import tomllib
from collections.abc import Sequence
from typing import Any

from scenarios.errors import ScenarioError
from scenarios.fields import from_si, with_unit
from scenarios.schema import SECTIONS

__all__ = ["apply_overrides", "field_meta", "from_si", "parse_value"]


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


def parse_value(text: str, meta: dict, where: str) -> Any:
    """VALUE of `--set where=VALUE`: a number or list with its unit (in the key's unit), a TOML
    value, or a bare word (a choice)."""
    try:
        value = with_unit(text, meta["unit"], where)
    except ValueError as exc:
        raise ScenarioError(f"--set {where}={text}: {exc}") from None
    if value is not None:
        return value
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


def overridden_keys(overrides: Sequence[str]) -> dict[str, dict[str, str]]:
    """section -> key -> the `--set` text that gave it (the last one wins, as in
    `apply_overrides`)."""
    out: dict[str, dict[str, str]] = {}
    for item in overrides:
        name, _, text = item.partition("=")
        section, _, key = name.strip().partition(".")
        out.setdefault(section, {})[key] = text.strip()
    return out
