"""The drive rack: the simulated drives and sensor on one CAN network, and the one owner of the
plant's stepping.

On each SYNC every drive applies its latest RPDO (state machine, target), the plant runs the cycle
exactly as under `SimDriver` (`JointPlant.move_cycle`: linear interpolation at the cycle's constant
velocity, all axes together), and then each node sends its EMCY (if it faulted) and its TPDOs. A
quick-stop ramp's cycle is interpolated the same way, at its mean velocity. Axis k of the plant
belongs to the k-th node ID given.
"""

from __future__ import annotations

import logging
import threading
from collections.abc import Sequence
from pathlib import Path

import can
import canopen
import numpy as np

from drivers.can.devices.drive import DriveNode
from drivers.can.devices.heartbeat import KeptHeartbeat
from drivers.can.devices.sensor import SENSOR_NODE_ID, SensorNode
from drivers.can.files.eds import check_eds, per_node
from drivers.plant import JointPlant, LevelSource

log = logging.getLogger(__name__)


class DriveRack:
    def __init__(
        self,
        network: canopen.Network,
        node_ids: Sequence[int],
        plant: JointPlant,
        level_source: LevelSource | None = None,
        sensor_id: int = SENSOR_NODE_ID,
        eds: str | Path | Sequence[str | Path] | None = None,
        units: Sequence[str] | None = None,
        scales: Sequence[float | None] | None = None,
    ) -> None:
        ids = list(node_ids)
        files = per_node(eds, len(ids))
        q, _ = plant.joint_state()
        if len(ids) != len(q):
            raise ValueError(
                f"{len(ids)} node IDs for a plant with {len(q)} axes: one node per axis"
            )
        if len(set(ids)) != len(ids) or sensor_id in ids:
            raise ValueError(f"node IDs {ids} (sensor {sensor_id}): must be distinct")
        self.network = network
        self.plant = plant
        self._heartbeats: list[KeptHeartbeat] = []
        self._plain_periodic = network.send_periodic
        network.send_periodic = self._send_periodic  # the nodes' heartbeats: kept by SYNC too
        units = [None] * len(ids) if units is None else list(units)
        scales = [None] * len(ids) if scales is None else list(scales)
        self.drives = [  # eds: a vendor's; units: the axes', for a file without 0x60A8; scales:
            # the user's counts per unit (--scale), in place of the file's
            DriveNode(i, period_check=self._period_fits, eds=f, unit=u, scale=k)
            for i, f, u, k in zip(ids, files, units, scales, strict=True)
        ]
        self.sensor = SensorNode(level_source, sensor_id) if level_source is not None else None
        self.sync_count = 0
        self.errors: list[
            str
        ] = []  # exceptions raised while handling a SYNC (the bus thread must not die)
        self._synced = threading.Condition()
        for drive, q_k in zip(self.drives, q, strict=True):
            drive.hold_at(float(q_k))
            drive.attach(network)
        if self.sensor is not None:
            self.sensor.attach(network)
        network.subscribe(0x80, self._on_sync)

    def _send_periodic(self, can_id: int, data, period: float, remote: bool = False):
        """canopen's `Network.send_periodic` for the nodes on this network: a heartbeat
        (0x701-0x77F) becomes a `KeptHeartbeat`, beaten at every SYNC as well as by its timer."""
        if remote or not 0x701 <= can_id <= 0x77F:
            return self._plain_periodic(can_id, data, period, remote)
        task = KeptHeartbeat(self.network.bus, can_id, bytes(data), period)
        self._heartbeats = [t for t in self._heartbeats if not t.stopped] + [task]
        return task

    def _period_fits(self, period: float) -> bool:
        steps = period / self.plant.physics_dt
        return round(steps) >= 1 and abs(steps - round(steps)) < 1e-6

    def _on_sync(self, can_id: int, data: bytearray, timestamp: float) -> None:
        try:
            self.step_cycle()
        except Exception as exc:  # noqa: BLE001 - reported through .errors and the log, never swallowed
            log.exception("drive rack: SYNC handling failed")
            self.errors.append(f"{type(exc).__name__}: {exc}")

    def step_cycle(self) -> None:
        """One SYNC: apply targets, interpolate and step the plant, then every node answers."""
        cycle = self.drives[0].interpolation_period()
        steps = round(cycle / self.plant.physics_dt)
        q, _ = self.plant.joint_state()
        seg = np.array([d.begin_cycle(float(q[k]), cycle) for k, d in enumerate(self.drives)])
        # as SimDriver: the demand runs linearly from start to end, at the cycle's constant velocity
        self.plant.move_cycle(seg[:, 0], seg[:, 1], steps)
        q, qd = self.plant.joint_state()
        for k, d in enumerate(self.drives):
            d.end_cycle(float(q[k]), float(qd[k]), cycle)
        if self.sensor is not None:
            self.sensor.on_sync(cycle)
        for beat in self._heartbeats:  # a node answering SYNC beats on time, whatever its timer
            beat.beat_if_due()  # (a stopped one stays silent)
        end_cycle = getattr(
            self.network.bus, "end_cycle", None
        )  # a FaultInjector releases the cycle's frames
        if end_cycle is not None:
            end_cycle()
        with self._synced:
            self.sync_count += 1
            self._synced.notify_all()

    def wait_syncs(self, count: int, timeout: float) -> bool:
        """Block until `count` SYNCs were handled in total (for a process that only runs the
        drives)."""
        with self._synced:
            return self._synced.wait_for(lambda: self.sync_count >= count, timeout)

    @property
    def all_stopped(self) -> bool:
        """Every node was sent NMT stop (the master's way of ending a run)."""
        nodes = [d.node for d in self.drives] + ([self.sensor.node] if self.sensor else [])
        return all(n.nmt.state == "STOPPED" for n in nodes)

    def close(self) -> None:
        """Stop the heartbeats and leave the network; the bus belongs to whoever opened it."""
        for d in self.drives:
            d.node.nmt.stop_heartbeat()
        if self.sensor is not None:
            self.sensor.node.nmt.stop_heartbeat()
        if self.network.notifier is not None:
            self.network.notifier.stop(1.0)
            self.network.notifier = None


def run_drive_rack(
    bus: can.BusABC,
    nodes: Sequence[int],
    plant: JointPlant,
    level_source: LevelSource | None = None,
    sensor_id: int = SENSOR_NODE_ID,
    eds: str | Path | Sequence[str | Path] | None = None,
    units: Sequence[str] | None = None,
    scales: Sequence[float | None] | None = None,
) -> DriveRack:
    """Start simulated drives (and the level sensor if a source is given) on `bus`; returns at
    once, the drives answer from the bus's receive thread until `close()`. The plant is any
    `JointPlant` (ServoPlant, PyBullet). `eds`: the drives' EDS (default the shipped one); an
    unusable file raises `EdsError` before anything starts; one file per node (a bus.yml's) where
    a sequence is given."""
    for f in {str(f) for f in per_node(eds, len(nodes)) if f is not None}:
        check_eds(f, simulated=True)
    network = canopen.Network(bus)
    network.NOTIFIER_CYCLE = 0.05  # receive timeout: bounds how long close() waits for the thread
    network.connect()
    try:
        return DriveRack(network, nodes, plant, level_source, sensor_id, eds, units, scales)
    except BaseException:
        network.notifier.stop(1.0)  # the bus stays open: it belongs to the caller
        network.notifier = None
        raise
