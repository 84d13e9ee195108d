"""Opening the CAN driver: both ends in one process (simulated drives over the run's plant,
optionally behind a fault injector), or the master alone for drives in another process or real
drives.

Local pairs use python-can's in-process virtual bus by default (a fresh channel name per pair, so
pairs never hear each other), or a vcan channel: the same code paths as over SocketCAN.
"""

from __future__ import annotations

import itertools
import os
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from drivers.base import AxisLimits, DriverError
from drivers.can.bus.channel import is_virtual_channel, open_bus
from drivers.can.devices.rack import DriveRack, run_drive_rack
from drivers.can.devices.sensor import SENSOR_NODE_ID
from drivers.can.files.bus_log import BusLog
from drivers.can.files.eds import EdsError, check_eds, load_eds, per_node
from drivers.can.master.driver import CanDriver
from drivers.can.options import axis_scales
from drivers.plant import JointPlant, LevelSource

_pairs = itertools.count(1)


class ChannelRefused(DriverError):
    """A CAN channel that may reach real motors, without --hardware."""


def check_channel(channel: str, node_ids: Sequence[int], hardware: bool) -> None:
    """Only vcan* and virtual channels unless `hardware`, and bridges whose far end is a virtual
    bus (asked at once: a bridge nobody serves is named within a second); then a warning names the
    channel and the nodes."""
    if is_virtual_channel(channel):
        return
    from drivers.can.bus.bridge import far_end, is_bridge

    if is_bridge(channel) and far_end(channel).startswith("Virtual bus"):
        return  # simulated drives in another process (bench drives --channel ws://...)
    if not hardware:
        raise ChannelRefused(
            f"--channel {channel}: not a vcan* or virtual channel; it may reach real drives. "
            "Give --hardware to enable them"
        )
    print(
        f"WARNING: --hardware: enabling CiA 402 nodes {list(node_ids)} on {channel}: real motors "
        "may move",
        file=sys.stderr,
    )


class _RackOnBus:
    """The local rack and the bus it answers on, closed together after the master."""

    def __init__(self, rack: DriveRack, bus) -> None:
        self.rack, self.bus = rack, bus

    def close(self) -> None:
        self.rack.close()
        self.bus.shutdown()


def check_eds_scaling(
    eds: str | Path | None,
    axes: Sequence[AxisLimits],
    node_ids: Sequence[int],
    scales: Sequence[float | None] | None = None,
) -> None:
    """The drives built from `eds` keep its position scaling (0x608F/0x6091/0x6092 defaults), or
    count with the user's `scales` (--scale) where given; every axis's limits must then fit the
    data types the bring-up writes them in. `EdsError` naming the file, before any bus opens (not
    a `DriverError` half-way through a bring-up)."""
    scales = [None] * len(axes) if scales is None else list(scales)
    from drivers.can import cia402
    from drivers.can.files.drive_file import twin_values
    from drivers.can.master.bringup import axis_parameters

    files = per_node(eds, len(node_ids))
    for node_id, axis, scale, f in zip(node_ids, axes, scales, files, strict=True):
        values, _ = twin_values(load_eds(f, node_id, simulated=True))
        try:
            cpu = scale or cia402.counts_per_unit(
                axis.unit, *(values[key] for key in cia402.POSITION_SCALING)
            )
            axis_parameters(f"node {node_id} (axis {axis.name})", axis, cpu)
        except (DriverError, ValueError, TypeError) as exc:
            source = f"counts per unit {scale:g}" if scale else f"{f or 'the shipped EDS'}"
            raise EdsError(f"{source}: position scaling: {exc}") from None


def twin_notes(drives) -> tuple[str, ...]:
    """The simulated drives' assumptions, each once with the nodes it holds for."""
    nodes: dict[str, list[int]] = {}
    for d in drives:
        for a in d.assumptions:
            nodes.setdefault(a.text, []).append(d.id)
    return tuple(
        f"simulated drive{'s' * (len(ids) > 1)} {','.join(map(str, ids))}: {text}"
        for text, ids in nodes.items()
    )


