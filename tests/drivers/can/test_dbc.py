"""The exported DBC parses under a strict grammar (and with cantools where installed) and decodes
real frames of the bus to the SI values the master sent and received."""

from __future__ import annotations

import numpy as np
import pytest

from drivers.can.files.dbc_export import dbc_text
from drivers.can.pdo.layout import dbc_path
from drivers.can.setup import local_can_pair
from drivers.sim.servo_plant import ServoPlant
from tests.drivers.can.conftest import AXES, CYCLE, START, Capture, Levels, fresh_channel
from tests.drivers.can.dbc_grammar import DbcError, parse_dbc


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    channel, log = fresh_channel(), tmp_path_factory.mktemp("dbc") / "bus.log"
    cap = Capture(channel)
    driver, _ = local_can_pair(
        2,
        ServoPlant(2, 1e-3, initial=START.copy()),
        AXES,
        CYCLE,
        Levels(),
        channel=channel,
        log_path=log,
        heartbeat_ms=20,
    )
    start = driver.enable().position
    cap.drain()
    q = start + np.array([2e-3, -1e-3])
    driver.write(q)
    fb = driver.sync()
    frames = {m.arbitration_id: bytes(m.data) for m in cap.drain()}
    levels = driver.read().levels
    driver.close()
    cap.close()
    return log, driver.layout, q, fb, frames, levels


def test_dbc_is_written_beside_the_log_and_parses_strictly(run) -> None:
    log, layout, *_ = run
    text = dbc_path(log).read_text()
    assert text == dbc_text(layout)
    nodes, messages = parse_dbc(text)
    assert nodes == ["Master", "Drive1", "Drive2", "Sensor32"]
    assert {
        0x000,
        0x080,
        0x201,
        0x202,
        0x181,
        0x182,
        0x281,
        0x282,
        0x081,
        0x701,
        0x1A0,
        0x77F,
    } <= set(messages)
    assert (
        messages[0x201].length == 6 and messages[0x181].length == 7 and messages[0x281].length == 8
    )


def test_dbc_decodes_frames_to_si(run) -> None:
    log, layout, q, fb, frames, levels = run
    _, messages = parse_dbc(dbc_path(log).read_text())
    for k, node in enumerate((1, 2)):
        rx = messages[0x200 + node].signals
        assert rx[f"Controlword_{node}"].decode(frames[0x200 + node]) == 0x0F
        assert rx[f"TargetPosition_{node}"].decode(frames[0x200 + node]) == pytest.approx(
            q[k], abs=1e-5
        )
        assert rx[f"TargetPosition_{node}"].unit == AXES[k].unit
        tx = messages[0x180 + node].signals
        assert tx[f"PositionActual_{node}"].decode(frames[0x180 + node]) == pytest.approx(
            fb.position[k], rel=1e-12
        )
        assert messages[0x280 + node].signals[f"VelocityActual_{node}"].unit == AXES[k].unit + "/s"
    lv = messages[0x1A0].signals
    assert (
        lv["Level1_32"].decode(frames[0x1A0]),
        lv["Level2_32"].decode(frames[0x1A0]),
    ) == pytest.approx(levels)


def test_the_strict_reader_rejects_what_is_not_dbc() -> None:
    with pytest.raises(DbcError, match="not DBC"):
        parse_dbc(
            'VERSION ""\nBU_: Master\nBO_ 1 X: 8 Master\n SG_ a : 0|8@1+ (1,0) [0|255] "" '
            "Master\nnonsense\n"
        )
    with pytest.raises(DbcError, match="overlaps"):
        parse_dbc(
            'VERSION ""\nBU_: Master\nBO_ 1 X: 8 Master\n SG_ a : 0|8@1+ (1,0) [0|255] "" Master\n'
            ' SG_ b : 4|8@1+ (1,0) [0|255] "" Master\n'
        )


def test_cantools_decodes_it_too(run) -> None:
    cantools = pytest.importorskip("cantools")
    log, layout, q, fb, frames, _ = run
    db = cantools.database.load_file(str(dbc_path(log)))
    decoded = db.decode_message(0x201, frames[0x201])
    assert decoded["TargetPosition_1"] == pytest.approx(q[0], abs=1e-5)
