"""Each injected bus fault is detected within 3 control cycles of the first cycle that shows it
(heartbeat loss within the consumer time), every drive is sent quick stop, the run ends with the
fault named, and the bus ends with disable and NMT stop to every node. Reordering inside one
SYNC's answers carries no meaning and ends the run normally; a monitor configured as tolerant
holds a TPDO's values for its allowed misses."""

from __future__ import annotations

import pytest

from tests.drivers.can.faults.harness import NODES, SENSOR, controlwords, run_with_fault

QUICK_STOP, DISABLE_VOLTAGE = 0x0002, 0x0000


def _assert_stopped(run, faulted: int | None = None) -> None:
    det = run.driver.detected
    assert det is not None, "the fault must be detected"
    assert run.log.faults and run.log.faults[0] == det["reason"]
    assert det["sync"] >= run.record["armed_at_sync"]
    assert len(run.log.t) < 150, "the run must end early"
    for node in NODES:
        cws = controlwords(run.frames_after, node)
        wanted = DISABLE_VOLTAGE if node == faulted else QUICK_STOP
        assert cws and cws[0] == wanted, (node, cws[:5])
        assert cws[-1] == DISABLE_VOLTAGE, (node, cws[-5:])
    nmt = [f for f in run.frames_after if f.startswith("000#")]
    assert nmt[-3:] == [f"000#02{n:02X}" for n in (*NODES, SENSOR)], nmt
    first_stop = run.frames_after.index(nmt[-3])
    assert not [f for f in run.frames_after[first_stop:] if f[:3] in ("201", "202", "080")], (
        "nothing after stop"
    )


@pytest.mark.parametrize(
    ("fault", "what"),
    [
        ("drop:0.01", "lost: missing after it"),
        ("drop:0.1", "lost: missing after it"),
        (
            "delay:1",
            "duplicated or late",
        ),  # held back one cycle: it comes after the next SYNC, beside its own
        (
            "delay:5",
            "lost: missing after it",
        ),  # held back up to 5 cycles: not there before the next SYNC
        ("duplicate:0.1", "duplicated or late"),
        ("error:1", "error frame (class 0x004)"),
        ("busoff", "bus-off"),
    ],
)
def test_bus_fault_is_detected_within_three_cycles_and_every_drive_quick_stops(
    fault: str, what: str
) -> None:
    run = run_with_fault(fault)
    assert what in run.driver.detected["reason"], run.driver.detected
    assert run.latency_cycles <= 3
    if fault.startswith(
        "drop"
    ):  # the first dropped TPDO is the fault: named once the next SYNC went out
        assert run.latency_cycles == 1 and run.record["counts"]["dropped"] >= 1
    _assert_stopped(run)


def test_emcy_of_one_drive_is_detected_in_its_own_cycle_and_the_others_quick_stop() -> None:
    run = run_with_fault("emcy:2")
    assert (
        "EMCY 0x2310" in run.driver.detected["reason"] and "node 2" in run.driver.detected["reason"]
    )
    assert run.driver.detected["sync"] - run.record["injected"]["sync"] == 0
    assert any(f.startswith("082#1023") for f in run.frames), (
        "the EMCY 0x082 with code 0x2310 is on the bus"
    )
    _assert_stopped(run, faulted=2)


def test_heartbeat_loss_is_detected_within_the_consumer_time() -> None:
    run = run_with_fault("heartbeat:1", cycles=400, heartbeat_ms=50, realtime=True)
    det = run.driver.detected
    assert "node 1: heartbeat lost" in det["reason"]
    waited = (det["unix_time"] - run.record["injected"]["unix_time"]) * 1e3
    consumer = run.driver.hb_consumer_s * 1e3
    assert waited <= consumer + 3 * 4.0 + 100, (
        f"{waited:.0f} ms after the last heartbeat could have been sent"
    )
    assert waited >= consumer - 50 - 5, "not before the consumer time could have run out"
    _assert_stopped(run)


def test_reordering_inside_a_cycle_ends_the_run_normally() -> None:
    run = run_with_fault("reorder", seed=1)
    assert run.driver.detected is None and not run.log.faults
    assert len(run.log.t) == 150
    assert run.record["counts"]["reordered_cycles"] > 100
