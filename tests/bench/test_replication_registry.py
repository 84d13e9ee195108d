"""The replication registry: tolerance judged as stated, duplicate ids refused, inputs never
agree, and the golden comparison names every entry that moved (and only those)."""

from __future__ import annotations

import types

import pytest

from bench.replication import (
    Entry,
    Pin,
    collect,
    compare,
    count,
    cpu_time,
    exact,
    given,
    golden,
    seeded,
    solver,
)

PIN = solver(1e-6, "test")


def test_compare_judges_against_the_stated_tolerance() -> None:
    assert compare("eq1.x", "x", 1.0, 1.009, "m", rel_tol=0.01, pin=PIN).agrees is True
    assert compare("eq1.x", "x", 1.0, 1.011, "m", rel_tol=0.01, pin=PIN).agrees is False
    assert compare("eq1.x", "x", 0.0, 1e-4, "m", abs_tol=1e-3, pin=PIN).agrees is True
    e = compare("eq1.x", "x", 2.0, 2.5, "m", rel_tol=0.1, pin=PIN)
    assert e.agrees is False and "rel 0.1" in e.note and "+0.5" in e.note
    assert compare("eq1.x", "x", None, 3.0, "m", pin=PIN).agrees is None
    assert compare("eq1.x", "x", 1.0, float("nan"), "m", rel_tol=1.0, pin=PIN).agrees is False
    with pytest.raises(ValueError, match="rel_tol or abs_tol"):
        compare("eq1.x", "x", 1.0, 1.0, "m", pin=PIN)


def test_ids_are_lower_case_and_unique() -> None:
    with pytest.raises(ValueError, match="lower case"):
        Entry("Eq1.X", "x", None, 1.0, "m", None, "", pin=PIN)
    fake = {
        "a": types.SimpleNamespace(
            entries=lambda: [Entry("eq1.x", "x", None, 1.0, "", None, "", pin=PIN)]
        ),
        "b": types.SimpleNamespace(
            entries=lambda: [Entry("eq1.x", "x", None, 2.0, "", None, "", pin=PIN)]
        ),
    }
    with pytest.raises(ValueError, match="registered by both a and b"):
        collect(["a", "b"], importer=fake.__getitem__)


def test_an_input_is_shown_but_never_an_agreement() -> None:
    e = given("sec4.step", "step", 0.1, 0.1, "deg", pin=exact(), note="taken as printed")
    assert (
        e.agrees is None
        and e.input
        and e.verdict == "reference-only"
        and e.note.startswith("input:")
    )
    with pytest.raises(ValueError, match="an input cannot agree"):
        Entry("sec4.step", "step", 0.1, 0.1, "deg", True, "", pin=exact(), input=True)


def test_pins_hold_within_their_width_only() -> None:
    assert exact().holds(1.0, 1.0 + 1e-13) and not exact().holds(1.0, 1.0 + 1e-9)
    assert count().holds(3.0, 3.0) and not count().holds(3.0, 4.0)
    assert (
        cpu_time().holds(1.0, 4.9)
        and cpu_time().holds(1.0, 0.21)
        and not cpu_time().holds(1.0, 5.1)
    )
    assert Pin(basis="s").holds("a b", "a b") and not Pin(basis="s").holds("a b", "a c")
    assert not PIN.holds(None, 1.0) and PIN.holds(float("nan"), float("nan"))
    s = seeded([10.0, 14.0], (0, 1), 1.0)  # std 2.83, standard error 2.0: the pin is 4.0
    assert s.abs == pytest.approx(4.0, rel=1e-6)
    assert seeded([7.0, 7.0], (0, 1), 1.0).abs == 1.0  # never below the resolution
    with pytest.raises(ValueError, match="basis"):
        Pin(rel=1e-3)


def _e(id_: str, v: float, agrees: bool | None = True, unit: str = "m", pin: Pin = PIN) -> Entry:
    return Entry(id_, "q", 1.0, v, unit, agrees, "", pin=pin)


def test_moved_names_every_entry_that_moved_and_no_other() -> None:
    base = [
        _e("a.value", 1.0),
        _e("b.verdict", 2.0),
        _e("c.unit", 3.0),
        _e("d.same", 4.0),
        _e("e.gone", 5.0),
    ]
    g = golden.load_text(golden.render(base))
    now = [
        _e("a.value", 1.0 + 1e-3),
        _e("b.verdict", 2.0, agrees=False),
        _e("c.unit", 3.0, unit="mm"),
        _e("d.same", 4.0 * (1 + 1e-7)),
        _e("f.new", 6.0),
    ]
    lines = golden.moved(now, g)
    named = sorted(line.split(":")[0] for line in lines)
    assert named == ["a.value", "b.verdict", "c.unit", "e.gone", "f.new"], lines
    assert golden.moved(base, g) == []
    loosened = [_e(e.id, e.computed_value, pin=solver(1.0, "looser")) for e in base]
    assert len(golden.moved(loosened, g)) == len(base)  # a changed pin rule is a move too