def open_local_pair(
    plant: JointPlant,
    axes: Sequence[AxisLimits],
    cycle_time: float,
    level_source: LevelSource | None = None,
    *,
    channel: str | None = None,
    node_ids: Sequence[int] | None = None,
    log_path: str | Path | None = None,
    eds: str | Path | None = None,
    inject=None,
    configure: bool = True,
    **driver_kwargs: Any,
) -> CanDriver:
    """Start the drive rack on `plant` and a configured `CanDriver` to it; closing the driver closes
    the rack.

    `channel` defaults to a new 'virtual:…' name; give 'vcan0' to run both ends over SocketCAN
    instead. `eds`: both ends build the drives' object dictionaries from it (default the shipped
    EDS), checked first. `inject`: a `drivers.can.devices.injector.FaultSpec` put between the rack
    and the master ('emcy:N' makes drive N fault when the injector arms). `driver_kwargs` go to
    `CanDriver` (realtime, heartbeat_ms, guard, bus_plan: a bus.yml's, whose nodes, files and
    scaling then hold for the rack too, ...).
    """
    plan = driver_kwargs.get("bus_plan")
    if plan is not None:  # a bus.yml's nodes, files and scaling, for both ends
        node_ids, eds, driver_kwargs["scales"] = plan.node_ids, plan.dcfs, plan.scales
    ids = list(node_ids) if node_ids is not None else list(range(1, len(axes) + 1))
    scales = driver_kwargs.get("scales")
    for f in {str(f) for f in per_node(eds, len(ids)) if f is not None}:
        check_eds(f, simulated=True)
    if eds is not None or scales is not None:
        check_eds_scaling(eds, axes, ids, scales)
    channel = channel or f"virtual:pourbench-{os.getpid()}-{next(_pairs)}"
    realtime = bool(
        driver_kwargs.get("realtime")
    )  # the log starts first: it hears the drives boot too
    bus_log = (
        BusLog.for_run(channel, log_path, cycle_time, realtime) if log_path is not None else None
    )
    rack_bus = open_bus(channel)
    injector = None
    if inject is not None:
        from drivers.can.devices.injector import FaultInjector, FaultSpecError

        if inject.kind in ("emcy", "heartbeat") and int(inject.param) not in ids:
            rack_bus.shutdown()
            raise FaultSpecError(
                f"--inject {inject.label}: node {int(inject.param)} is not on the bus (drives "
                f"{ids})"
            )
        racks: list[DriveRack] = []

        def arm(s) -> None:
            if s.kind == "emcy":
                racks[0].drives[ids.index(int(s.param))].inject_fault()

        injector = rack_bus = FaultInjector(rack_bus, inject, on_arm=arm)
    sensor_id = SENSOR_NODE_ID if level_source is not None else None
    try:
        rack = run_drive_rack(
            rack_bus,
            ids,
            plant,
            level_source,
            sensor_id or SENSOR_NODE_ID,
            eds,
            [a.unit for a in axes],
            scales,
        )
    except BaseException:
        rack_bus.shutdown()
        if bus_log is not None:
            bus_log.stop()
        raise
    if injector is not None:
        racks.append(rack)
    owner = _RackOnBus(rack, rack_bus)
    try:
        driver = CanDriver(
            axes,
            cycle_time,
            channel=channel,
            node_ids=ids,
            sensor_id=sensor_id,
            physics_dt=plant.physics_dt,
            bus_log=bus_log,
            eds=eds,
            owned=[owner],
            injector=injector,
            **driver_kwargs,
        )
    except BaseException:
        owner.close()
        if bus_log is not None:
            bus_log.stop()
        raise
    driver.rack = rack
    driver.twin_notes = twin_notes(rack.drives)
    if configure:
        driver.configure()  # on failure it closes itself, the rack and the log with it
    return driver


def local_can_pair(
    n_axes: int,
    plant: JointPlant,
    axes: Sequence[AxisLimits],
    cycle_time: float,
    level_source: LevelSource | None = None,
    **kwargs: Any,
) -> tuple[CanDriver, DriveRack]:
    """`open_local_pair` returning (driver, rack), for tests that reach into the simulated
    drives."""
    if n_axes != len(axes):
        raise ValueError(f"n_axes = {n_axes} but {len(axes)} axes given: one AxisLimits per axis")
    driver = open_local_pair(plant, axes, cycle_time, level_source, **kwargs)
    return driver, driver.rack


