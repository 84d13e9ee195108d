"""Fuzzing the two vendor-facing inputs: a drive's EDS (`--eds`) and a DBC (`bench replay
--dbc`), mutated at the text level (lines dropped, duplicated or replaced, values and data types
corrupted, random bytes, truncation). Only the loaders' named errors (`EdsError`,
`DbcLayoutError`) or success may come out, never another exception; an EDS the check accepts
builds both ends' nodes, a DBC it accepts is a layout `bench replay` uses (exit 0 or a one-line
exit 2). The benchmark (benchmarks/fuzz.py) runs the same properties with a large budget."""

from __future__ import annotations

import contextlib
import io
import itertools
import re
from pathlib import Path

import pytest
from canopen.profiles.p402 import BaseNode402
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from bench.cli import main
from drivers.can.devices.drive import DriveNode
from drivers.can.files.dbc_export import dbc_text
from drivers.can.files.dbc_import import DbcLayoutError, layout_from_dbc
from drivers.can.files.eds import SHIPPED_EDS, EdsError, load_eds
from drivers.can.pdo.layout import BusLayout
from drivers.can.setup import local_can_pair
from drivers.sim.servo_plant import ServoPlant
from tests.bench.test_fuzz_replay import mutate, recorded_log
from tests.drivers.can.conftest import AXES, CYCLE, START, fresh_channel

CASES = 40  # per property here (a few seconds); benchmarks/fuzz.py runs many more
_cases = itertools.count()

_junk = st.text(st.characters(codec="utf-8", exclude_categories=("Cs",)), max_size=40)
_values = st.one_of(
    st.sampled_from(
        [
            "",
            "0",
            "1",
            "0x7",
            "-1",
            "0x",
            "0xFFFFFFFFFF",
            "$NODEID+0x180",
            "$NODEID",
            "ro",
            "rw",
            "wo",
            "const",
            "rww",
            "1e3",
            "nan",
            "inf",
            "0x00100000",
            "0x00010000",
            "[1000]",
            "=",
            ";",
            "\\",
        ]
    ),
    st.integers(-(2**40), 2**40).map(hex),
    st.integers(-(2**33), 2**33).map(str),
    _junk,
)


def text_mutations() -> st.SearchStrategy:
    """Line and byte mutations of a text file (EDS or DBC): the replay fuzzer's, plus value and
    type corruption (drawn twice as often: most byte-level damage ends in the parser, the checks
    behind it need parseable files)."""
    at = st.floats(0.0, 1.0)
    semantic = [
        st.tuples(st.just("drop_line"), at),
        st.tuples(st.just("value"), at, _values),
        st.tuples(st.just("number"), at, _values),
        st.tuples(st.just("datatype"), at, st.integers(0, 0x30)),
    ]
    return st.lists(
        st.one_of(
            *semantic,
            *semantic,
            st.tuples(st.just("truncate"), at),
            st.tuples(st.just("flip"), at, st.integers(0, 255)),
            st.tuples(st.just("dup_line"), at),
            st.tuples(st.just("junk_line"), at, _junk),
            st.tuples(st.just("bytes"), at, st.binary(min_size=1, max_size=8)),
        ),
        min_size=1,
        max_size=5,
    )


_NUMBER = re.compile(rb"[-+]?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?")


def mutate_text(data: bytes, ops: list[tuple]) -> bytes:
    for op in ops:
        kind, where = op[0], op[1]
        if kind in ("value", "datatype", "number"):
            lines = data.split(b"\n")
            if kind == "value":
                cand = [i for i, ln in enumerate(lines) if b"=" in ln]
            elif kind == "datatype":
                cand = [i for i, ln in enumerate(lines) if ln.startswith(b"DataType=")]
            else:
                cand = [i for i, ln in enumerate(lines) if _NUMBER.search(ln)]
            if not cand:
                continue
            i = cand[min(int(where * len(cand)), len(cand) - 1)]
            if kind == "value":
                lines[i] = lines[i].split(b"=", 1)[0] + b"=" + op[2].encode()
            elif kind == "datatype":
                lines[i] = f"DataType=0x{op[2]:04X}".encode()
            else:
                nums = list(_NUMBER.finditer(lines[i]))
                m = nums[len(lines[i]) % len(nums)]
                lines[i] = lines[i][: m.start()] + op[2].encode() + lines[i][m.end() :]
            data = b"\n".join(lines)
        elif kind == "bytes":
            i = int(where * len(data))
            data = data[:i] + op[2] + data[i:]
        else:
            data = mutate(data, [op])
    return data


def _named(msg: str, p: Path) -> None:
    """A refusal names the file, in one line (several faults: their count, then each kind)."""
    assert msg.startswith(f"{p}: ") and "\n" not in msg, msg


