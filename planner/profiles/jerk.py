"""A rest-to-rest segment profile made of constant-jerk phases (Ruckig's and the min-time planner's
output).

Exact: position, velocity and acceleration are the cubic, quadratic and linear integrals of the
phase jerks.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class PiecewiseJerkProfile:
    phase_durations: np.ndarray  # (K,) s, >= 0
    jerks: np.ndarray  # (K,) m/s^3
    length: float = field(default=float("nan"))  # m; nan: whatever the jerks integrate to

    def __post_init__(self) -> None:
        d = np.asarray(self.phase_durations, dtype=float)
        j = np.asarray(self.jerks, dtype=float)
        if d.ndim != 1 or d.shape != j.shape or d.size == 0:
            raise ValueError(
                f"phase_durations {d.shape} and jerks {j.shape}: must be equal non-empty 1-D"
            )
        if np.any(d < 0.0) or not d.sum() > 0.0:
            raise ValueError("phase_durations: must be >= 0 with a positive sum")
        object.__setattr__(self, "phase_durations", d)
        object.__setattr__(self, "jerks", j)
        knots = np.concatenate([[0.0], np.cumsum(d)])
        a = np.concatenate([[0.0], np.cumsum(j * d)])
        v = np.concatenate([[0.0], np.cumsum(a[:-1] * d + j * d**2 / 2)])
        s = np.concatenate([[0.0], np.cumsum(v[:-1] * d + a[:-1] * d**2 / 2 + j * d**3 / 6)])
        object.__setattr__(self, "_knots", knots)
        object.__setattr__(self, "_state", (s, v, a))
        if np.isnan(self.length):
            object.__setattr__(self, "length", float(s[-1]))

    @property
    def duration(self) -> float:
        return float(self._knots[-1])

    @property
    def end_state(self) -> tuple[float, float, float]:
        s, v, a = self._state
        return float(s[-1]), float(v[-1]), float(a[-1])

    def _local(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        tc = np.clip(np.asarray(t, dtype=float), 0.0, self.duration)
        k = np.clip(np.searchsorted(self._knots, tc, side="right") - 1, 0, self.jerks.size - 1)
        return k, tc - self._knots[k]

    def evaluate(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        k, x = self._local(t)
        s0, v0, a0 = (arr[k] for arr in self._state)
        j = self.jerks[k]
        return (s0 + v0 * x + a0 * x**2 / 2 + j * x**3 / 6, v0 + a0 * x + j * x**2 / 2, a0 + j * x)

    def jerk(self, t: np.ndarray) -> np.ndarray:
        k, _ = self._local(t)
        return self.jerks[k]

    @property
    def peak_acceleration(self) -> float:
        return float(
            np.max(np.abs(self._state[2]))
        )  # a is piecewise linear: its extremes are at knots

    @property
    def peak_jerk(self) -> float:
        return float(np.max(np.abs(self.jerks[self.phase_durations > 0])))
