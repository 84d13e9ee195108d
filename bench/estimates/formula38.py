"""The paper's formula 38 (sec. 5.3) for the slosh angle from two level sensors, and consistent
alternatives.

Printed: phi = arctan((dp2 - dp1) / (Bp / 2)), Bp "the distance between the liquid level sensors".
With the sensors Bp apart (at x = -Bp/2 and +Bp/2), a plane surface of slope s gives dp2 - dp1 = s
Bp, so the printed formula reads tan(phi) = 2 s: twice the slope. The consistent two-point estimate
is arctan((dp2 - dp1) / Bp). A sloshing surface is not a plane: mode 1 is eta = A J1(k r)
cos(theta), whose centre slope is A k / 2 while the two-point slope at r = b is A J1(k b) / b, a
ratio 2 J1(k b) / (k b) (0.740 for b = 0.06 m, R = 0.073 m). `phi_mode1_corrected` divides that out;
it is right only while mode 1 dominates (for a quasi-static tilt the plain two-point value is the
right one). Sign: phi > 0 when the surface is higher at sensor 2 (+x), i.e. phi = arctan(d eta/dx).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

XI_11 = 1.8411837813406593  # first zero of J1'


def _spacing(bp: float) -> float:
    if not (math.isfinite(bp) and bp > 0):
        raise ValueError(f"Bp = {bp!r}: must be > 0 m (distance between the two level sensors)")
    return float(bp)


def phi_formula38(dp1: ArrayLike, dp2: ArrayLike, bp: float) -> np.ndarray:
    """Formula 38 exactly as printed: arctan((dp2 - dp1) / (Bp / 2)) (rad)."""
    return np.arctan((np.asarray(dp2, float) - np.asarray(dp1, float)) / (_spacing(bp) / 2.0))


def phi_two_point(dp1: ArrayLike, dp2: ArrayLike, bp: float) -> np.ndarray:
    """Slope angle of the line through the two readings, sensors Bp apart: arctan((dp2 - dp1) /
    Bp) (rad)."""
    return np.arctan((np.asarray(dp2, float) - np.asarray(dp1, float)) / _spacing(bp))


def mode1_shape_factor(r: float, radius: float) -> float:
    """Two-point slope over centre slope for mode 1 with sensors at +-r: 2 J1(xi r/R) / (xi r/R)."""
    if not (math.isfinite(radius) and radius > 0):
        raise ValueError(f"radius = {radius!r}: must be > 0 m")
    if not (math.isfinite(r) and 0 < r <= radius):
        raise ValueError(
            f"r = {r!r}: must be in (0, radius = {radius}] m (sensors on the inner bottom)"
        )
    x = XI_11 * r / radius
    from scipy.special import j1  # 0.26 s to import: only the mode-1 correction needs it

    return float(2.0 * j1(x) / x)


def phi_mode1_corrected(dp1: ArrayLike, dp2: ArrayLike, bp: float, radius: float) -> np.ndarray:
    """Centre-slope angle of a pure mode-1 surface from two readings Bp apart (rad)."""
    s = (np.asarray(dp2, float) - np.asarray(dp1, float)) / _spacing(bp)
    return np.arctan(s / mode1_shape_factor(bp / 2.0, radius))
