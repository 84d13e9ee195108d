"""The exported DBC parses under a strict grammar (and with cantools where installed) and decodes
real frames of the bus to the SI values the master sent and received."""

from __future__ import annotations

import re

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


#: a number in a comment (not the digits of a name such as wrist_1_joint)
COMMENT_NUMBER = re.compile(r"(?<![\w.^])[-+]?\d+(?:\.\d*)?(?:e[-+]?\d+)?")


def _significant(text: str) -> int:
    return len(text.lstrip("+-").split("e")[0].replace(".", "").strip("0"))


def test_comments_print_each_number_in_its_shortest_exact_form(run_of) -> None:
    """A run's bus.dbc says `cycle 0.004 s`, not the 17-digit `0.0040000000000000001`: every
    number in a comment has the fewest significant digits that read back as the same float (so
    `dbc_import` still gets the layout exactly); only values such as 2 pi need more than 12."""
    text = (run_of("water_tank", "can").folder / "bus.dbc").read_text()
    comments = re.findall(r'^CM_ BO_ \d+ "([^"]*)";$', text, re.MULTILINE)
    assert len(comments) == 7  # SYNC and the six axes of the arm
    assert "cycle 0.004 s; physics step 0.001 s" in comments[0]
    assert (
        "limits [-6.283185307179586, 6.283185307179586] rad; max velocity 3.141592653589793 rad/s; "
        "max acceleration 15 rad/s^2; following error window 0.02 rad" in comments[1]
    )
    numbers = [n for c in comments for n in COMMENT_NUMBER.findall(c)]
    assert len(numbers) == 2 + 6 * 6
    for n in numbers:
        x, digits = float(n), _significant(n)
        assert all(float(f"{x:.{k}g}") != x for k in range(1, digits)), n
        assert digits <= 12 or float(f"{x:.12g}") != x, n
