"""[accept]: the pass/fail gates of a run, with units; `bench run` ends with a verdict on each
(bench/run/verdict.py).

A gate states what a run must hold. A limit left out is not judged; `no_fault` is judged unless set
false. The slosh limits are checked in the estimate `slosh_estimate` names (the one the scenario's
plan is meant to keep), so a limit and the number it is compared with are always of the same model.
"""

from __future__ import annotations

from dataclasses import dataclass

from scenarios.fields import Where, spec

#: the slosh estimates a gate can name: the plant's truth (mean surface tilt, least-squares plane),
#: the planner's pendulum on the planned motion (eq. 18 nonlinear, absolute angle, consistent signs;
#: eq. 19 linearised, the surface's angle to the wall), formula 38 as printed and the two-point
#: slope (the level sensors)
SLOSH_ESTIMATES = ("plant_truth", "pendulum_eq18", "pendulum_eq19", "formula38", "two_point")


@dataclass(frozen=True, kw_only=True)
class Accept:
    slosh_estimate: str = spec(
        "plant_truth",
        choices=SLOSH_ESTIMATES,
        doc="the estimate peak_slosh and residual_slosh are judged in",
    )
    peak_slosh: float | None = spec(
        None,
        unit="rad",
        lo=0.0,
        lo_open=True,
        hi=1.5,
        doc="largest |phi| while moving (t <= arrival)",
    )
    residual_slosh: float | None = spec(
        None, unit="rad", lo=0.0, lo_open=True, hi=1.5, doc="largest |phi| after arrival"
    )
    tracking_error: float | None = spec(
        None,
        unit="mm",
        lo=0.0,
        lo_open=True,
        hi=1000.0,
        doc="largest distance of the carried frame (container / ladle) from the plan",
    )
    following_error: float | None = spec(
        None,
        lo=0.0,
        lo_open=True,
        hi=1.0,
        doc="largest |demand - actual| of any axis, as a fraction of its window 0x6065",
    )
    spill_margin: float | None = spec(
        None,
        unit="mm",
        lo=-1000.0,
        hi=1000.0,
        doc="smallest freeboard (surface to rim along the wall) must stay >= this",
    )
    motion_time: float | None = spec(
        None,
        unit="s",
        lo=0.0,
        lo_open=True,
        hi=3600.0,
        doc="planned motion time (arrival - motion start) at most",
    )
    no_fault: bool = spec(True, doc="no drive or bus fault, no interrupted run")

    def check(self, where: Where) -> None:
        return None
