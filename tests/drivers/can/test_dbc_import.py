"""The layout read back from a DBC: export -> import gives the same layout field by field, `bench
replay --dbc` gives the same report as with the layout JSON, and a DBC that lacks what the replay
decodes (or scales it inconsistently) is one `DbcLayoutError` naming the file, the message and
the signal."""

from __future__ import annotations

import dataclasses
import json
import re
from pathlib import Path

import pytest

from bench.cli import main
from drivers.base import AxisLimits
from drivers.can.files.dbc_export import dbc_text
from drivers.can.files.dbc_import import DbcLayoutError, layout_from_dbc
from drivers.can.pdo.layout import AxisBus, BusLayout
from drivers.can.tools.replay import ReplayError
from tests.bench.test_fuzz_replay import recorded_log
from tests.drivers.can.conftest import AXES

LAYOUTS = [
    BusLayout(
        0.004,
        (AxisBus(1, AXES[0], 166886.05360752725), AxisBus(2, AXES[1], 104857600.0)),
        0x20,
        0x7F,
        1e-3,
    ),
    BusLayout(0.002, (AxisBus(5, AXES[1], 13107200.0),), None, 0x7E, None),
    BusLayout(
        0.004,
        tuple(
            AxisBus(
                i,
                AxisLimits(f"j{i}", "rad", -6.2831853, 6.2831853, 3.14, 10.0, 0.01),
                166886.05360752725 * i / 3,
            )
            for i in range(1, 7)
        ),
        0x20,
        0x7F,
        1e-3,
    ),
]


def dbc(tmp_path: Path, text: str, name: str = "bus.dbc") -> Path:
    p = tmp_path / name
    p.write_text(text)
    return p


@pytest.mark.parametrize("layout", LAYOUTS, ids=["two-axes", "one-linear", "arm"])
def test_export_then_import_gives_the_same_layout_field_by_field(
    tmp_path: Path, layout: BusLayout
) -> None:
    back = layout_from_dbc(dbc(tmp_path, dbc_text(layout)))
    for f in dataclasses.fields(BusLayout):
        if f.name != "axes":
            assert getattr(back, f.name) == getattr(layout, f.name), f.name
    assert len(back.axes) == len(layout.axes)
    for a, b in zip(layout.axes, back.axes, strict=True):
        assert (b.node_id, b.counts_per_unit) == (a.node_id, a.counts_per_unit)
        for f in dataclasses.fields(AxisLimits):
            assert getattr(b.axis, f.name) == getattr(a.axis, f.name), f.name
    assert back == layout


