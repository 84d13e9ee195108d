"""Every slosh angle of a run side by side: the planner's pendulum, formula 38 as printed, the
consistent two-point estimate, and the plant's true surface slope (the paper's Fig. 16 compares
the first two)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bench.estimates.formula38 import phi_formula38, phi_two_point
from bench.plant.liquid_rig import LiquidRecord
from planner.slosh.excitation import Excitation
from planner.slosh.linear import simulate_linear
from planner.timing_methods import slosh_params
from planner.trajectory import Trajectory


@dataclass(frozen=True)
class SloshEstimates:
    t: np.ndarray  # (K,) s, the sensor samples
    model: np.ndarray  # planner's pendulum (eq. 19, consistent signs) on the PLANNED motion
    formula38: np.ndarray  # arctan((dp2 - dp1) / (Bp / 2)), as printed
    two_point: np.ndarray  # arctan((dp2 - dp1) / Bp), consistent with sensors Bp apart
    true: np.ndarray  # arctan of the plant's mean surface tilt (least-squares plane) along x
    centre: (
        np.ndarray
    )  # arctan of the plant's surface slope at the centre (higher modes weigh more)

    def series(self) -> dict[str, np.ndarray]:
        return {
            "model": self.model,
            "formula38": self.formula38,
            "two_point": self.two_point,
            "true": self.true,
            "centre": self.centre,
        }

    def peaks(self, arrival: float) -> dict[str, dict[str, float]]:
        """Peak |phi| while moving (t <= arrival) and after it (residual), per estimate."""
        moving = self.t <= arrival
        out = {}
        for name, v in self.series().items():
            out[name] = {
                "peak": float(np.max(np.abs(v[moving]))) if moving.any() else 0.0,
                "residual": float(np.max(np.abs(v[~moving]))) if (~moving).any() else None,
            }
        return out


def estimate(sc, traj: Trajectory, rec: LiquidRecord) -> SloshEstimates:
    bp = sc.container.sensor_spacing
    resp = simulate_linear(slosh_params(sc), Excitation.from_trajectory(traj), variant="consistent")
    model = np.interp(rec.t, resp.t, resp.surface)
    dp1, dp2 = rec.levels[:, 0], rec.levels[:, 1]
    return SloshEstimates(
        t=rec.t,
        model=model,
        formula38=phi_formula38(dp1, dp2, bp),
        two_point=phi_two_point(dp1, dp2, bp),
        true=np.arctan(rec.plane_slope),
        centre=np.arctan(rec.slope[:, 0]),
    )


def slosh_labels(sc) -> dict[str, str]:
    """What each slosh series of the summary is: its model, equation and source (bench report's
    row names)."""
    from planner.timing_methods import slosh_params

    p = slosh_params(sc)
    which = "the container's first mode" if sc.timing.slosh_params == "container" else "the paper's"
    return {
        "model": "pendulum eq. 19 (linearised, angle to the wall), planned motion, l_f = "
        f"{p.length * 1e3:.1f} mm ({which})",
        "formula38": "formula 38 as printed (level sensors)",
        "two_point": "two-point slope (level sensors)",
        "true": "plant truth: mean surface tilt (least-squares plane)",
        "centre": "plant: surface slope at the centre",
    }
