"""Both ends of the drive bus in one process: simulated drives over a plant, and the `CanDriver` talking to them.

For `bench run --drives local` and the unit tests: python-can's in-process virtual bus (a fresh channel name per
pair, so pairs never hear each other), the same code paths as over SocketCAN.
"""

from __future__ import annotations

import itertools
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from drivers.base import AxisLimits
from drivers.bus_log import BusLog
from drivers.can.channel import open_bus
from drivers.can_driver import CanDriver
from drivers.drive_rack import DriveRack, run_drive_rack
from drivers.eds_check import check_eds
from drivers.plant import JointPlant
from drivers.sensor_node import SENSOR_NODE_ID, LevelSource

_pairs = itertools.count(1)


def local_can_pair(n_axes: int, plant: JointPlant, axes: Sequence[AxisLimits], cycle_time: float,
                   level_source: LevelSource | None = None, *, channel: str | None = None,
                   node_ids: Sequence[int] | None = None, log_path: str | Path | None = None,
                   eds: str | Path | None = None, **driver_kwargs: Any) -> tuple[CanDriver, DriveRack]:
    """Start the drive rack on `plant` and bring up a `CanDriver` to it; closing the driver closes the rack.

    `channel` defaults to a new 'virtual:…' name; give 'vcan0' to run both ends over SocketCAN instead.
    `eds`: both ends build the drives' object dictionaries from it (default the shipped EDS); checked first,
    an unusable file raises `EdsError` before any bus is opened.
    `driver_kwargs` go to `CanDriver` (realtime, heartbeat_ms, sync_timeout, ...).
    """
    if n_axes != len(axes):
        raise ValueError(f"n_axes = {n_axes} but {len(axes)} axes given: one AxisLimits per axis")
    ids = list(node_ids) if node_ids is not None else list(range(1, n_axes + 1))
    if eds is not None:
        check_eds(eds, simulated=True)
    channel = channel or f"virtual:pourbench-{os.getpid()}-{next(_pairs)}"
    bus_log = BusLog(channel, log_path) if log_path is not None else None   # hears the drives boot too
    rack_bus = open_bus(channel)
    sensor_id = SENSOR_NODE_ID if level_source is not None else None
    rack = run_drive_rack(rack_bus, ids, plant, level_source, sensor_id or SENSOR_NODE_ID, eds)
    try:
        driver = CanDriver(axes, cycle_time, channel=channel, node_ids=ids, sensor_id=sensor_id,
                           physics_dt=plant.physics_dt, bus_log=bus_log, eds=eds, **driver_kwargs)
    except BaseException:
        rack.close()
        rack_bus.shutdown()
        if bus_log is not None:
            bus_log.stop()
        raise

    def close_rack() -> None:
        rack.close()
        rack_bus.shutdown()

    driver.close_hooks.append(close_rack)
    return driver, rack
