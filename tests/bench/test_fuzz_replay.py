"""Fuzzing `bench replay` inputs: a recorded bus log and its layout JSON, mutated (truncated,
bytes flipped, lines dropped, duplicated or replaced by junk). Only the CLI's one-line error
(exit 2) or a report (exit 0) may come out, never an exception; the shrunk counterexample names
the input."""

from __future__ import annotations

import contextlib
import io
import itertools
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from bench.cli import main
from drivers.can.setup import local_can_pair
from drivers.sim.servo_plant import ServoPlant
from tests.drivers.can.conftest import AXES, CYCLE, START, fresh_channel

CASES = 40  # the benchmark (benchmarks/fuzz.py) runs many more
_cases = itertools.count()


def recorded_log(folder: Path) -> Path:
    """A real, short log: bring-up, enable, 10 cycles of motion, close (with bus.layout.json
    beside it)."""
    log = folder / "bus.log"
    driver, _ = local_can_pair(
        2,
        ServoPlant(2, 1e-3, initial=START.copy()),
        AXES,
        CYCLE,
        channel=fresh_channel(),
        heartbeat_ms=20,
        log_path=log,
    )
    try:
        q = driver.enable().position
        for k in range(1, 11):
            driver.write(q + 1e-5 * k * k)
            driver.sync()
    finally:
        driver.close()
    return log


def mutations() -> st.SearchStrategy:
    junk = st.text(st.characters(codec="ascii", exclude_categories=("Cs",)), max_size=60)
    return st.lists(
        st.one_of(
            st.tuples(st.just("truncate"), st.floats(0.0, 1.0)),
            st.tuples(st.just("flip"), st.floats(0.0, 1.0), st.integers(0, 255)),
            st.tuples(st.just("drop_line"), st.floats(0.0, 1.0)),
            st.tuples(st.just("dup_line"), st.floats(0.0, 1.0)),
            st.tuples(st.just("junk_line"), st.floats(0.0, 1.0), junk),
        ),
        min_size=1,
        max_size=4,
    )


def mutate(data: bytes, ops: list[tuple]) -> bytes:
    for op in ops:
        if op[0] == "truncate":
            data = data[: int(op[1] * len(data))]
        elif op[0] == "flip":
            if data:
                i = min(int(op[1] * len(data)), len(data) - 1)
                data = data[:i] + bytes([op[2]]) + data[i + 1 :]
        else:
            lines = data.split(b"\n")
            i = min(int(op[1] * len(lines)), len(lines) - 1)
            if op[0] == "drop_line":
                del lines[i]
            elif op[0] == "dup_line":
                lines.insert(i, lines[i])
            else:
                lines[i] = op[2].encode()
            data = b"\n".join(lines)
    return data


def check_replay(
    folder: Path, original: Path, log_ops: list[tuple], layout_ops: list[tuple] | None
) -> None:
    """The property: mutated log (and maybe layout) -> exit 0 or 2, stderr one line, nothing
    raised."""
    case = folder / f"case{next(_cases)}"
    case.mkdir()
    (case / "bus.log").write_bytes(mutate(original.read_bytes(), log_ops))
    layout = original.parent / "bus.layout.json"
    (case / "bus.layout.json").write_bytes(
        mutate(layout.read_bytes(), layout_ops) if layout_ops else layout.read_bytes()
    )
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        code = main(["replay", str(case / "bus.log")])
    assert code in (0, 2)
    if code == 2:
        assert len(err.getvalue().strip().splitlines()) == 1, err.getvalue()
        assert err.getvalue().startswith("bench replay: ")


@pytest.fixture(scope="module")
def original(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return recorded_log(tmp_path_factory.mktemp("log"))


def test_the_unmutated_log_replays(original: Path, tmp_path: Path) -> None:
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        assert main(["replay", str(original)]) == 0, err.getvalue()


@settings(
    max_examples=CASES, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(log_ops=mutations())
def test_a_mutated_log_gives_a_named_error_or_a_report(
    original: Path, tmp_path: Path, log_ops
) -> None:
    check_replay(tmp_path, original, log_ops, None)


@settings(
    max_examples=CASES, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(layout_ops=mutations())
def test_a_mutated_layout_gives_a_named_error_or_a_report(
    original: Path, tmp_path: Path, layout_ops
) -> None:
    check_replay(tmp_path, original, [], layout_ops)
