"""CiA 402 words: statusword decoding, the drive's state machine transitions, the 0x60C2 code,
drive scaling."""

from __future__ import annotations

import math

import pytest

from drivers.base import DriveState as S
from drivers.can import cia402 as c


@pytest.mark.parametrize("state", list(S))
def test_statusword_round_trip(state: S) -> None:
    assert c.decode_statusword(c.encode_statusword(state)) is state


@pytest.mark.parametrize(
    ("sw", "state"),
    [
        (0x0250, S.SWITCH_ON_DISABLED),
        (0x0231, S.READY_TO_SWITCH_ON),
        (0x0233, S.SWITCHED_ON),
        (0x1237, S.OPERATION_ENABLED),
        (0x0217, S.QUICK_STOP_ACTIVE),
        (0x0208, S.FAULT),
        (0x021F, S.FAULT_REACTION_ACTIVE),
        (0x0000, S.NOT_READY_TO_SWITCH_ON),
    ],
)
def test_decode_known_statuswords(sw: int, state: S) -> None:
    assert c.decode_statusword(sw) is state


def test_undefined_statusword_is_refused() -> None:
    with pytest.raises(c.StatuswordError, match="0x0001"):
        c.decode_statusword(0x0001)


@pytest.mark.parametrize(
    ("state", "cw", "after"),
    [
        (S.SWITCH_ON_DISABLED, 0x06, S.READY_TO_SWITCH_ON),  # 2 shutdown
        (S.READY_TO_SWITCH_ON, 0x07, S.SWITCHED_ON),  # 3 switch on
        (S.READY_TO_SWITCH_ON, 0x0F, S.OPERATION_ENABLED),  # 3 + 4
        (S.SWITCHED_ON, 0x0F, S.OPERATION_ENABLED),  # 4 enable operation
        (S.OPERATION_ENABLED, 0x07, S.SWITCHED_ON),  # 5 disable operation
        (S.SWITCHED_ON, 0x06, S.READY_TO_SWITCH_ON),  # 6
        (S.READY_TO_SWITCH_ON, 0x00, S.SWITCH_ON_DISABLED),  # 7 disable voltage
        (S.OPERATION_ENABLED, 0x06, S.READY_TO_SWITCH_ON),  # 8
        (S.OPERATION_ENABLED, 0x00, S.SWITCH_ON_DISABLED),  # 9
        (S.SWITCHED_ON, 0x02, S.SWITCH_ON_DISABLED),  # 10 quick stop outside operation
        (S.OPERATION_ENABLED, 0x02, S.QUICK_STOP_ACTIVE),  # 11
        (S.QUICK_STOP_ACTIVE, 0x00, S.SWITCH_ON_DISABLED),  # 12
        (S.QUICK_STOP_ACTIVE, 0x02, S.QUICK_STOP_ACTIVE),  # stays (option code 5..8)
        (S.QUICK_STOP_ACTIVE, 0x0F, S.OPERATION_ENABLED),  # 16
        (S.SWITCH_ON_DISABLED, 0x0F, S.SWITCH_ON_DISABLED),  # no such transition
        (S.FAULT, 0x0F, S.FAULT),  # only fault reset leaves fault
    ],
)
def test_transitions(state: S, cw: int, after: S) -> None:
    assert c.next_state(state, cw) is after


def test_fault_reset_acts_on_the_rising_edge_only() -> None:
    assert c.next_state(S.FAULT, 0x80, previous_cw=0x00) is S.SWITCH_ON_DISABLED  # 15
    assert c.next_state(S.FAULT, 0x80, previous_cw=0x80) is S.FAULT


def test_quick_stop_option_1_to_4_leaves_quick_stop() -> None:
    assert c.next_state(S.QUICK_STOP_ACTIVE, 0x02, quick_stop_stays=False) is S.SWITCH_ON_DISABLED


@pytest.mark.parametrize(
    ("cycle", "code"),
    [(0.004, (4, -3)), (0.001, (1, -3)), (0.0025, (25, -4)), (0.01, (10, -3)), (0.0005, (5, -4))],
)
def test_interpolation_period_code(cycle: float, code: tuple[int, int]) -> None:
    assert c.interpolation_period_code(cycle) == code
    assert c.interpolation_period(*code) == pytest.approx(cycle, rel=1e-12)


def test_interpolation_period_not_representable() -> None:
    with pytest.raises(ValueError, match="0x60C2"):
        c.interpolation_period_code(1 / 3)


def test_counts_per_unit() -> None:
    assert c.counts_per_unit("rad", 2**20, 1, 1, 1, 10_000, 1) == pytest.approx(
        2**20 / (2 * math.pi)
    )
    assert c.counts_per_unit("m", 2**20, 1, 5, 1, 10_000, 1) == pytest.approx(
        5 * 2**20 / 0.01
    )  # 5:1 gear
    with pytest.raises(ValueError, match="0x6092:1 feed = 0"):
        c.counts_per_unit("m", 2**20, 1, 1, 1, 0, 1)
