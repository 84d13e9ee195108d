"""A bus log turned into what the drives were told, what they did and in which state, per SYNC
cycle.

The log's layout comes from (in this order) a layout file (the bench's own, beside a `bus.log`), a
DBC, or a drive EDS with the node ids; the robot from the scenario given, or the shipped scenario
whose robot has the layout's axes. Whatever the log itself does not say is listed in `assumed`;
whatever makes the review incomplete (a cut file, a node that never answered) in `warnings`.

The clock: SYNC stamps from the first SYNC for a paced run; an as-fast-as-possible dry run's stamps
are no cycle, so there the time is the cycle count times the period. The bench's layout file says
which the run was; for a log without it (a DBC, an EDS) the stamps count as paced when their median
period is within 10 % of the nominal cycle (an unpaced run on a loaded machine can come that close:
the layout's word comes first).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from drivers.base import AxisLimits
from drivers.can import cia402 as c
from drivers.can.devices.sensor import SENSOR_NODE_ID
from drivers.can.files.log_decode import Cycle, decode_cycles
from drivers.can.files.log_events import Emcy, StateChange, emcy_frames, state_changes, sync_stats
from drivers.can.files.log_read import LogFrames, read_frames
from drivers.can.pdo.layout import (
    SETPOINTS,
    SYNC_ID,
    TPDO_LEVELS,
    AxisBus,
    BusLayout,
    layout_path,
)
from drivers.can.pdo.map import PdoMap

PACED_TOLERANCE = 0.10  # a median SYNC period within 10 % of nominal: the stamps are the cycle


class LogReviewError(ValueError):
    """A log the review cannot turn into a recording; one line naming the file and what is
    missing."""


@dataclass(frozen=True)
class LayoutChoice:
    layout: BusLayout
    pdos: PdoMap
    assumed: list[str]


@dataclass
class ReviewedLog:
    log: Path
    frames: int
    layout: BusLayout
    pdo_source: str
    clock: str  # "stamps" or "cycles"
    t: np.ndarray  # (N,) s since the first SYNC
    target: np.ndarray  # (N, n) SI
    actual: np.ndarray  # (N, n) SI, NaN where the drive did not answer
    velocity: np.ndarray
    following_error: np.ndarray  # (N, n) SI: 0x60F4 where the drives send it, else target - actual
    statusword: np.ndarray  # (N, n), -1 where no TPDO came
    controlword: np.ndarray
    levels: np.ndarray | None  # (K, 2) m at levels_t
    levels_t: np.ndarray | None
    levels_source: str | None
    emcy: list[Emcy]
    states: list[StateChange]
    sync: dict
    t_enable: (
        float | None
    )  # first cycle with every drive commanded 0x0F and reporting operation enabled
    stamp0: float = 0.0  # the first SYNC's own stamp (s, the log's clock)
    assumed: list[str] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)

    @property
    def axes(self) -> tuple[AxisLimits, ...]:
        return tuple(a.axis for a in self.layout.axes)

    @property
    def node_ids(self) -> list[int]:
        return [a.node_id for a in self.layout.axes]

    def filled_actual(self) -> np.ndarray:
        """Actual positions with each gap held at the last answer (the first answer before it)."""
        out = self.actual.copy()
        for k in range(out.shape[1]):
            ok = np.flatnonzero(np.isfinite(out[:, k]))
            if len(ok):
                idx = np.maximum.accumulate(
                    np.where(np.isfinite(out[:, k]), np.arange(len(out)), -1)
                )
                out[:, k] = out[np.where(idx < 0, ok[0], idx), k]
        return out


def choose_layout(
    log: Path,
    frames: LogFrames,
    robot_axes: tuple[AxisLimits, ...] | None,
    *,
    layout_file: str | Path | None = None,
    dbc: str | Path | None = None,
    eds: str | Path | None = None,
    nodes: list[int] | None = None,
) -> LayoutChoice:
    """The layout a log is decoded with, and what had to be assumed for it."""
    from drivers.can.files.dbc_import import DbcLayoutError, layout_from_dbc

    if eds is not None:
        if not nodes:
            raise LogReviewError("--eds needs --nodes: the drives' node ids, in axis order")
        if robot_axes is None or len(robot_axes) != len(nodes):
            n = "no robot" if robot_axes is None else f"{len(robot_axes)} axes"
            raise LogReviewError(
                f"--nodes {' '.join(map(str, nodes))}: {len(nodes)} drives, the robot has {n} "
                "(give --scenario with the robot of the log)"
            )
        return _eds_layout(Path(eds), nodes, robot_axes, frames)
    try:
        if dbc is not None:
            layout = layout_from_dbc(dbc)
            return LayoutChoice(
                layout,
                PdoMap.from_layout(layout),
                [f"PDO layout and scaling from {Path(dbc).name}"],
            )
        lp = Path(layout_file) if layout_file else layout_path(log)
        if lp.is_file():
            layout = BusLayout.load(lp)
            return LayoutChoice(layout, PdoMap.from_layout(layout), [])
    except DbcLayoutError as exc:
        raise LogReviewError(str(exc)) from None
    except (OSError, ValueError) as exc:
        raise LogReviewError(f"{layout_file or dbc}: {exc}") from None
    if layout_file:
        raise LogReviewError(f"{layout_file}: no such layout file")
    raise LogReviewError(
        f"{log}: unknown layout: no {layout_path(log).name} beside it (a bench CAN run writes "
        "one); give --layout FILE, --dbc FILE, or --eds FILE --nodes N ... with --scenario"
    )


def _eds_layout(
    eds: Path, nodes: list[int], axes: tuple[AxisLimits, ...], frames: LogFrames
) -> LayoutChoice:
    """PDOs and position scaling from the EDS defaults; the cycle from the log's SYNC stamps."""
    from drivers.can.files.drive_file import twin_values
    from drivers.can.files.eds import EdsError, import_od

    try:
        od = import_od(eds, nodes[0])
        values, assumptions = twin_values(od)  # the reference drive's where the file is silent
        scaling = [values[key] for key in c.POSITION_SCALING]
        cpu = [c.counts_per_unit(a.unit, *scaling) for a in axes]
        scaling_assumed = [
            a.text for a in assumptions if (a.index, a.subindex) in c.POSITION_SCALING
        ]
        sensor = None  # the bench's level-sensor node, when its TPDO is on the bus
        if any(m.arbitration_id == TPDO_LEVELS.cob_id(SENSOR_NODE_ID) for m in frames.frames):
            sensor = PdoMap.from_layout(BusLayout(0.0, (), SENSOR_NODE_ID))
        pdos = PdoMap.from_eds(eds, nodes, sensor)
    except (EdsError, KeyError, ValueError) as exc:
        raise LogReviewError(f"{eds}: {exc}") from None
    syncs = np.array([m.timestamp for m in frames.frames if m.arbitration_id == SYNC_ID])
    if len(syncs) < 2:
        raise LogReviewError(
            f"{frames.path}: {len(syncs)} SYNC frames: the cycle cannot be read from the log"
        )
    cycle = float(np.median(np.diff(syncs)))
    ip = SETPOINTS["ip"].key
    streams_ip = any(ip in {e.key for e in f.spec.entries} for f in pdos.frames.values())
    layout = BusLayout(
        cycle,
        tuple(AxisBus(n, a, k) for n, a, k in zip(nodes, axes, cpu, strict=True)),
        SENSOR_NODE_ID if sensor else None,
        mode="ip" if streams_ip else "csp",
    )
    assumed = [
        f"PDO mapping: {pdos.source}",
        "position scaling: the EDS defaults of 0x608F/0x6091/0x6092 "
        f"({', '.join(map(str, scaling))})",
        *scaling_assumed,
        f"position mode: {layout.mode} (the setpoint the RPDO defaults map)",
        f"cycle: the median SYNC period of the log, {cycle * 1e3:.4g} ms",
        "axes (names, units, limits): the scenario's robot, drive k = axis k",
    ]
    if sensor:
        assumed.append(f"level sensor: node 0x{SENSOR_NODE_ID:02X} with the bench's sensor TPDO1")
    return LayoutChoice(layout, pdos, assumed)


