"""Entries of the replication report and their discovery.

Each `id` is the paper's equation, section, table or figure and the quantity, lower case, e.g.
`eq21.zeta`. `paper_value` is what the paper prints (None where it prints none); `agrees` is judged
against the tolerance stated in `note` (None where there is nothing printed to agree with, and for
inputs: values the paper gives and the project takes, which can only agree by construction). `pin`
is how far the computed value may move before the golden test (`golden.py`) calls it moved; each
check states it beside the entry.
"""

from __future__ import annotations

import importlib
import math
import pkgutil
import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import bench.replication.checks as _checks_pkg

_ID_RE = re.compile(r"^[a-z0-9_.\-]+$")


@dataclass(frozen=True)
class Pin:
    """How much a recomputed value may differ from the golden one: |new - old| <= max(rel |old|,
    abs), or, with `factor`, old / factor <= new <= old * factor (CPU times). `basis` says why
    that much."""

    rel: float = 0.0
    abs: float = 0.0
    basis: str = ""
    factor: float | None = None

    def __post_init__(self) -> None:
        if self.rel < 0 or self.abs < 0:
            raise ValueError(f"pin rel = {self.rel}, abs = {self.abs}: must be >= 0")
        if self.factor is not None and self.factor <= 1:
            raise ValueError(f"pin factor = {self.factor}: must be > 1")
        if not self.basis:
            raise ValueError("pin basis: must say why the tolerance is what it is")

    def holds(self, old: float | str | None, new: float | str | None) -> bool:
        """True if `new` is within this pin of `old`; strings and None must be equal."""
        if isinstance(old, str) or isinstance(new, str) or old is None or new is None:
            return old == new
        if math.isnan(old) or math.isnan(new):
            return math.isnan(old) and math.isnan(new)
        if self.factor is not None:
            return old == new or (
                old > 0 and new > 0 and old / self.factor <= new <= old * self.factor
            )
        return abs(new - old) <= max(self.rel * abs(old), self.abs)

    def as_dict(self) -> dict[str, Any]:
        d: dict[str, Any] = {"rel": self.rel, "abs": self.abs, "basis": self.basis}
        if self.factor is not None:
            d["factor"] = self.factor
        return d

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> Pin:
        return cls(d["rel"], d["abs"], d["basis"], d.get("factor"))


def exact(basis: str = "closed form of printed constants, equal to double rounding") -> Pin:
    """A closed-form or exact rational value: only float rounding may differ (1e-12 relative)."""
    return Pin(rel=1e-12, abs=1e-15, basis=basis)


def count(basis: str = "an integer count or degree: exact") -> Pin:
    return Pin(basis=basis)


def solver(rel: float, basis: str, abs: float = 0.0) -> Pin:
    """A value from a numerical method, pinned to that method's stated accuracy (`basis` names
    it)."""
    return Pin(rel=rel, abs=abs, basis=basis)


def seeded(per_seed: Sequence[float], seeds: Sequence[int], resolution: float) -> Pin:
    """A mean over seeded swarm runs: two standard errors over the stated seeds, at least the
    quantity's resolution. The runs are bit-for-bit reproducible on one machine; the spread is
    what another random stream (a numpy release, a reordered draw) may honestly move the mean by."""
    x = [float(v) for v in per_seed]
    se = float(_std(x) / math.sqrt(len(x))) if len(x) > 1 else 0.0
    tol = max(2.0 * se, resolution)
    return Pin(
        abs=round(tol, 6),
        basis=f"2 standard errors over seeds {tuple(seeds)} "
        f"(at least the resolution {resolution:g})",
    )


def cpu_time() -> Pin:
    return Pin(
        factor=5.0,
        basis="CPU seconds on the machine that ran it: only the order of magnitude is pinned",
    )


def _std(x: list[float]) -> float:
    m = sum(x) / len(x)
    return math.sqrt(sum((v - m) ** 2 for v in x) / (len(x) - 1))


