"""Declarative field specs for scenario sections, and the one validator that reads them.

A section is a frozen dataclass whose fields carry `spec(...)` metadata: the unit written in the
file, the allowed range, the choices. The validator converts the file's unit to SI once (mm -> m,
deg -> rad, ms -> s) and every error names the file, the key, the value and the allowed range.
"""

from __future__ import annotations

import dataclasses
import math
import re
import types
import typing
from typing import Any

from scenarios.errors import ScenarioError

# File unit -> (SI unit, factor): the paper's mm and degrees are converted here and nowhere else.
UNIT_TO_SI: dict[str, tuple[str, float]] = {
    "m": ("m", 1.0),
    "mm": ("m", 1e-3),
    "rad": ("rad", 1.0),
    "deg": ("rad", math.pi / 180.0),
    "s": ("s", 1.0),
    "ms": ("s", 1e-3),
    "Hz": ("Hz", 1.0),
    "m/s^2": ("m/s^2", 1.0),
    "m/s^3": ("m/s^3", 1.0),
    "m/s": ("m/s", 1.0),
    "m^2/s": ("m^2/s", 1.0),
    "kg/m^3": ("kg/m^3", 1.0),
    "rad/s": ("rad/s", 1.0),
    "1": ("1", 1.0),
}


def spec(
    default: Any = dataclasses.MISSING,
    *,
    unit: str = "1",
    lo: float | None = None,
    hi: float | None = None,
    lo_open: bool = False,
    hi_open: bool = False,
    choices: tuple[str, ...] | None = None,
    length: tuple[int, int | None] | None = None,
    doc: str = "",
) -> Any:
    """A dataclass field with its unit (as written in the file), range, choices and list length."""
    if unit not in UNIT_TO_SI:
        raise ValueError(f"unknown unit {unit!r}")
    meta = dict(
        unit=unit,
        lo=lo,
        hi=hi,
        lo_open=lo_open,
        hi_open=hi_open,
        choices=choices,
        length=length,
        doc=doc,
    )
    if isinstance(default, list | tuple):
        return dataclasses.field(default_factory=lambda d=tuple(default): d, metadata=meta)
    return dataclasses.field(default=default, metadata=meta)


def range_text(meta: dict[str, Any]) -> str:
    lo, hi = meta["lo"], meta["hi"]
    left = "(" if meta["lo_open"] or lo is None else "["
    right = ")" if meta["hi_open"] or hi is None else "]"
    lo_s = "-inf" if lo is None else f"{lo:g}"
    hi_s = "inf" if hi is None else f"{hi:g}"
    return f"{left}{lo_s}, {hi_s}{right}"


class Where:
    """Names the place of a value, so each error message can say file (or the `--set` that gave
    it), key and value. `overridden`: key -> the `--set` text of the keys an override set."""

    def __init__(self, file: str, section: str, overridden: dict[str, str] | None = None) -> None:
        self.file, self.section, self.overridden = file, section, overridden or {}

    def fail(self, key: str, value: Any, unit: str, why: str) -> ScenarioError:
        u = "" if unit in ("1", "") or isinstance(value, Written) else f" {unit}"
        shown = value if isinstance(value, Written) else repr(value)
        base = key.split("[", 1)[0]
        if base in self.overridden:
            return ScenarioError(
                f"--set {self.section}.{base}={self.overridden[base]}: {self.section}.{key} = "
                f"{shown}{u}: {why}"
            )
        return ScenarioError(f"{self.file}: {self.section}.{key} = {shown}{u}: {why}")


class Written(str):
    """A value as the user wrote it with its unit (`100 mm`): shown as written, not as a repr."""


def _is_number(v: Any) -> bool:
    return isinstance(v, int | float) and not isinstance(v, bool)


def _check_number(where: Where, key: str, v: Any, meta: dict[str, Any], shown: Any) -> float:
    unit = meta["unit"]
    if not _is_number(v) or not math.isfinite(float(v)):
        raise where.fail(key, shown, unit, "must be a finite number")
    x = float(v)
    lo, hi = meta["lo"], meta["hi"]
    bad = (lo is not None and (x < lo or (meta["lo_open"] and x == lo))) or (
        hi is not None and (x > hi or (meta["hi_open"] and x == hi))
    )
    if bad:
        in_unit = f" {unit}" if isinstance(shown, Written) and unit != "1" else ""
        raise where.fail(key, shown, unit, f"must be in {range_text(meta)}{in_unit}")
    return to_si(x, unit)


_NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
_UNIT = r"[A-Za-z][A-Za-z0-9/^]*"
_SCALAR = re.compile(rf"^\s*({_NUMBER})\s*({_UNIT})\s*$")
_LIST = re.compile(rf"^\s*\[\s*((?:{_NUMBER}\s*,\s*)*{_NUMBER})?\s*,?\s*\]\s*({_UNIT})\s*$")


def from_si(x: float, unit: str) -> float:
    """The inverse of `to_si`: an SI value in the unit a key is written in."""
    if unit in ("mm", "ms"):
        return x * 1000.0
    if unit == "deg":
        return math.degrees(x)
    return x / UNIT_TO_SI[unit][1]


