"""Faults as codes with their text (as Ruckig's `Result`): what a run's consumers branch on is
the code, the text is for people. `Fault` is a `str` (its text), so logs, JSON and messages carry
it unchanged."""

from __future__ import annotations

import enum


class FaultCode(enum.StrEnum):
    FOLLOWING_ERROR = "following_error"  # a drive's |demand - actual| beyond its window 0x6065
    POSITION_LIMIT = "position_limit"  # a target beyond the software limits 0x607D
    VELOCITY_LIMIT = "velocity_limit"  # a target step faster than 0x607F
    MASTER_HEARTBEAT_LOST = "master_heartbeat_lost"  # a drive lost the master's heartbeat (0x1016)
    DRIVE_FAULT = "drive_fault"  # any other EMCY, or a statusword in fault without one
    HEARTBEAT_LOST = "heartbeat_lost"  # the master lost a node's heartbeat
    TPDO_LOST = "tpdo_lost"  # a cyclic TPDO missing after its SYNC and never come
    TPDO_DUPLICATED = "tpdo_duplicated"  # received more than once after one SYNC
    TPDO_LOSS_RATE = "tpdo_loss_rate"  # a tolerant monitor's loss budget exceeded
    BUS_ERROR = "bus_error"  # an error frame or bus-off
    INTERRUPTED = "interrupted"  # SIGINT / SIGTERM stopped the run


class Fault(str):
    """One active fault: its text (the str) and its `code`."""

    code: FaultCode

    def __new__(cls, code: FaultCode, text: str) -> Fault:
        self = super().__new__(cls, text)
        self.code = FaultCode(code)
        return self

    def __reduce__(self):  # pickles (a worker process) as code + text
        return (Fault, (self.code, str(self)))
