"""A bus log cut into control cycles: what each SYNC closed (RPDOs before it) and what came back
(TPDOs after it).

Shared by the replay, the dry-run report and the log review. Frames are decoded by object index
through a `PdoMap` (the bench's layout by default, or a drive EDS's PDO defaults), positions scaled
by the layout's counts per unit, so it reads exactly what the master configured wherever the mapping
put each object.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field

import can
import numpy as np

from drivers.base import DriveState
from drivers.can import cia402 as c
from drivers.can.devices.sensor import decode_level
from drivers.can.pdo.layout import SETPOINTS, SYNC_ID, TPDO_LEVELS, BusLayout
from drivers.can.pdo.map import PdoMap

LEVEL_1, LEVEL_2 = (e.key for e in TPDO_LEVELS.entries)  # the sensor's two process values


@dataclass
class Cycle:
    """One SYNC: `time` is its timestamp; arrays are per axis in layout order, positions SI."""

    time: float
    controlword: np.ndarray
    target: np.ndarray  # SI: the latest RPDO target of each drive when the SYNC went out
    statusword: np.ndarray  # after the SYNC (-1 where no TPDO came)
    actual: np.ndarray  # SI, NaN where no TPDO came
    velocity: np.ndarray
    following_error: np.ndarray  # SI (0x60F4), NaN where no drive sent it
    levels: tuple[float, float] | None = None
    rpdo_nodes: set[int] = field(default_factory=set)  # nodes whose RPDO preceded this SYNC
    tpdo_nodes: set[int] = field(default_factory=set)  # nodes whose status TPDO followed it

    def enabled(self) -> bool:
        """Every drive commanded 0x0F and reporting operation enabled (a statusword matching no
        CiA 402 state raises `drivers.can.cia402.StatuswordError`)."""
        return all(c.commands_enable(int(cw)) for cw in self.controlword) and all(
            sw >= 0 and c.decode_statusword(int(sw)) is DriveState.OPERATION_ENABLED
            for sw in self.statusword
        )

    def complete(self, layout: BusLayout) -> bool:
        ids = {a.node_id for a in layout.axes}
        return self.rpdo_nodes >= ids and self.tpdo_nodes >= ids


def decode_cycles(
    frames: Iterable[can.Message], layout: BusLayout, pdos: PdoMap | None = None
) -> list[Cycle]:
    """Every SYNC of the log in order; frames before the first SYNC only set the latest RPDO
    values. A node "answered" a SYNC when a TPDO carrying its statusword followed it."""
    pdos = pdos or PdoMap.from_layout(layout)
    k_of = {a.node_id: k for k, a in enumerate(layout.axes)}
    cpu = np.array([a.counts_per_unit for a in layout.axes])
    n = len(layout.axes)
    cw, target = np.zeros(n, dtype=int), np.full(n, np.nan)
    seen_rx: set[int] = set()
    cycles: list[Cycle] = []
    setpoint = SETPOINTS[layout.mode].key
    for msg in frames:
        if msg.is_error_frame or msg.is_remote_frame:
            continue
        cob = msg.arbitration_id
        if cob == SYNC_ID:
            cycles.append(
                Cycle(
                    msg.timestamp,
                    cw.copy(),
                    target / cpu,
                    np.full(n, -1),
                    np.full(n, np.nan),
                    np.full(n, np.nan),
                    np.full(n, np.nan),
                    rpdo_nodes=seen_rx,
                )
            )
            seen_rx = set()
            continue
        frame = pdos.frames.get(cob)
        if frame is None:
            continue
        v = frame.spec.decode(bytes(msg.data))
        if frame.spec.direction == "rx":
            k = k_of.get(frame.node_id)
            if k is None:
                continue
            if c.CONTROLWORD in v:
                cw[k] = v[c.CONTROLWORD]
            if setpoint in v:
                target[k] = v[setpoint]
            seen_rx.add(frame.node_id)
        elif cycles:
            _take_tx(cycles[-1], frame.node_id, v, k_of, cpu)
    return cycles


def _take_tx(
    cy: Cycle, node_id: int, v: dict[int, int], k_of: dict[int, int], cpu: np.ndarray
) -> None:
    if LEVEL_1 in v and LEVEL_2 in v:
        cy.levels = (decode_level(v[LEVEL_1]), decode_level(v[LEVEL_2]))
    k = k_of.get(node_id)
    if k is None:
        return
    if c.STATUSWORD in v:
        cy.statusword[k] = v[c.STATUSWORD]
        cy.tpdo_nodes.add(node_id)
    if c.POSITION_ACTUAL in v:
        cy.actual[k] = v[c.POSITION_ACTUAL] / cpu[k]
    if c.VELOCITY_ACTUAL in v:
        cy.velocity[k] = v[c.VELOCITY_ACTUAL] / cpu[k]
    if c.FOLLOWING_ERROR_ACTUAL in v:
        cy.following_error[k] = v[c.FOLLOWING_ERROR_ACTUAL] / cpu[k]
