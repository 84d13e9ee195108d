"""One actuated axis as every stage sees it: its SI unit, position range, rate limits and following
window.

Defined in `robots/` because the limits are the robot's (a joint's datasheet, a leg's stroke); the
drivers check setpoints against them and configure the drives from them (CiA 402 0x607D, 0x607F,
0x6085, 0x6065).
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class AxisLimits:
    name: str
    unit: str  # "rad" or "m"
    lower: float
    upper: float
    max_velocity: float  # unit/s
    max_acceleration: float  # unit/s^2
    following_error_window: float  # unit: CiA 402 0x6065; beyond it the drive faults

    def __post_init__(self) -> None:
        if self.unit not in ("rad", "m"):
            raise ValueError(f"axis {self.name}: unit = {self.unit!r}: must be 'rad' or 'm'")
        if not self.lower < self.upper:
            raise ValueError(
                f"axis {self.name}: lower = {self.lower} must be < upper = {self.upper}"
            )
        for field in ("max_velocity", "max_acceleration", "following_error_window"):
            v = getattr(self, field)
            if not (math.isfinite(v) and v > 0):
                raise ValueError(f"axis {self.name}: {field} = {v}: must be finite and > 0")
