"""The summary.json keys that other parts of the bench read: the verdict (`bench.run.verdict`),
`bench report` (`bench.review.report_table`) and campaigns (through the verdict's gate rows). One
typed definition, written by every rig's `RunOutputs` and by `bench.run.outputs`; a key a reader
needs is declared here, and read through the accessors below where its meaning depends on the run
(local plant or remote drives).

A rig may write more keys (its own figures); nothing else may depend on those.
"""

from __future__ import annotations

from typing import Any, TypedDict


class SloshFigure(TypedDict):
    peak: float  # rad: largest |phi| while moving
    residual: float | None  # rad: largest |phi| after arrival (None: the run ended first)


class BusSlosh(TypedDict, total=False):
    """Slosh estimates from the levels a master decoded off the bus (no plant in the process
    needed)."""

    formula38_peak: float
    formula38_residual: float
    two_point_peak: float
    two_point_residual: float


class CarriedRecord(TypedDict):
    file: str  # a CSV in the run folder with a t_s column, one row per control cycle
    columns: list[str]  # its columns of the carried frame's x, y, z (m, in the root frame)


class Review(TypedDict):
    root_frame: str  # the robot's URDF root link
    carried_frame: str  # the URDF link of the carried frame (container, ladle)
    planned_start_position_m: list[float]  # the start pose's, which the recording shows at t = 0
    planned_end_position_m: list[float]
    carried_record: CarriedRecord | None  # the run's own per-cycle record (None: a log review)
    views: list[str]  # the recording's panel names, in the viewer's order


class Spill(TypedDict, total=False):
    min_margin_m: float | None  # lowest freeboard along the wall in the plant, on the actual motion
    planned_min_margin_m: float | None  # the same in the plant's model on the plan
    planned_time_s: float | None
    model: str


class RigFigures(TypedDict, total=False):
    """What every rig's outputs write (local runs: the plant is in this process)."""

    motion_start_s: float
    arrival_s: float
    motion_time_s: float
    timing_method: str
    min_time_plan: dict | None  # a whole-path min-time plan's own figures (None: timed otherwise)
    peak_container_error_m: (
        float  # m: the carried frame's peak distance from the plan, in the plant
    )
    final_container_error_m: float  # m: the same at the last cycle
    slosh_rad: dict[str, SloshFigure]  # per estimate (model, formula38, true, ...)
    slosh_labels: dict[str, str]  # per estimate: its model and equation, for people
    slosh_from_bus_rad: BusSlosh | None
    review: Review


class MasterFigures(TypedDict, total=False):
    """What a remote run writes (the master alone: only what crossed the bus)."""

    arrival_s: float
    peak_carried_frame_error_m: (
        float  # m: the carried frame by FK of the bus's actual positions, from the plan
    )
    final_carried_frame_error_m: float
    slosh_rad: dict[str, SloshFigure]
    slosh_labels: dict[str, str]
    slosh_from_bus_rad: BusSlosh | None
    review: Review


class Summary(RigFigures, MasterFigures, total=False):
    """summary.json as a whole: the keys every run has (`bench.run.outputs`) and the rig's or
    master's."""

    scenario: str
    robot: str
    driver: str
    overrides: list[str]
    options: dict[str, Any]
    axes: list[str]
    duration_s: float
    cycles: int
    faults: list[str]
    interrupted_by: str | None
    real_time_factor: float | None
    spill: Spill
    verdict: dict[str, Any]  # {"passed": bool, "gates": [GateRow.as_dict(), ...]}


def carried_frame_error(summary: Summary) -> float | None:
    """The carried frame's peak tracking error: the plant's (local run), else the bus's FK
    (remote run)."""
    local = summary.get("peak_container_error_m")
    return local if local is not None else summary.get("peak_carried_frame_error_m")


def carried_frame_name(summary: Summary) -> str:
    return summary.get("review", {}).get("carried_frame", "carried frame")


def slosh_figure(summary: Summary, name: str) -> SloshFigure | None:
    return (summary.get("slosh_rad") or {}).get(name)


def bus_slosh(summary: Summary) -> BusSlosh | None:
    return summary.get("slosh_from_bus_rad") or None


def spill_margins(summary: Summary) -> tuple[float | None, float | None]:
    """(measured in the plant, on the plan in the plant's model)."""
    spill = summary.get("spill") or {}
    return spill.get("min_margin_m"), spill.get("planned_min_margin_m")
