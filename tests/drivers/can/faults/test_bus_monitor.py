"""The bus monitor's rules on synthetic frame counts: strict by default (a TPDO that never comes
is a fault one cycle after it was due; one that comes before the next SYNC was late, counted, no
fault), and a tolerant configuration that holds values for `miss_limit` - 1 consecutive misses."""

from __future__ import annotations

import can
import pytest

from drivers.can.master.faults import BusMonitor

TPDOS = {0x181: 1, 0x182: 2}


def _frames(mon: BusMonitor, present: tuple[int, ...]) -> None:
    for cob in present:
        mon.on_frame(can.Message(arbitration_id=cob, data=bytes(8), is_extended_id=False))


def _cycle(mon: BusMonitor, sync: int, present: tuple[int, ...]) -> list[str]:
    mon.new_window()
    _frames(mon, present)
    return mon.check(sync)


def test_strict_monitor_names_a_tpdo_that_never_comes_one_cycle_after_it_was_due() -> None:
    mon = BusMonitor(TPDOS, consumer_s=0.1)
    assert _cycle(mon, 1, (0x181, 0x182)) == []
    assert _cycle(mon, 2, (0x181,)) == []  # pending: it may still come before the next SYNC
    out = _cycle(mon, 3, (0x181, 0x182))
    assert out == [
        "node 2: TPDO 0x182 of SYNC 2 lost: missing after it and not received before the next SYNC"
    ]
    assert mon.cause_sync == 2 and mon.late_tpdos == 0


def test_strict_monitor_counts_a_tpdo_after_its_check_but_before_the_next_sync_as_late() -> None:
    mon = BusMonitor(TPDOS, consumer_s=0.1)
    assert _cycle(mon, 1, (0x181,)) == []
    _frames(mon, (0x182,))  # after the check, before SYNC 2
    assert _cycle(mon, 2, (0x181, 0x182)) == [] and _cycle(mon, 3, (0x181, 0x182)) == []
    assert mon.late_tpdos == 1 and mon.cause_sync is None


def test_a_late_tpdo_that_arrives_after_the_next_sync_shows_as_duplicated_or_late() -> None:
    mon = BusMonitor(TPDOS, consumer_s=0.1)
    assert _cycle(mon, 1, (0x181,)) == []
    out = _cycle(mon, 2, (0x181, 0x182, 0x182))  # the late one and its own
    assert out[0] == "node 2: TPDO 0x182 received 2 times after SYNC 2: duplicated or late"


def _stamped(mon: BusMonitor, cob: int, t: float) -> None:
    mon.on_frame(can.Message(arbitration_id=cob, data=bytes(8), is_extended_id=False, timestamp=t))


def test_answers_read_late_by_this_process_belong_to_the_sync_before_their_stamp() -> None:
    """A starved notifier thread reads cycle 1's answers (stamped 1.0x s) only after SYNC 2 went
    out at 2.0 s: they are cycle 1's, on time, not cycle 2's duplicates; a frame stamped after
    SYNC 2 is cycle 2's."""
    mon = BusMonitor(TPDOS, consumer_s=10.0)
    mon.new_window(1.0)
    _stamped(mon, 0x181, 1.001)
    assert mon.check(1) == []  # 0x182 pending: not read yet
    mon.new_window(2.0)
    for cob, t in (
        (0x182, 1.002),
        (0x181, 2.001),
        (0x182, 2.002),
    ):  # read in this order, after SYNC 2
        _stamped(mon, cob, t)
    assert mon.check(2) == [] and mon.late_tpdos == 1
    mon.new_window(3.0)
    for cob, t in (
        (0x181, 3.001),
        (0x182, 3.002),
        (0x182, 3.003),
    ):  # a real duplicate, after SYNC 3
        _stamped(mon, cob, t)
    assert mon.check(3) == ["node 2: TPDO 0x182 received 2 times after SYNC 3: duplicated or late"]