def with_unit(text: str, unit: str, key: str = "this key") -> float | list[float] | None:
    """A number or a list written with its unit (`100 mm`, `60mm`, `[70, 112, 8, 50] deg`), in the
    unit the key is written in (`unit`); None when `text` is not such a value. The grammar of the
    scenario files and of `--set` alike."""
    m = _SCALAR.match(text)
    if m is not None:
        values, given, scalar = [float(m.group(1))], m.group(2), True
    else:
        m = _LIST.match(text)
        if m is None:
            return None
        items = m.group(1) or ""
        values, given, scalar = [float(v) for v in items.split(",") if v.strip()], m.group(2), False
    if given not in UNIT_TO_SI:
        raise ValueError(f"unknown unit {given!r}; known units are {', '.join(UNIT_TO_SI)}")
    if UNIT_TO_SI[given][0] != UNIT_TO_SI[unit][0]:
        raise ValueError(f"{given} is not a unit of {key} (written in {unit})")
    out = values if given == unit else [from_si(to_si(v, given), unit) for v in values]
    return out[0] if scalar else out


def to_si(x: float, unit: str) -> float:
    """Convert a value written in `unit` to SI; milli-units divide by 1000 so -690 mm is exactly
    -0.69 m."""
    if unit in ("mm", "ms"):
        return x / 1000.0
    if unit == "deg":
        return math.radians(x)
    return x * UNIT_TO_SI[unit][1]


def _base_type(tp: Any) -> Any:
    origin = typing.get_origin(tp)
    if origin in (typing.Union, types.UnionType):
        args = [a for a in typing.get_args(tp) if a is not type(None)]
        return args[0]
    return tp


def _unit_value(where: Where, key: str, raw: str, tp: Any, unit: str) -> Any:
    """A string holding a number (or list) with its unit, in the key's own unit; the raw string if
    it is not one (the type check then names what is wrong)."""
    try:
        value = with_unit(raw, unit, f"{where.section}.{key}")
    except ValueError as exc:
        raise where.fail(key, Written(raw), "", str(exc)) from None
    if value is None or isinstance(value, list) != (typing.get_origin(tp) is tuple):
        return raw
    return value


def convert_value(where: Where, key: str, raw: Any, tp: Any, meta: dict[str, Any]) -> Any:
    """Check one raw TOML value against its declared type and spec; return it in SI. A number may
    be written with its unit as a string (`"100 mm"`, `"[70, 112] deg"`); a bare number is in the
    unit the schema states."""
    tp = _base_type(tp)
    unit = meta["unit"]
    shown: Any = None  # the value as written, when it came with its unit
    if isinstance(raw, str) and tp is not str:
        converted = _unit_value(where, key, raw, tp, unit)
        if converted is not raw:
            raw, shown = converted, Written(raw)
    if tp is float:
        return _check_number(where, key, raw, meta, raw if shown is None else shown)
    if tp is int:
        if not isinstance(raw, int) or isinstance(raw, bool):
            raise where.fail(key, raw, unit, "must be a whole number")
        _check_number(where, key, raw, meta, raw)
        return raw
    if tp is bool:
        if not isinstance(raw, bool):
            raise where.fail(key, raw, unit, "must be true or false")
        return raw
    if tp is str:
        if not isinstance(raw, str):
            raise where.fail(key, raw, unit, "must be a string")
        if meta["choices"] is not None and raw not in meta["choices"]:
            raise where.fail(key, raw, unit, f"must be one of {', '.join(meta['choices'])}")
        return raw
    if typing.get_origin(tp) is tuple:
        if not isinstance(raw, list):
            raise where.fail(key, raw, unit, "must be a list of numbers")
        n_lo, n_hi = meta["length"] or (0, None)
        if len(raw) < n_lo or (n_hi is not None and len(raw) > n_hi):
            want = (
                f"exactly {n_lo}"
                if n_lo == n_hi
                else f"{n_lo} to {n_hi if n_hi is not None else 'any'}"
            )
            raise where.fail(key, raw, unit, f"must have {want} entries")
        return tuple(
            _check_number(where, f"{key}[{i}]", v, meta, v if shown is None else shown)
            for i, v in enumerate(raw)
        )
    raise TypeError(f"unsupported field type {tp!r} for {key}")


def build_section(cls: type, raw: Any, where: Where) -> Any:
    """Build one frozen section dataclass from its TOML table: unknown keys and missing keys are
    errors."""
    if not isinstance(raw, dict):
        raise ScenarioError(f"{where.file}: [{where.section}] must be a table")
    hints = typing.get_type_hints(cls)
    fields = {f.name: f for f in dataclasses.fields(cls)}
    unknown = sorted(set(raw) - set(fields))
    if unknown:
        raise ScenarioError(
            f"{where.file}: {where.section}.{unknown[0]}: unknown key; allowed keys are "
            f"{', '.join(sorted(fields))}"
        )
    values: dict[str, Any] = {}
    for name, f in fields.items():
        if name in raw:
            values[name] = convert_value(where, name, raw[name], hints[name], dict(f.metadata))
        elif f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING:
            raise ScenarioError(
                f"{where.file}: {where.section}.{name}: missing required key "
                f"({f.metadata.get('doc', '')}, {f.metadata.get('unit', '')})"
            )
        else:
            default = f.default if f.default is not dataclasses.MISSING else f.default_factory()
            unit = f.metadata.get("unit", "1")
            if isinstance(default, float):
                default = to_si(default, unit)
            elif isinstance(default, tuple):
                default = tuple(to_si(float(v), unit) for v in default)
            values[name] = default
    obj = cls(**values)
    check = getattr(obj, "check", None)
    if check is not None:
        check(where)
    return obj
