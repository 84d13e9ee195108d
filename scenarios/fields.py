"""Declarative field specs for scenario sections, and the one validator that reads them.

A section is a frozen dataclass whose fields carry `spec(...)` metadata: the unit written in the
file, the allowed range, the choices. The validator converts the file's unit to SI once (mm -> m,
deg -> rad, ms -> s) and every error names the file, the key, the value and the allowed range.
"""

from __future__ import annotations

import dataclasses
import math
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
    """Names the place of a value in a file, so each error message can say file, key and value."""

    def __init__(self, file: str, section: str) -> None:
        self.file, self.section = file, section

    def fail(self, key: str, value: Any, unit: str, why: str) -> ScenarioError:
        u = "" if unit in ("1", "") else f" {unit}"
        return ScenarioError(f"{self.file}: {self.section}.{key} = {value!r}{u}: {why}")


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
        raise where.fail(key, shown, unit, f"must be in {range_text(meta)}")
    return to_si(x, unit)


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


def convert_value(where: Where, key: str, raw: Any, tp: Any, meta: dict[str, Any]) -> Any:
    """Check one raw TOML value against its declared type and spec; return it in SI."""
    tp = _base_type(tp)
    unit = meta["unit"]
    if tp is float:
        return _check_number(where, key, raw, meta, raw)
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
        return tuple(_check_number(where, f"{key}[{i}]", v, meta, v) for i, v in enumerate(raw))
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
