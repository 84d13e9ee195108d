"""A level-sensor CSV from a DAQ: a time column and two level columns, units in the header or given
by flags.

Read with Python's `csv` module (quoting and dialects are its job; pandas is not used on purpose:
installed, it is imported by pyarrow inside every rerun recording, 0.47 s a run), then checked:
every value finite, time strictly increasing, units known, gaps (a step over 3x the median) named.
Header units are a suffix `_s`, `_ms`, `_m`, `_mm`, or a bracketed `[s]` / `(mm)`; SI inside from
here on. Lines starting with `#` are comments.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

TIME_UNITS = {"s": 1.0, "ms": 1e-3, "us": 1e-6}
LEVEL_UNITS = {"m": 1.0, "mm": 1e-3, "um": 1e-6}
_UNIT = re.compile(r"(?:[_ ]\(?|\[|\()\s*(?P<unit>[a-zA-Z]+)\s*[\])]?\s*$")
GAP_FACTOR = 3.0


class LevelsCsvError(ValueError):
    """A sensor CSV the review cannot use; names the file, the column or row, and what is
    allowed."""


@dataclass(frozen=True)
class LevelsCsv:
    path: Path
    t: np.ndarray  # (K,) s, as in the file (the review aligns it)
    levels: np.ndarray  # (K, 2) m
    columns: tuple[str, str, str]
    units: tuple[str, str]  # time unit, level unit as read
    gaps: list[str]  # named gaps, "t = ...: ... s without a sample (median step ... s)"


def _unit(name: str, allowed: dict[str, float], given: str | None, what: str, path: Path) -> str:
    m = _UNIT.search(name)
    found = m.group("unit").lower() if m and m.group("unit").lower() in allowed else None
    if given is not None:
        if given not in allowed:
            raise LevelsCsvError(f"{path}: {what} unit {given!r}: must be one of {sorted(allowed)}")
        if found is not None and found != given:
            raise LevelsCsvError(f"{path}: column {name!r} says {found}, the flag says {given}")
        return given
    if found is None:
        raise LevelsCsvError(
            f"{path}: column {name!r} names no {what} unit ({', '.join(sorted(allowed))}): "
            f"put it in the header (e.g. '{what}_{next(iter(allowed))}') or give the flag"
        )
    return found


def read_levels_csv(
    path: str | Path, time_unit: str | None = None, level_unit: str | None = None
) -> LevelsCsv:
    import csv

    path = Path(path)
    try:
        with path.open(newline="", encoding="utf-8-sig") as f:
            lines = [
                (n, r)
                for n, r in enumerate(csv.reader(f, skipinitialspace=True), start=1)
                if r and not r[0].lstrip().startswith("#")
            ]
    except FileNotFoundError:
        raise LevelsCsvError(f"{path}: no such file") from None
    except (csv.Error, UnicodeDecodeError) as exc:
        raise LevelsCsvError(f"{path}: not a CSV ({type(exc).__name__}: {exc})") from None
    if not lines:
        raise LevelsCsvError(f"{path}: empty: a level CSV has a header and samples")
    header = [c.strip() for c in lines[0][1]]
    if len(header) != 3:
        raise LevelsCsvError(
            f"{path}: {len(header)} columns {header}; a level CSV has 3: time and the two "
            "sensors (dp1 at -Bp/2, dp2 at +Bp/2)"
        )
    cols = (header[0], header[1], header[2])
    tu = _unit(cols[0], TIME_UNITS, time_unit, "time", path)
    lu = {_unit(c, LEVEL_UNITS, level_unit, "level", path) for c in cols[1:]}
    if len(lu) != 1:
        raise LevelsCsvError(
            f"{path}: the two level columns {cols[1:]} are in different units {sorted(lu)}"
        )
    lu_name = lu.pop()
    rows = []
    for n, r in lines[1:]:
        if len(r) != 3:
            raise LevelsCsvError(f"{path}: line {n} has {len(r)} values, the header has 3")
        try:
            v = [float(x) if x.strip() else math.nan for x in r]
        except ValueError:
            raise LevelsCsvError(f"{path}: line {n}: {r} is not three numbers") from None
        if not all(math.isfinite(x) for x in v):
            raise LevelsCsvError(f"{path}: line {n} has an empty or non-finite value")
        rows.append(v)
    data = np.array(rows, dtype=float).reshape(-1, 3)
    if len(data) < 2:
        raise LevelsCsvError(f"{path}: {len(data)} samples; a level CSV needs at least 2")
    t = data[:, 0] * TIME_UNITS[tu]
    step = np.diff(t)
    back = np.flatnonzero(step <= 0)
    if len(back):
        i = back[0] + 1
        raise LevelsCsvError(
            f"{path}: time goes back or repeats at line {lines[i + 1][0]} ({t[i - 1]:.6g} s then "
            f"{t[i]:.6g} s): time must increase strictly"
        )
    med = float(np.median(step))
    gaps = [
        f"t = {t[i]:.6g} s: {step[i]:.6g} s without a sample (median step {med:.3g} s)"
        for i in np.flatnonzero(step > GAP_FACTOR * med)
    ]
    return LevelsCsv(path, t, data[:, 1:] * LEVEL_UNITS[lu_name], cols, (tu, lu_name), gaps)
