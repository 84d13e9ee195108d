"""[ladle]: how the 4-UPU times the planned path and what liquid rides in its ladle
(bench/rigs/upu/rig.py).

The path is timed rest to rest along its whole length: by the min-time planner
(planner/min_time/path.py, the legs' speed and acceleration limits through the IK included) or by
one monotone profile at a stated peak acceleration (planner/path/timing.py). The liquid plant is the
bench's upright-cylinder `MultiModeSlosh`, so the ladle's frustum (0.47 / 0.52 m across) is stood
for by a cylinder of the paper's mean width B1 = 0.486 m (radius 0.243 m) at the paper's fill d1.
"""

from __future__ import annotations

from dataclasses import dataclass

from scenarios.fields import Where, spec


@dataclass(frozen=True, kw_only=True)
class LadleMotion:
    timing: str = spec(
        "paper_piecewise_corrected",
        choices=("paper_piecewise_corrected", "quintic", "min_time"),
        doc="rest-to-rest unit profile of the arc length s(t) over the whole path at "
        "peak_path_acceleration, or min_time: the fastest motion meeting phi_max, phi_res, "
        "a_max, j_max and the legs' limits in the ladle's own pendulum",
    )
    peak_path_acceleration: float = spec(
        0.5,
        unit="m/s^2",
        lo=0.0,
        lo_open=True,
        hi=10.0,
        doc="peak |s''| of the path timing (sets the duration; not min_time)",
    )
    phi_max: float = spec(
        0.08,
        unit="rad",
        lo=0.0,
        lo_open=True,
        hi=1.0,
        doc="min_time: slosh limit while moving (the paper's 0.08 rad)",
    )
    phi_res: float = spec(
        0.08, unit="rad", lo=0.0, lo_open=True, hi=1.0, doc="min_time: residual slosh limit"
    )
    a_max: float = spec(
        10.0,
        unit="m/s^2",
        lo=0.0,
        lo_open=True,
        hi=50.0,
        doc="min_time: the tilt centre's acceleration ceiling (a bench choice: the paper gives "
        "none; the legs' limits and the slosh bind first)",
    )
    j_max: float = spec(
        52.3,
        unit="m/s^3",
        lo=0.0,
        lo_open=True,
        hi=5000.0,
        doc="min_time: path jerk limit (the paper's own plan's peak on the water-tank path)",
    )
    start_delay: float = spec(0.5, unit="s", lo=0.0, hi=60.0, doc="at rest before the motion")
    tilt_degree: int = spec(
        5, lo=0, hi=9, doc="degree of the tilt polynomial gamma(s) (paper sec. 5.2.2)"
    )
    inner_radius_equivalent: float = spec(
        0.243, unit="m", lo=0.01, hi=1.0, doc="radius of the equivalent upright cylinder (B1 / 2)"
    )
    fill_depth: float = spec(
        0.37, unit="m", lo=0.01, hi=1.0, doc="still depth of the melt (paper's d1)"
    )
    n_modes: int = spec(3, lo=1, hi=50, doc="antisymmetric modes of the liquid plant per direction")
    kinematic_viscosity: float = spec(
        1.0067e-6,
        unit="m^2/s",
        lo=1e-8,
        hi=1e-2,
        doc="nu of the liquid (the paper's value, water at 20 C)",
    )
    density: float = spec(
        7000.0, unit="kg/m^3", lo=1.0, hi=20000.0, doc="liquid density (molten cast iron)"
    )

    def check(self, where: Where) -> None:
        return None