@dataclass(frozen=True)
class Entry:
    id: str
    quantity: str
    paper_value: float | str | None
    computed_value: float | str | None
    unit: str
    agrees: bool | None
    note: str
    pin: Pin = field(kw_only=True)
    input: bool = field(default=False, kw_only=True)

    def __post_init__(self) -> None:
        if not _ID_RE.match(self.id):
            raise ValueError(f"replication entry id {self.id!r}: must be lower case [a-z0-9_.-]")
        if self.input and self.agrees is not None:
            raise ValueError(
                f"replication entry {self.id!r}: an input cannot agree or disagree (agrees = None)"
            )

    @property
    def verdict(self) -> str:
        """reproduced / flagged / reference-only (inputs and entries without a printed value)."""
        return {True: "reproduced", False: "flagged", None: "reference-only"}[self.agrees]

    def as_dict(self) -> dict[str, Any]:
        return {
            "id": self.id,
            "quantity": self.quantity,
            "paper_value": self.paper_value,
            "computed_value": self.computed_value,
            "unit": self.unit,
            "agrees": self.agrees,
            "input": self.input,
            "note": self.note,
            "pin": self.pin.as_dict(),
        }


def given(
    id: str,
    quantity: str,
    paper_value: float | str,
    used_value: float | str,
    unit: str,
    *,
    pin: Pin,
    note: str,
) -> Entry:
    """An input: a value the paper gives and the project takes (or, where the printed one is
    impossible, replaces). It is shown beside the printed value but never counted as an
    agreement."""
    if isinstance(used_value, int | float) and not isinstance(used_value, bool):
        used_value = float(used_value)
    return Entry(
        id, quantity, paper_value, used_value, unit, None, f"input: {note}", pin=pin, input=True
    )


def compare(
    id: str,
    quantity: str,
    paper_value: float | None,
    computed_value: float,
    unit: str,
    *,
    pin: Pin,
    rel_tol: float | None = None,
    abs_tol: float | None = None,
    note: str = "",
) -> Entry:
    """An entry whose `agrees` is |computed - paper| <= max(rel_tol*|paper|, abs_tol), the
    tolerance stated."""
    if paper_value is None:
        return Entry(
            id,
            quantity,
            None,
            float(computed_value),
            unit,
            None,
            note or "the paper prints no value",
            pin=pin,
        )
    if rel_tol is None and abs_tol is None:
        raise ValueError(f"{id}: a comparison needs rel_tol or abs_tol")
    tol = max((rel_tol or 0.0) * abs(paper_value), abs_tol or 0.0)
    diff = float(computed_value) - float(paper_value)
    agrees = bool(math.isfinite(diff) and abs(diff) <= tol)
    parts = []
    if rel_tol is not None:
        parts.append(f"rel {rel_tol:g}")
    if abs_tol is not None:
        parts.append(f"abs {abs_tol:g} {unit}".rstrip())
    stated = f"tolerance {' or '.join(parts)}; difference {diff:+.4g} {unit}".rstrip()
    return Entry(
        id,
        quantity,
        float(paper_value),
        float(computed_value),
        unit,
        agrees,
        f"{stated}. {note}".strip(),
        pin=pin,
    )


def check_modules() -> list[str]:
    """Names of every check module, sorted, so the report's order is stable."""
    return sorted(
        f"{_checks_pkg.__name__}.{m.name}" for m in pkgutil.iter_modules(_checks_pkg.__path__)
    )


def collect(
    modules: list[str] | None = None, importer: Callable[[str], Any] = importlib.import_module
) -> list[Entry]:
    """Run every check and return all entries; duplicate ids are an error, not a silent
    overwrite."""
    entries: list[Entry] = []
    seen: dict[str, str] = {}
    for name in modules if modules is not None else check_modules():
        for e in importer(name).entries():
            if e.id in seen:
                raise ValueError(
                    f"replication id {e.id!r} registered by both {seen[e.id]} and {name}"
                )
            seen[e.id] = name
            entries.append(e)
    return entries
