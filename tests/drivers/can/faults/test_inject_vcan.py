"""Faults injected on a real SocketCAN vcan0 (the qemu guest): the same injector `bench run
--inject` puts between master and drives, the same detection and reaction as over python-can's
virtual bus. (`bench run --inject` end to end is tests/drivers/can/faults/test_inject_cli.py, on
the host: a water_tank run takes ~3 min in TCG.)"""

from __future__ import annotations

import pytest

from tests.drivers.can.conftest import heartbeat_ms
from tests.drivers.can.faults.harness import run_with_fault
from tests.drivers.can.faults.test_bus_faults import _assert_stopped

pytestmark = pytest.mark.vcan


@pytest.mark.parametrize(
    ("fault", "what", "latency"),
    [("drop:0.1", "lost: missing after it", 1), ("duplicate:0.1", "duplicated or late", 0)],
)
def test_bus_fault_on_vcan0_is_detected_within_a_cycle_and_every_drive_quick_stops(
    fault: str, what: str, latency: int
) -> None:
    run = run_with_fault(fault, channel="vcan0", heartbeat_ms=heartbeat_ms("vcan0"))
    assert what in run.driver.detected["reason"], run.driver.detected
    assert run.latency_cycles == latency
    _assert_stopped(run)


def test_emcy_on_vcan0_is_detected_in_its_own_cycle() -> None:
    run = run_with_fault("emcy:2", channel="vcan0", heartbeat_ms=heartbeat_ms("vcan0"))
    assert (
        "EMCY 0x2310" in run.driver.detected["reason"] and "node 2" in run.driver.detected["reason"]
    )
    assert run.driver.detected["sync"] - run.record["injected"]["sync"] == 0
    _assert_stopped(run, faulted=2)