def open_master(
    axes: Sequence[AxisLimits],
    cycle_time: float,
    channel: str,
    *,
    sensor: bool,
    node_ids: Sequence[int] | None = None,
    hardware: bool = False,
    configure: bool = True,
    **driver_kwargs: Any,
) -> CanDriver:
    """The master alone, for drives in another process (`bench drives --scenario`) or real
    drives: generous bounds (not pacing), since drives in another process, or an emulated kernel,
    answer late."""
    ids = list(node_ids) if node_ids is not None else list(range(1, len(axes) + 1))
    check_channel(channel, ids, hardware)
    # a plant in another process under an emulated CPU (the qemu guest) stalls for seconds now and
    # then (seen: a TPDO more than 2 s late near the end of a 50-cycle run); a frame that never
    # comes is still named, later
    kwargs = {"boot_timeout": 10.0, "sync_timeout": 10.0} | driver_kwargs
    driver = CanDriver(
        axes,
        cycle_time,
        channel=channel,
        node_ids=ids,
        sensor_id=SENSOR_NODE_ID if sensor else None,
        **kwargs,
    )
    if configure:
        driver.configure()
    return driver


def _bus_plan(req, remote: bool):
    """The request's bus.yml resolved against its robot and cycle (None without one)."""
    if req.bus is None:
        return None
    from drivers.can.files.bus_plan import plan_bus
    from drivers.can.files.bus_yml import BusFileError

    try:
        return plan_bus(
            req.bus,
            req.axes,
            req.cycle_time,
            asked_mode=req.position_mode or "auto",
            sensor_id=SENSOR_NODE_ID if (req.sensor_node or req.levels is not None) else None,
            simulated=not remote,
        )
    except BusFileError as exc:
        raise DriverError(f"--bus {exc}") from None


def can_from_request(req) -> CanDriver:
    """The CAN entry of `drivers.registry`: a `DriveRequest` -> the local pair or the master
    alone (not yet configured)."""
    channel = req.channel or "virtual"
    drives = req.drives or "local"
    log_path = req.log_dir / "bus.log" if req.log_dir is not None else None
    plan = _bus_plan(req, drives == "remote")  # its nodes, files and scaling: CanDriver's own
    if drives == "remote":
        if channel == "virtual":
            raise DriverError(
                "--channel virtual with --drives remote: python-can's virtual bus lives inside one "
                "process, so no drive in another process is on it; serve them with `bench drives "
                "--channel ws://127.0.0.1:PORT --scenario NAME` and give --channel "
                "ws://127.0.0.1:PORT here, or use --drives local"
            )
        if req.inject is not None:
            raise DriverError(
                f"--inject {req.inject.label}: needs --drives local (the injector sits in front of "
                "the simulated drives)"
            )
        return open_master(
            req.axes,
            req.cycle_time,
            channel,
            sensor=req.sensor_node,
            hardware=req.hardware,
            physics_dt=req.physics_dt,
            log_path=log_path,
            realtime=req.realtime,
            eds=req.eds,
            guard=req.guard,
            configure=False,
            survey=req.survey,
            position_mode=req.position_mode or "auto",
            scales=axis_scales(req.scale, req.axes),
            bus_plan=plan,
        )
    if drives != "local":
        raise DriverError(f"--drives {drives}: must be 'local' or 'remote'")
    if req.plant is None:
        raise DriverError(
            "--drives local: needs the run's plant (this process hosts the simulated drives)"
        )
    ids = list(range(1, len(req.axes) + 1)) if plan is None else plan.node_ids
    check_channel(channel, ids, req.hardware)
    if not is_virtual_channel(channel):
        raise DriverError(
            f"--channel {channel} with --drives local: the simulated drives would answer on a bus "
            "that may reach real ones (node IDs would collide); use --drives remote for real drives"
        )
    return open_local_pair(
        req.plant,
        req.axes,
        req.cycle_time,
        req.levels,
        channel=None if channel == "virtual" else channel,
        log_path=log_path,
        eds=req.eds,
        inject=req.inject,
        realtime=req.realtime,
        guard=req.guard,
        configure=False,
        survey=req.survey,
        position_mode=req.position_mode or "auto",
        scales=axis_scales(req.scale, req.axes),
        bus_plan=plan,
    )


def injected_can_pair(spec, plant, axes, cycle_time: float, level_source=None, **kwargs):
    """`open_local_pair` with a FaultInjector on the rack's bus: (driver, rack, injector);
    closing the driver closes the rack and the injector."""
    driver = open_local_pair(plant, axes, cycle_time, level_source, inject=spec, **kwargs)
    return driver, driver.rack, driver.injector
