"""Geometry of the 4-UPU pouring mechanism (paper sec. 1.2), in SI, with every open choice named.

Frames (paper): fixed O-XYZ at the midpoint of AB, Y along AB, Z normal to the fixed platform;
moving o-xyz at the midpoint of ab, y along ab (always parallel to Y), z normal to the moving
platform. The paper's eq. 7 (F = N + ox - n cos(gamma), E = oz + n sin(gamma)) fixes the signs: C
lies on the *negative* X axis and c on the negative x axis, and the tilt is the right-handed
rotation R_y(gamma). See docs/upu_geometry.md.

Choices the paper leaves open (documented there, with why):
- K (DC) = 2M and g (dc) = 2m, CD parallel to AB and cd parallel to ab, the midpoints of CD and cd
  on the X / x axes. CD // AB is forced by S32 // S42; K and g enter no XZ quantity (E, F, G, H, the
  singular sets).
- U joints: S_i1 // S_i5 // Y, S_i2 // S_i4 (both normal to Y and to the leg), prismatic normal to
  S_i2; this is what makes each leg's constraint a pure couple, hence 3T1R mobility.
- Actuators: prismatic of legs 1, 2, 3 and the base revolute S41 of leg 4 (the paper's omega_4 row).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

MM = 1e-3  # metres per millimetre: the only place millimetres are converted
DEG = np.pi / 180.0  # radians per degree: the only place degrees are converted


class Range(NamedTuple):
    """A closed interval [lo, hi] of one coordinate, SI; a tuple, so `lo, hi = WORKSPACE.ox`
    works."""

    lo: float
    hi: float

    @property
    def mid(self) -> float:
        return 0.5 * (self.lo + self.hi)


@dataclass(frozen=True)
class Workspace:
    """Paper sec. 2 workspace; oy is printed "-50 <= oy <= -50" and read as +-50 mm (symmetric,
    as briefed)."""

    ox: Range
    oy: Range
    oz: Range
    gamma: Range

    def __getitem__(self, name: str) -> Range:
        return getattr(self, name)

    @property
    def fields(self) -> tuple[str, str, str, str]:
        return ("ox", "oy", "oz", "gamma")

    @property
    def centre(self) -> np.ndarray:
        """Pose [ox, oy, oz, gamma] at the middle of every range: the default Newton seed."""
        return np.array([self.ox.mid, self.oy.mid, self.oz.mid, self.gamma.mid])


WORKSPACE = Workspace(
    ox=Range(-150 * MM, -50 * MM),
    oy=Range(-50 * MM, 50 * MM),
    oz=Range(-825 * MM, -425 * MM),
    gamma=Range(-28 * DEG, 62 * DEG),
)


@dataclass(frozen=True)
class UpuGeometry:
    """Platform dimensions (paper: M = OB, N = OC, m = ob, f = oc; K = DC, g = dc are our
    choice)."""

    M: float = 374 * MM
    N: float = 680 * MM
    m: float = 330 * MM
    f: float = 365 * MM
    K: float = 2 * 374 * MM
    g: float = 2 * 330 * MM

    @property
    def base_points(self) -> np.ndarray:
        """A, B, C, D in O-XYZ, shape (4, 3); leg i runs from base_points[i] to
        platform_points[i]."""
        M, N, K = self.M, self.N, self.K
        return np.array([[0.0, -M, 0.0], [0.0, M, 0.0], [-N, K / 2, 0.0], [-N, -K / 2, 0.0]])

    @property
    def platform_points(self) -> np.ndarray:
        """a, b, c, d in o-xyz, shape (4, 3)."""
        m, f, g = self.m, self.f, self.g
        return np.array([[0.0, -m, 0.0], [0.0, m, 0.0], [-f, g / 2, 0.0], [-f, -g / 2, 0.0]])


GEOMETRY = UpuGeometry()

# Actuators, in the order of the paper's eq. 4: three prismatic rates and the rotation of leg 4
# about Y.
ACTUATORS = ("leg1_p", "leg2_p", "leg3_p", "leg4_r1")

# Leg strokes (U-centre to U-centre length, m) and the leg-4 base angle (rad); the paper gives none.
# Chosen as the workspace's own range (benchmarks/upu.py prints it: d1, d2 0.428..0.844, d3, d4
# 0.314..1.047, theta41 -1.350..-0.190 rad) widened by about 50 mm / 0.1 rad so every workspace pose
# is strictly inside.
STROKE = {
    "leg1_p": Range(0.38, 0.89),
    "leg2_p": Range(0.38, 0.89),
    "leg3_p": Range(0.27, 1.10),
    "leg4_p": Range(0.27, 1.10),
    "leg4_r1": Range(-1.45, -0.09),
}