def test_tolerant_monitor_holds_two_misses_and_faults_on_the_third() -> None:
    mon = BusMonitor(TPDOS, consumer_s=0.1, miss_limit=3, loss_window=20, loss_limit=0.5)
    assert _cycle(mon, 1, (0x182,)) == [] and _cycle(mon, 2, (0x182,)) == []
    assert mon.tolerated_misses == 2
    out = _cycle(mon, 3, (0x182,))
    assert out == ["node 1: TPDO 0x181 missing for 3 consecutive SYNCs (up to SYNC 3)"]
    assert mon.cause_sync == 1


def test_tolerant_monitor_faults_when_the_loss_rate_exceeds_its_window_share() -> None:
    mon = BusMonitor(TPDOS, consumer_s=0.1, miss_limit=3, loss_window=4, loss_limit=0.25)
    assert _cycle(mon, 1, (0x182,)) == [] and _cycle(mon, 2, (0x181, 0x182)) == []
    out = _cycle(mon, 3, (0x181,))  # 2 of the 8 TPDOs of the last 4 SYNCs: not above 25 %
    assert out == []
    out = _cycle(mon, 4, (0x182,))  # 3 of 8
    assert out and out[0].startswith("bus: 3 of the 8 TPDOs expected in the last 4 SYNCs missing")


@pytest.mark.parametrize(("miss_limit", "loss_limit"), [(0, 0.05), (3, 1.0), (3, -0.1)])
def test_monitor_refuses_limits_out_of_range(miss_limit: int, loss_limit: float) -> None:
    with pytest.raises(ValueError, match="miss_limit"):
        BusMonitor(TPDOS, consumer_s=0.1, miss_limit=miss_limit, loss_limit=loss_limit)


def _stamped(mon: BusMonitor, cob: int, t: float) -> None:
    mon.on_frame(
        can.Message(
            arbitration_id=cob,
            data=bytes(1 if cob >= 0x700 else 8),
            is_extended_id=False,
            timestamp=t,
        )
    )


def test_heartbeat_age_is_read_on_the_bus_clock_so_a_master_that_checks_late_sees_no_loss() -> None:
    """Both nodes beat every 20 ms (consumer 60 ms) for a second, and the master checks only at
    the end, as one stalled for that second would: every heartbeat was taken in with its receive
    timestamp, none is old."""
    mon = BusMonitor(TPDOS, consumer_s=0.06)
    for k in range(51):
        for node in (1, 2):
            _stamped(mon, 0x700 + node, 0.02 * k)
    for cob in (0x181, 0x182):
        _stamped(mon, cob, 1.001)
    assert mon.check(1) == []


def test_a_node_whose_heartbeat_stops_is_named_once_the_bus_clock_passes_the_consumer_time() -> (
    None
):
    mon = BusMonitor(TPDOS, consumer_s=0.06)
    for k in range(10):  # both beat until 0.18 s; then node 1 alone
        _stamped(mon, 0x701, 0.02 * k)
        _stamped(mon, 0x702, 0.02 * k)
    assert mon.check(1) == []
    for t in (0.20, 0.22):
        _stamped(mon, 0x701, t)
    assert mon.check(2) == []  # 40 ms of bus time since node 2's last: within 60 ms
    for t in (0.24, 0.26):
        _stamped(mon, 0x701, t)
    assert mon.check(3) == ["node 2: heartbeat lost: none for 80 ms ≥ consumer time 60 ms"]
    assert mon.cause_sync == 3


def test_a_node_never_heard_is_timed_from_the_first_frame_the_monitor_took_in() -> None:
    mon = BusMonitor(TPDOS, consumer_s=0.06)
    for t in (0.0, 0.03, 0.061):
        _stamped(mon, 0x701, t)
    assert mon.check(1) == ["node 2: heartbeat lost: none for 61 ms ≥ consumer time 60 ms"]