@pytest.fixture(scope="module")
def recorded(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return recorded_log(tmp_path_factory.mktemp("dbc-log"))


def test_bench_replay_with_the_dbc_gives_the_same_result(
    recorded: Path, tmp_path: Path, capsys
) -> None:
    assert layout_from_dbc(recorded.with_name("bus.dbc")) == BusLayout.load(
        recorded.with_name("bus.layout.json")
    )
    assert main(["replay", str(recorded), "--json", str(tmp_path / "json.json")]) == 0
    without = capsys.readouterr().out
    other = dbc(tmp_path, recorded.with_name("bus.dbc").read_text(), "from_another_run.dbc")
    assert (
        main(["replay", str(recorded), "--dbc", str(other), "--json", str(tmp_path / "dbc.json")])
        == 0
    )
    assert capsys.readouterr().out == without
    doc = json.loads((tmp_path / "dbc.json").read_text())
    assert doc == json.loads((tmp_path / "json.json").read_text()) and doc["cycles"] > 0


TEXT = dbc_text(LAYOUTS[0])


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (
            TEXT.replace(" SG_ TargetPosition_1 ", " SG_ Target_1 "),
            "message 0x201 (RxPDO1_node1): signal Target_1 names no object (the bench's "
            "names, or Obj<index>s<sub>, then _1)",
        ),
        (
            TEXT.replace(
                "PositionActual_2 : 16|32@1- (9.5367431640625002e-09,0)",
                "PositionActual_2 : 16|32@1- (1e-08,0)",
            ),
            "message 0x182 (TxPDO1_node2): signal PositionActual_2 has factor 1e-08, its scaling "
            "needs 9.5367431640625e-09",
        ),
        (
            TEXT.replace(
                "VelocityActual_1 : 0|32@1- (5.9921124526782858e-06,0)",
                "VelocityActual_1 : 0|32@1- (5.9921124526782858e-06,0.5)",
            ),
            "message 0x281 (TxPDO2_node1): signal VelocityActual_1 has offset 0.5, must be 0",
        ),
        (
            TEXT.replace('"m/s" Master', '"mm/s" Master'),
            "message 0x282 (TxPDO2_node2): signal VelocityActual_2 has unit 'mm/s', must be 'm/s'",
        ),
        (
            TEXT.replace("Statusword_1 : 0|16@1+", "Statusword_1 : 0|16@1-"),
            "message 0x181 (TxPDO1_node1): signal Statusword_1 is 0|16@1-, the layout maps 0x6041 "
            "at 0|16@1+",
        ),
        (
            TEXT.replace("BO_ 641 TxPDO2_node1: 8 Drive1", "BO_ 1665 Extra_node1: 8 Drive1"),
            "nodes 1 and 2 map their TxPDOs differently",
        ),
        (
            TEXT.replace("BO_ 386 TxPDO1_node2: 7 Drive2", "BO_ 386 TxPDO1_node2: 8 Drive2"),
            "message 0x182 (TxPDO1_node2): 8 bytes, the layout's TxPDO1 of node 2 has 7",
        ),
        (
            TEXT.replace("; cycle 0.004 s", ""),
            "message 0x080 (SYNC): its comment must give the cycle",
        ),
        (
            TEXT.replace("max velocity 3 rad/s", "max velocity 0 rad/s"),
            "message 0x201 (RxPDO1_node1): axis rot: max_velocity = 0.0: must be finite and > 0",
        ),
        (
            TEXT.replace("166886.05360752725 counts per rad", "166886 counts per rad"),
            "message 0x201 (RxPDO1_node1): signal TargetPosition_1 has factor "
            "5.992112452678286e-06, its scaling needs "
            "5.992114377479237e-06 (1 / 166886.0 counts per rad)",
        ),
        (
            TEXT.replace("166886.05360752725 counts per rad;", "a lot of counts;"),
            "message 0x201 (RxPDO1_node1): comment",
        ),
        ('VERSION ""\nBO_ 1 X: 8 M\n SG_ a : 60|8@1+ (1,0) [0|0] "" M\n', "not a usable DBC ("),
        ("hello", "not a usable DBC ("),
        ('VERSION ""\n\nBU_: Master\n', "no message 0x080 (SYNC)"),
        # cantools would build a list of 10**9 entries for this start bit before finding it does not
        # fit
        (
            TEXT.replace("Statusword_1 : 0|16@1+", "Statusword_1 : 1000000000|16@1+"),
            "signal Statusword_1: start bit 1000000000, length 16: both must be below 512 (a CAN "
            "FD frame's 64 bytes)",
        ),
    ],
)
def test_a_dbc_without_what_replay_needs_is_one_named_error(
    tmp_path: Path, text: str, message: str
) -> None:
    assert text != TEXT
    p = dbc(tmp_path, text)
    with pytest.raises(DbcLayoutError, match=re.escape(f"{p}: {message}")):
        layout_from_dbc(p)


def test_the_error_is_the_replays_named_error() -> None:
    assert issubclass(DbcLayoutError, ReplayError)


def test_cli_bad_dbc_is_one_line_and_exit_2(recorded: Path, tmp_path: Path, capsys) -> None:
    p = dbc(tmp_path, TEXT.replace(" SG_ TargetPosition_1 ", " SG_ Target_1 "))
    assert main(["replay", str(recorded), "--dbc", str(p), "--json", str(tmp_path / "r.json")]) == 2
    err = capsys.readouterr().err
    assert err.splitlines() == [
        f"bench replay: {p}: message 0x201 (RxPDO1_node1): signal Target_1 names no object "
        "(the bench's names, or Obj<index>s<sub>, then _1)"
    ]
    assert not (tmp_path / "r.json").exists()
    assert main(["replay", str(recorded), "--dbc", str(tmp_path / "none.dbc")]) == 2
    none = tmp_path / "none.dbc"
    assert capsys.readouterr().err.strip() == (
        f"bench replay: argument --dbc: {none}: no such DBC (see bench replay --help)"
    )
    # one layout source only: argparse's one-line refusal
    layout = recorded.with_name("bus.layout.json")
    assert main(["replay", str(recorded), "--dbc", str(p), "--layout", str(layout)]) == 2
    assert "not allowed with" in capsys.readouterr().err


def test_an_ip_layout_round_trips_and_mixed_modes_are_named(tmp_path: Path) -> None:
    ip = dataclasses.replace(LAYOUTS[0], mode="ip")
    assert layout_from_dbc(dbc(tmp_path, dbc_text(ip))) == ip
    mixed = dbc_text(ip).replace("InterpolationData_2", "TargetPosition_2")
    with pytest.raises(DbcLayoutError, match=r"RxPDOs stream in csp and ip: the layout streams"):
        layout_from_dbc(dbc(tmp_path, mixed, "mixed.dbc"))
