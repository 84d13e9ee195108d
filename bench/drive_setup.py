"""Which driver a run uses: the simulator's own servo loops, or CiA 402 drives behind a CAN bus.

`--driver can` with local drives starts the simulated drive rack on the run's own PyBullet world (both ends in
this process, python-can's `virtual` bus or a vcan channel); the master then knows only what crosses the bus:
setpoints go out as RPDOs, actual positions and both liquid levels come back as TPDOs. Only `vcan*` and
`virtual` channels are accepted unless `hardware=True`, and then a warning names the channel and the nodes.
"""

from __future__ import annotations

import json
import sys
from contextlib import contextmanager
from contextvars import ContextVar
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from drivers.base import AxisLimits, Driver, DriverError
from drivers.fault_injector import FaultSpec
from drivers.plant import JointPlant
from drivers.sim import SimDriver


class ChannelRefused(DriverError):
    """A CAN channel that may reach real motors, without --hardware."""


def check_channel(channel: str, node_ids: list[int], hardware: bool) -> None:
    safe = channel.startswith("vcan") or channel == "virtual" or channel.startswith("virtual:")
    if safe:
        return
    if not hardware:
        raise ChannelRefused(f"--channel {channel}: not a vcan* or virtual channel; it may reach real drives. "
                             "Give --hardware to enable them")
    print(f"WARNING: --hardware: enabling CiA 402 nodes {node_ids} on {channel}: real motors may move",
          file=sys.stderr)


# `bench run --inject`: the fault to put between the local drives and the master (a context, so the run code
# between the CLI and open_drives needs no parameter for it)
INJECTED_FAULT: ContextVar[FaultSpec | None] = ContextVar("INJECTED_FAULT", default=None)


@contextmanager
def injecting(spec: FaultSpec | None):
    token = INJECTED_FAULT.set(spec)
    try:
        yield
    finally:
        INJECTED_FAULT.reset(token)


# `bench run --eds`: the drives' EDS (a vendor's) for both ends of a local pair; None: the shipped one
DRIVE_EDS: ContextVar[Path | None] = ContextVar("DRIVE_EDS", default=None)


@contextmanager
def using_eds(path: str | Path | None):
    token = DRIVE_EDS.set(Path(path) if path is not None else None)
    try:
        yield
    finally:
        DRIVE_EDS.reset(token)


class HeldLevels:
    """The level sensors' latest reading, held between samples (a sensor node sends what it last measured);
    `source` is set to anything with a `last_levels` (dp1, dp2) attribute, e.g. the liquid rig."""

    def __init__(self, still_depth: float) -> None:
        self.source = None
        self._still = (still_depth, still_depth)

    def levels(self) -> tuple[float, float]:
        return self._still if self.source is None else self.source.last_levels


@dataclass
class DriveSetup:
    driver: Driver
    kind: str                      # "sim" or "can"
    bus_log: Path | None = None    # candump log of the whole bus (with .dbc and layout beside it)
    held: HeldLevels | None = None

    def master_levels(self) -> np.ndarray | None:
        """Both levels as the master decoded them from this cycle's sensor TPDO (m), CAN only."""
        if self.kind != "can":
            return None
        return np.asarray(self.driver.read_levels(), dtype=float)


def open_drives(kind: str, plant: JointPlant, axes: tuple[AxisLimits, ...], cycle_time: float, *,
                channel: str = "virtual", hardware: bool = False, log_dir: Path | None = None,
                still_depth: float | None = None, realtime: bool = False) -> DriveSetup:
    if kind == "sim":
        return DriveSetup(SimDriver(plant, axes, cycle_time), "sim")
    if kind != "can":
        raise ValueError(f"driver = {kind!r}: must be 'sim' or 'can'")
    from drivers.can_setup import local_can_pair

    node_ids = list(range(1, len(axes) + 1))
    check_channel(channel, node_ids, hardware)
    held = HeldLevels(still_depth) if still_depth is not None else None
    log = (log_dir / "bus.log") if log_dir is not None else None
    if (spec := INJECTED_FAULT.get()) is not None:
        driver = _faulty_pair(spec, plant, axes, cycle_time, held, channel, node_ids, log, realtime)
        return DriveSetup(driver, "can", bus_log=log, held=held)
    driver, _rack = local_can_pair(len(axes), plant, axes, cycle_time, held,
                                   channel=None if channel == "virtual" else channel, node_ids=node_ids,
                                   log_path=log, realtime=realtime, eds=DRIVE_EDS.get())
    return DriveSetup(driver, "can", bus_log=log, held=held)


def _faulty_pair(spec: FaultSpec, plant: JointPlant, axes: tuple[AxisLimits, ...], cycle_time: float,
                 held: HeldLevels | None, channel: str, node_ids: list[int], log: Path | None, realtime: bool):
    """The local pair with a FaultInjector on the rack's bus; on close, the injector's and the master's record
    go to bus.fault.json beside the log (summary.json's "fault" block)."""
    from drivers.can.faults import FAULT_RECORD
    from drivers.fault_injector import injected_can_pair

    driver, _rack, injector = injected_can_pair(spec, plant, axes, cycle_time, held,
                                                channel=None if channel == "virtual" else channel,
                                                node_ids=node_ids, log_path=log, realtime=realtime)

    def record() -> None:
        if log is not None:
            doc = injector.record() | {"detected": driver.detected, "cause_sync": driver.monitor.cause_sync,
                                       "tolerated_missing_cycles": driver.monitor.tolerated_misses,
                                       "late_tpdos": driver.monitor.late_tpdos}
            (log.parent / FAULT_RECORD).write_text(json.dumps(doc, indent=2) + "\n")

    driver.close_hooks.append(record)
    return driver
