"""Baseline: Ruckig's jerk-limited time-optimal rest-to-rest motion per segment (it knows nothing of
slosh).

Ruckig returns the seven constant-jerk phases of the time-optimal profile; we keep them exactly as a
`PiecewiseJerkProfile`. Its duration is a lower bound for any rest-to-rest motion under the same v,
a, j limits.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from ruckig import InputParameter, Result, Ruckig, Trajectory

from planner.profiles.jerk import PiecewiseJerkProfile


def ruckig_profile(
    length: float, a_max: float, j_max: float, v_max: float = 10.0
) -> PiecewiseJerkProfile:
    """Time-optimal rest-to-rest motion over `length` with |v| <= v_max, |a| <= a_max, |j| <=
    j_max."""
    for name, val, hi in (
        ("length", length, 100.0),
        ("a_max", a_max, 1e3),
        ("j_max", j_max, 1e5),
        ("v_max", v_max, 1e3),
    ):
        if not (0.0 < val <= hi):
            raise ValueError(f"{name} = {val}: must be in (0, {hi:g}]")
    inp = InputParameter(1)
    inp.current_position, inp.target_position = [0.0], [float(length)]
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = (
        [float(v_max)],
        [float(a_max)],
        [float(j_max)],
    )
    traj = Trajectory(1)
    res = Ruckig(1).calculate(inp, traj)
    if res not in (Result.Working, Result.Finished):
        raise RuntimeError(f"ruckig failed: {res}")
    prof = traj.profiles[0][0]
    return PiecewiseJerkProfile(
        np.asarray(prof.t, dtype=float), np.asarray(prof.j, dtype=float), float(length)
    )


def ruckig_factory(j_per_a: float, v_max: float = 10.0):
    """make(length, a) for the search method: jerk limit scales with a (j = j_per_a a) so the
    shape is kept."""
    if not j_per_a > 0.0:
        raise ValueError(f"j_per_a = {j_per_a} 1/s: must be > 0")

    def make(length: float, a: float) -> PiecewiseJerkProfile:
        return ruckig_profile(length, a, j_per_a * a, v_max)

    return make


def ruckig_limits_factory(a_cap: float, j_cap: float, v_max: float = 10.0):
    """make(length, a) with the jerk held at min(j_cap, ...): a searched below the robot's a_cap,
    j fixed."""

    def make(length: float, a: float) -> PiecewiseJerkProfile:
        return ruckig_profile(length, min(a, a_cap), j_cap, v_max)

    return make


def ruckig_path(
    lengths: Sequence[float], a_max: float | Sequence[float], j_max: float, v_max: float = 10.0
) -> list[PiecewiseJerkProfile]:
    """One Ruckig move per segment, stopping at each corner (a sharp corner at speed needs
    unbounded acceleration)."""
    a = np.broadcast_to(np.asarray(a_max, dtype=float), (len(lengths),))
    return [
        ruckig_profile(float(length), float(ai), j_max, v_max)
        for length, ai in zip(lengths, a, strict=True)
    ]
