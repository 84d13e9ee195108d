"""The ladle on the moving platform (paper sec. 5.2.1 and Fig. 11), placed by its tilt centre o_r.

Cavity: a frustum 0.47 m across at the bottom, 0.52 m at the top, 0.54 m high, filled 0.37 m deep.
Fig. 11 gives D_f = |o_r o_g| = 0.085 m and theta_g = -1.919 rad, the angle of o_r -> o_g to the
horizontal. Our choices (docs/upu_geometry.md): o_r is the platform origin o (the paper's distance
observer uses (ox, oz) as the ladle centre); theta_g is measured in the platform x-z plane with the
ladle upright (gamma = 0, z up); so the melt's centre of mass sits D_f (cos theta_g, 0, sin theta_g)
from o, and the cavity axis passes through it. Melt density 7000 kg/m^3 (molten cast iron), shell
150 kg (a bench choice, not in the paper).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Ladle:
    top_diameter: float = 0.52
    bottom_diameter: float = 0.47
    height: float = 0.54
    fill_depth: float = 0.37
    D_f: float = 0.085
    theta_g: float = -1.919
    wall: float = 0.04  # shell thickness (visual and shell inertia only)
    melt_density: float = 7000.0
    shell_mass: float = 150.0

    def radius_at(self, h: np.ndarray | float) -> np.ndarray:
        """Cavity radius at height h above the cavity bottom (m)."""
        rb, rt = self.bottom_diameter / 2, self.top_diameter / 2
        return rb + (rt - rb) * np.asarray(h, dtype=float) / self.height

    def _moments(self, depth: float) -> tuple[float, float]:
        """Volume and first moment (about the bottom) of the melt filled to `depth`, by exact
        quadrature."""
        rb = self.bottom_diameter / 2
        k = (self.top_diameter - self.bottom_diameter) / (2 * self.height)
        h = depth
        vol = np.pi * (rb**2 * h + rb * k * h**2 + k**2 * h**3 / 3)
        mom = np.pi * (rb**2 * h**2 / 2 + 2 * rb * k * h**3 / 3 + k**2 * h**4 / 4)
        return float(vol), float(mom)

    @property
    def melt_volume(self) -> float:
        return self._moments(self.fill_depth)[0]

    @property
    def melt_mass(self) -> float:
        return self.melt_density * self.melt_volume

    @property
    def melt_centroid_height(self) -> float:
        """Height of the melt's centre of mass above the cavity bottom (m)."""
        vol, mom = self._moments(self.fill_depth)
        return mom / vol

    @property
    def o_g(self) -> np.ndarray:
        """Melt centre of mass in the platform frame (m): D_f from o_r = o at angle theta_g."""
        return np.array([self.D_f * np.cos(self.theta_g), 0.0, self.D_f * np.sin(self.theta_g)])

    @property
    def cavity_bottom(self) -> np.ndarray:
        """Centre of the cavity bottom in the platform frame (m)."""
        return self.o_g - np.array([0.0, 0.0, self.melt_centroid_height])

    @property
    def mean_radius(self) -> float:
        return (self.top_diameter + self.bottom_diameter) / 4


LADLE = Ladle()