def check_eds_text(folder: Path, ops: list[tuple]) -> None:
    """The property: a mutated EDS is refused with EdsError or builds a simulated drive and a
    master node."""
    p = folder / f"eds{next(_cases)}.eds"
    p.write_bytes(mutate_text(SHIPPED_EDS.read_bytes(), ops))
    for simulated in (False, True):
        try:
            od = load_eds(p, 5, simulated=simulated)
        except EdsError as exc:
            _named(str(exc), p)
            continue
        node = BaseNode402(5, od)
        assert {1, 2} <= set(node.tpdo.map) and 1 in node.rpdo.map
        if simulated:
            drive = DriveNode(5, eds=p)
            assert drive.counts_per_unit > 0 and drive.interpolation_period() > 0


def check_eds_bus(folder: Path, ops: list[tuple]) -> None:
    """The strong property: an EDS the check accepts brings up a bus of simulated drives built
    from it (both ends), enables and cycles; a refused one is EdsError before any bus is opened."""
    p = folder / f"eds{next(_cases)}.eds"
    p.write_bytes(mutate_text(SHIPPED_EDS.read_bytes(), ops))
    try:
        driver, rack = local_can_pair(
            2,
            ServoPlant(2, 1e-3, initial=START.copy()),
            AXES,
            CYCLE,
            eds=p,
            channel=fresh_channel(),
            heartbeat_ms=20,
        )
    except EdsError as exc:
        _named(str(exc), p)
        return
    try:
        q = driver.enable().position
        for _ in range(3):
            driver.write(q)
            fb = driver.sync()
        assert fb.enabled and not fb.faults, fb
    finally:
        driver.close()
    assert rack.errors == []


def dbc_case(folder: Path, original: Path, ops: list[tuple]) -> Path:
    p = folder / f"dbc{next(_cases)}.dbc"
    p.write_bytes(mutate_text(original.read_bytes(), ops))
    return p


def check_dbc_text(folder: Path, original: Path, ops: list[tuple]) -> None:
    """The property: a mutated DBC gives DbcLayoutError or a layout, which exports and reads back
    to itself."""
    p = dbc_case(folder, original, ops)
    try:
        layout = layout_from_dbc(p)
    except DbcLayoutError as exc:
        assert str(exc).startswith(f"{p}: ") and "\n" not in str(exc), str(exc)
        return
    assert isinstance(layout, BusLayout) and layout.axes
    again = p.with_name(p.stem + "-again.dbc")
    again.write_text(dbc_text(layout))
    assert layout_from_dbc(again) == layout


def check_replay_dbc(folder: Path, log: Path, ops: list[tuple]) -> None:
    """The property through the CLI: `bench replay LOG --dbc MUTATED` exits 0 with a report or 2
    in one line."""
    p = dbc_case(folder, log.with_name("bus.dbc"), ops)
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        code = main(["replay", str(log), "--dbc", str(p)])
    assert code in (0, 2), err.getvalue()
    if code == 2:
        assert len(err.getvalue().strip().splitlines()) == 1 and err.getvalue().startswith(
            "bench replay: "
        ), err.getvalue()


@pytest.fixture(scope="module")
def recorded(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return recorded_log(tmp_path_factory.mktemp("fuzz-inputs"))


def test_the_unmutated_inputs_pass(recorded: Path, tmp_path: Path) -> None:
    check_eds_text(tmp_path, [])
    assert layout_from_dbc(recorded.with_name("bus.dbc")) == BusLayout.load(
        recorded.with_name("bus.layout.json")
    )
    assert (
        dbc_text(layout_from_dbc(recorded.with_name("bus.dbc")))
        == recorded.with_name("bus.dbc").read_text()
    )


@settings(
    max_examples=CASES, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(ops=text_mutations())
def test_a_mutated_eds_gives_eds_error_or_usable_nodes(tmp_path: Path, ops) -> None:
    check_eds_text(tmp_path, ops)


@settings(
    max_examples=CASES // 2,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture],
)
@given(ops=text_mutations())
def test_an_accepted_mutated_eds_drives_the_bus(tmp_path: Path, ops) -> None:
    check_eds_bus(tmp_path, ops)


@settings(
    max_examples=CASES, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(ops=text_mutations())
def test_a_mutated_dbc_gives_dbc_layout_error_or_a_layout(
    recorded: Path, tmp_path: Path, ops
) -> None:
    check_dbc_text(tmp_path, recorded.with_name("bus.dbc"), ops)


@settings(
    max_examples=CASES // 2,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture],
)
@given(ops=text_mutations())
def test_bench_replay_with_a_mutated_dbc_exits_0_or_2_in_one_line(
    recorded: Path, tmp_path: Path, ops
) -> None:
    check_replay_dbc(tmp_path, recorded, ops)
