"""Slosh angles in the ladle side by side: the paper's pendulum (l_f = 0.04 m) and the same
pendulum at the ladle-sized cylinder's first mode, both on the planned motion, against the
plant's surface tilt."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bench.rigs.upu.ladle_liquid import LadleLiquidRecord
from planner.slosh.excitation import Excitation
from planner.slosh.linear import simulate_linear
from planner.slosh.params import SloshParams, cylinder_omega, paper_params
from planner.trajectory import Trajectory
from scenarios import Scenario


def ladle_mode_params(radius: float, depth: float) -> SloshParams:
    """The paper's pendulum with its frequency replaced by the ladle-sized cylinder's first mode
    (the l_f check)."""
    p = paper_params()
    return SloshParams(
        omega_n=cylinder_omega(radius, depth, p.g),
        zeta=p.zeta,
        pivot_distance=p.pivot_distance,
        pivot_angle=p.pivot_angle,
        g=p.g,
    )


@dataclass(frozen=True)
class LadleSlosh:
    """Slosh angles to the world horizontal (rad): phi = surface angle to the ladle wall minus
    the ladle's tilt, so 0 at rest at any tilt. The pendulum's phi is its absolute angle (eq. 19,
    consistent signs)."""

    t: np.ndarray
    model: np.ndarray  # paper's pendulum, l_f = 0.04 m, on the PLANNED motion
    ladle_mode: np.ndarray  # the same pendulum at the ladle-sized cylinder's first mode
    true: np.ndarray  # plant: mean surface tilt (least-squares plane) minus the actual ladle tilt
    centre: np.ndarray  # plant: slope at the centre minus the tilt

    def series(self) -> dict[str, np.ndarray]:
        return {
            "model": self.model,
            "ladle_mode": self.ladle_mode,
            "true": self.true,
            "centre": self.centre,
        }

    def peaks(self, arrival: float) -> dict[str, dict[str, float]]:
        moving = self.t <= arrival
        return {
            n: {
                "peak": float(np.max(np.abs(v[moving]))) if moving.any() else 0.0,
                "residual": float(np.max(np.abs(v[~moving]))) if (~moving).any() else None,
            }
            for n, v in self.series().items()
        }


def ladle_slosh(sc: Scenario, traj: Trajectory, rec: LadleLiquidRecord) -> LadleSlosh:
    exc = Excitation.from_trajectory(traj)
    paper = simulate_linear(paper_params(), exc, variant="consistent")
    own = ladle_mode_params(sc.ladle.inner_radius_equivalent, sc.ladle.fill_depth)
    mode = simulate_linear(own, exc, variant="consistent")
    return LadleSlosh(
        t=rec.t,
        model=np.interp(rec.t, paper.t, paper.phi),
        ladle_mode=np.interp(rec.t, mode.t, mode.phi),
        true=np.arctan(rec.plane_slope) - rec.tilt,
        centre=np.arctan(rec.centre_slope) - rec.tilt,
    )
