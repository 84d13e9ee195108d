"""[timing]: how the path is timed. Methods are the planner's (planner/timing_methods.py); the
scenario names one and gives its limits."""

from __future__ import annotations

from dataclasses import dataclass

from scenarios.fields import Where, spec

TIMING_METHODS = (
    "quintic",
    "paper_piecewise",
    "paper_piecewise_corrected",
    "min_time",
    "min_time_path",
)


@dataclass(frozen=True, kw_only=True)
class Timing:
    method: str = spec(
        "paper_piecewise",
        choices=TIMING_METHODS,
        doc="quintic: s = 10t^3-15t^4+6t^5 per segment; paper_piecewise: eqs. 33-37 as printed; "
        "paper_piecewise_corrected: without the corner overshoot; min_time: ours, per "
        "segment; min_time_path: ours along the whole curved path",
    )
    segment_peak_acceleration: tuple[float, ...] = spec(
        unit="m/s^2",
        lo=0.0,
        lo_open=True,
        hi=50.0,
        length=(1, 64),
        doc="peak path acceleration of each segment (the paper's stage accelerations)",
    )
    start_delay: float = spec(0.0, unit="s", lo=0.0, hi=60.0, doc="rest before the motion starts")
    phi_max: float = spec(
        0.08, unit="rad", lo=0.0, lo_open=True, hi=1.0, doc="min_time: slosh limit while moving"
    )
    phi_res: float = spec(
        0.08, unit="rad", lo=0.0, lo_open=True, hi=1.0, doc="min_time: residual slosh limit"
    )
    a_max: float = spec(
        1.39, unit="m/s^2", lo=0.0, lo_open=True, hi=50.0, doc="min_time: acceleration limit"
    )
    j_max: float = spec(
        52.3, unit="m/s^3", lo=0.0, lo_open=True, hi=5000.0, doc="min_time: jerk limit"
    )
    slosh_params: str = spec(
        "paper",
        choices=("paper", "container"),
        doc="planner pendulum: the paper's l_f = 0.04 m and eq. 21, or the container's mode",
    )

    def check(self, where: Where) -> None:
        return None
