"""The golden file: every entry's computed value, unit, verdict and pin as last accepted.

A fresh `bench replicate` is compared with it entry by entry
(tests/bench/test_replication_golden.py); an entry has moved when its value leaves the golden pin,
or its unit, verdict, paper value, input flag or pin rule changed, or it appeared or vanished.
Rewriting the file (`bench replicate --update`) is the deliberate act that accepts a move; its
commit message says why.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from bench.replication.registry import Entry, Pin

GOLDEN = Path(__file__).with_name("golden.json")


def record(e: Entry) -> dict[str, Any]:
    return {
        "computed_value": e.computed_value,
        "unit": e.unit,
        "agrees": e.agrees,
        "input": e.input,
        "paper_value": e.paper_value,
        "pin": e.pin.as_dict(),
    }


def render(entries: list[Entry]) -> str:
    """One entry per line, in report order, so a diff of the file names the entries that moved."""
    lines = [f"  {json.dumps(e.id)}: {json.dumps(record(e))}" for e in entries]
    return "{\n" + ",\n".join(lines) + "\n}\n"


def write(entries: list[Entry], path: Path = GOLDEN) -> None:
    Path(path).write_text(render(entries))


def load(path: Path = GOLDEN) -> dict[str, dict[str, Any]]:
    return load_text(Path(path).read_text())


def load_text(text: str) -> dict[str, dict[str, Any]]:
    return json.loads(text)


def _rule(pin: dict[str, Any]) -> tuple:
    """What a pin says, without the measured width of a seeded pin (that is a result, not a
    rule)."""
    return pin["basis"], pin["rel"], pin.get("factor")


def moved(entries: list[Entry], golden: dict[str, dict[str, Any]]) -> list[str]:
    """One line per entry that moved, naming the id and what changed (empty: nothing moved)."""
    out: list[str] = []
    fresh = {e.id: e for e in entries}
    for id_ in golden:
        if id_ not in fresh:
            out.append(f"{id_}: in the golden file, no longer reported")
    for e in entries:
        g = golden.get(e.id)
        if g is None:
            out.append(f"{e.id}: new entry, not in the golden file")
            continue
        pin = Pin.from_dict(g["pin"])
        why = []
        if not pin.holds(g["computed_value"], e.computed_value):
            why.append(
                f"computed {g['computed_value']!r} -> {e.computed_value!r} (pin: {_describe(pin)})"
            )
        if not pin.holds(g["paper_value"], e.paper_value):
            why.append(f"paper value {g['paper_value']!r} -> {e.paper_value!r}")
        for key, new in (("unit", e.unit), ("agrees", e.agrees), ("input", e.input)):
            if g[key] != new:
                why.append(f"{key} {g[key]!r} -> {new!r}")
        if _rule(g["pin"]) != _rule(e.pin.as_dict()):
            why.append(f"pin {_describe(pin)} -> {_describe(e.pin)}")
        if why:
            out.append(f"{e.id}: " + "; ".join(why))
    return out


def _describe(p: Pin) -> str:
    if p.factor is not None:
        return f"within x{p.factor:g}, {p.basis}"
    return f"rel {p.rel:g}, abs {p.abs:g}, {p.basis}"
