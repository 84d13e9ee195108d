"""The quintic rest-to-rest profile s = L (10 u^3 - 15 u^4 + 6 u^5): zero velocity and
acceleration at both ends. Its peak acceleration is (10/sqrt(3)) L / T^2, so a peak acceleration
fixes the duration."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

PEAK_ACC_COEFF = 10.0 / math.sqrt(
    3.0
)  # max |s''| of the unit quintic on [0, 1], at u = 1/2 -+ sqrt(3)/6


@dataclass(frozen=True)
class QuinticRestToRest:
    length: float  # m
    duration: float  # s

    @classmethod
    def from_peak_acceleration(cls, length: float, peak_acceleration: float) -> QuinticRestToRest:
        if length <= 0 or peak_acceleration <= 0:
            raise ValueError(
                f"length = {length} m and peak_acceleration = {peak_acceleration} m/s^2: "
                "must both be > 0"
            )
        return cls(length, math.sqrt(PEAK_ACC_COEFF * length / peak_acceleration))

    def evaluate(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        T, L = self.duration, self.length
        u = np.clip(np.asarray(t, dtype=float) / T, 0.0, 1.0)
        s = L * u**3 * (10.0 - 15.0 * u + 6.0 * u**2)
        v = L / T * 30.0 * u**2 * (1.0 - u) ** 2
        a = L / T**2 * 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u)
        return s, v, a
