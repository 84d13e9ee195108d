"""Limits at the edge, for the day a stream goes to real drives: where the axes are when they
enable, a hold before any motion, and a cap on how far a first run may move.

- Start position: every run's enabled axes must stand within a tolerance of the stream's start pose
  (default each axis's following-error window 0x6065: a larger offset is a step the drive itself
  would fault on, or a robot that is not where the plan believes). Checked at enable and on every
  cycle of the hold.
- Hold (`--hold S`, default 1 s with `--hardware`): after enable, the actual position is commanded
  for S, so a brake that does not release, an axis that sags or a drive that faults on enable shows
  before the motion.
- Max travel (`--max-travel`, parsed by `bench.run.options.max_travel_caps`): the planned stream may
  move no axis further than its cap from the start pose.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from drivers.base import AxisLimits, DriverError
from drivers.trajectory_check import TrajectoryLimitError

#: `--hold` default with `--hardware`: long enough to see a brake release and a sag (hundreds of
#: cycles)
HARDWARE_HOLD_S = 1.0


class StartCheckError(DriverError):
    """The axes are not where the stream starts (at enable or during the hold), or a fault came
    in the hold."""


@dataclass(frozen=True)
class StartCheck:
    hold_s: float = 0.0  # s of holding the enabled position before the first setpoint
    tolerance: tuple[float, ...] | None = (
        None  # per axis, axis units; None: each axis's following-error window
    )

    def __post_init__(self) -> None:
        if not (np.isfinite(self.hold_s) and 0.0 <= self.hold_s <= 60.0):
            raise ValueError(f"hold = {self.hold_s} s: must be in [0, 60] s")

    def tolerances(self, axes: Sequence[AxisLimits]) -> np.ndarray:
        if self.tolerance is None:
            return np.array([a.following_error_window for a in axes])
        if len(self.tolerance) != len(axes):
            raise ValueError(
                f"start tolerance has {len(self.tolerance)} values: the robot has {len(axes)} axes"
            )
        return np.asarray(self.tolerance, dtype=float)

    def hold_cycles(self, cycle_time: float) -> int:
        return int(round(self.hold_s / cycle_time))


def check_start(
    axes: Sequence[AxisLimits],
    start: np.ndarray,
    actual: np.ndarray,
    tolerance: np.ndarray,
    when: str,
) -> None:
    """StartCheckError naming the first axis whose actual position is off the start pose by more
    than its tolerance."""
    off = np.abs(np.asarray(actual, dtype=float) - np.asarray(start, dtype=float))
    bad = np.flatnonzero(~(off <= tolerance))
    if bad.size:
        j = int(bad[0])
        ax = axes[j]
        raise StartCheckError(
            f"axis {ax.name}: {when} the actual position {actual[j]:.6g} {ax.unit} is "
            f"{off[j]:.3g} {ax.unit} from the stream's start {start[j]:.6g} {ax.unit} "
            f"(tolerance {tolerance[j]:.3g} {ax.unit}); nothing moved"
        )


def check_travel(
    t: np.ndarray, q: np.ndarray, axes: Sequence[AxisLimits], caps: np.ndarray
) -> None:
    """TrajectoryLimitError naming the first axis the planned stream moves further than its cap
    from q[0]."""
    travel = np.abs(np.asarray(q) - np.asarray(q)[0])
    for j, ax in enumerate(axes):
        over = travel[:, j] > caps[j]
        if np.any(over):
            k = int(np.argmax(over))
            raise TrajectoryLimitError(
                f"axis {ax.name}: the plan moves {travel[:, j].max():.4g} {ax.unit} from "
                f"its start (first beyond the cap at t = {t[k]:.3f} s), more than "
                f"--max-travel {caps[j]:.4g} {ax.unit}"
            )