def _enabled(cy: Cycle) -> bool:
    """A real log may hold a statusword no CiA 402 state matches: that cycle is not enabled (its
    state change shows it by name), where the replay refuses the log."""
    try:
        return cy.enabled()
    except c.StatuswordError:
        return False


def review_frames(frames: LogFrames, choice: LayoutChoice) -> ReviewedLog:
    layout = choice.layout
    cycles = decode_cycles(frames.frames, layout, choice.pdos)
    if not cycles:
        raise LogReviewError(
            f"{frames.path}: {len(frames.frames)} frames and no SYNC (0x080): no cycle to review"
        )
    stamps = np.array([cy.time for cy in cycles])
    stats = sync_stats(stamps, layout.cycle_time)
    median = stats.get("median_period_s", layout.cycle_time)
    paced = (
        layout.paced
        if layout.paced is not None
        else abs(median - layout.cycle_time) <= PACED_TOLERANCE * layout.cycle_time
    )
    assumed = list(choice.assumed)
    if paced:
        t = stamps - stamps[0]
    else:
        t = np.arange(len(cycles)) * layout.cycle_time
        why = (
            "the layout says the run was not paced" if layout.paced is not None else "not the cycle"
        )
        assumed.append(
            f"clock: SYNC k at k x {layout.cycle_time * 1e3:g} ms (the stamps' median period is "
            f"{median * 1e3:.3g} ms: an unpaced dry run's wall clock, {why})"
        )
        stats = {
            "count": stats["count"],
            "nominal_period_s": layout.cycle_time,
            "paced": False,
            "median_stamp_period_s": median,
        }
    n = len(layout.axes)
    stack = {
        name: np.array([getattr(cy, name) for cy in cycles]).reshape(len(cycles), n)
        for name in ("target", "actual", "velocity", "following_error", "statusword", "controlword")
    }
    fe = stack["following_error"]
    fe = np.where(np.isfinite(fe), fe, stack["target"] - stack["actual"])
    emcy = emcy_frames(frames.frames, [a.node_id for a in layout.axes])
    if not paced:  # an EMCY's time is that of the SYNC it followed
        idx = np.clip(
            np.searchsorted(stamps, [e.time for e in emcy], side="right") - 1, 0, len(t) - 1
        )
        emcy = [
            Emcy(float(t[i]), e.node_id, e.code, e.register, e.vendor)
            for e, i in zip(emcy, idx, strict=True)
        ]
    else:
        emcy = [Emcy(e.time - stamps[0], e.node_id, e.code, e.register, e.vendor) for e in emcy]
    names = [a.axis.name for a in layout.axes]
    states = state_changes(t, stack["statusword"], [a.node_id for a in layout.axes], names)
    warnings = []
    if frames.truncated:
        warnings.append(f"truncated log: {frames.truncated}")
    for k, a in enumerate(layout.axes):
        if not np.any(stack["statusword"][:, k] >= 0):
            warnings.append(
                f"node {a.node_id} ({a.axis.name}) never answered: no TPDO with its statusword "
                f"after any of the {len(cycles)} SYNCs"
            )
    levels = [cy.levels for cy in cycles]
    have = [i for i, lv in enumerate(levels) if lv is not None]
    first = next((i for i, cy in enumerate(cycles) if _enabled(cy)), None)
    return ReviewedLog(
        log=frames.path,
        frames=len(frames.frames),
        layout=layout,
        pdo_source=choice.pdos.source,
        clock="stamps" if paced else "cycles",
        t=t,
        target=stack["target"],
        actual=stack["actual"],
        velocity=stack["velocity"],
        following_error=fe,
        statusword=stack["statusword"].astype(int),
        controlword=stack["controlword"].astype(int),
        levels=np.array([levels[i] for i in have]) if have else None,
        levels_t=t[have] if have else None,
        levels_source=f"bus: sensor node 0x{layout.sensor_id:02X}" if have else None,
        emcy=emcy,
        states=states,
        sync=stats,
        t_enable=None if first is None else float(t[first]),
        stamp0=float(stamps[0]),
        assumed=assumed,
        warnings=warnings,
    )


def review_log(
    log: str | Path, robot_axes: tuple[AxisLimits, ...] | None = None, **layout_args
) -> ReviewedLog:
    """Read, choose the layout, decode: the whole review of a log but the outputs."""
    from drivers.can.files.log_read import LogReadError

    log = Path(log)
    try:
        frames = read_frames(log)
    except LogReadError as exc:
        raise LogReviewError(str(exc)) from None
    choice = choose_layout(log, frames, robot_axes, **layout_args)
    try:
        return review_frames(frames, choice)
    except ValueError as exc:  # a PDO frame shorter than its mapping: a log not of this layout
        if isinstance(exc, LogReviewError):
            raise
        raise LogReviewError(
            f"{log}: not a log of this layout ({choice.pdos.source}): {exc}"
        ) from None
