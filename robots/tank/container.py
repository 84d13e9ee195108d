"""The sensorised water container the verification arm carries (paper sec. 5.3, Figs. 14-15, formula
38).

The paper does not print the container's size. The defaults are chosen so that the container's first
sloshing mode matches the paper's pendulum model: sec. 5.1 gives l_f = 0.04 m, so w_n = sqrt(9.81 /
0.04) = 15.66 rad/s (2.492 Hz). For a liquid of depth h in an upright circular cylinder of radius R,
potential-flow theory gives the first antisymmetric mode w^2 = g (xi/R) tanh(xi h/R), xi = 1.8412
the first zero of J1' (Ibrahim 2005, "Liquid Sloshing Dynamics", ch. 2; Abramson 1966, NASA SP-106,
ch. 2). R = 0.073 m, h = 0.100 m give 15.63 rad/s (2.487 Hz), 0.2 % below the paper's pendulum, so
sloshing measured on the bench is comparable with the paper's model. The equivalent pendulum length
g/w^2 = R / (xi tanh(xi h/R)) = 0.0402 m does not depend on g.

Frames (all right-handed, SI):
- ``container``: centre of the inner bottom surface, z along the container axis, pointing out of the
  opening. The container's base is bolted to the tool flange: the container frame is the flange
  frame translated by the bottom wall thickness along flange z.
- ``level_sensor_1`` / ``level_sensor_2``: on the inner bottom at x = -Bp/2 / +Bp/2 of the container
  frame, axes parallel to it. They are bottom-mounted pressure-type level sensors: the level they
  report is the liquid height above them, dp_1 and dp_2 of the paper's formula 38.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

#: First zero of J1'(x) (first antisymmetric mode of a liquid in an upright circular cylinder).
XI_11 = 1.8411837813406593

SENSOR_FRAMES = ("level_sensor_1", "level_sensor_2")


def _translation(x: float, y: float, z: float) -> np.ndarray:
    t = np.eye(4)
    t[:3, 3] = (x, y, z)
    return t


@dataclass(frozen=True)
class ContainerGeometry:
    """An open upright acrylic cylinder, partly filled with water, with two bottom level sensors.
    Units m, kg/m^3."""

    inner_radius: float = 0.073
    inner_height: float = 0.20
    wall_thickness: float = 0.003
    fill_depth: float = 0.100
    sensor_spacing: float = 0.12  # the paper's Bp, distance between the two level sensors
    wall_density: float = 1190.0  # cast acrylic (PMMA)
    liquid_density: float = (
        998.2  # water at 20 C, the paper's nu = 1.0067e-6 m^2/s is water at 20 C
    )

    def __post_init__(self) -> None:
        def need(field: str, ok: bool, allowed: str) -> None:
            value = getattr(self, field)
            if not (math.isfinite(value) and ok):
                raise ValueError(f"ContainerGeometry.{field} = {value!r}: must be {allowed}")

        need("inner_radius", self.inner_radius > 0, "> 0 m")
        need("inner_height", self.inner_height > 0, "> 0 m")
        need(
            "wall_thickness",
            0 < self.wall_thickness <= self.inner_radius,
            f"in (0, inner_radius = {self.inner_radius}] m",
        )
        # a brim-full container has no free surface left to slosh
        need(
            "fill_depth",
            0 < self.fill_depth < self.inner_height,
            f"in (0, inner_height = {self.inner_height}) m",
        )
        # both sensors must sit on the inner bottom: |x| = Bp/2 < R
        need(
            "sensor_spacing",
            0 < self.sensor_spacing < 2 * self.inner_radius,
            f"in (0, 2 * inner_radius = {2 * self.inner_radius}) m",
        )
        need("wall_density", self.wall_density > 0, "> 0 kg/m^3")
        need("liquid_density", self.liquid_density > 0, "> 0 kg/m^3")

    # --- sloshing ---------------------------------------------------------------------------------
    def first_mode_omega(self, g: float = 9.80665) -> float:
        """First antisymmetric sloshing mode (rad/s): w^2 = g (xi/R) tanh(xi h/R), potential
        flow, rigid tank."""
        k = XI_11 / self.inner_radius
        return math.sqrt(g * k * math.tanh(k * self.fill_depth))

    def equivalent_pendulum_length(self) -> float:
        """Length l (m) of the simple pendulum with the first mode's frequency, l = g/w^2
        (independent of g)."""
        k = XI_11 / self.inner_radius
        return 1.0 / (k * math.tanh(k * self.fill_depth))

    # --- masses -----------------------------------------------------------------------------------
    @property
    def outer_radius(self) -> float:
        return self.inner_radius + self.wall_thickness

    @property
    def water_mass(self) -> float:
        """Mass of the liquid at rest (kg)."""
        return self.liquid_density * math.pi * self.inner_radius**2 * self.fill_depth

    @property
    def bottom_mass(self) -> float:
        """Bottom disc, outer radius, one wall thickness thick (kg)."""
        return self.wall_density * math.pi * self.outer_radius**2 * self.wall_thickness

    @property
    def wall_mass(self) -> float:
        """Cylindrical wall standing on the bottom disc, inner_height tall (kg)."""
        return (
            self.wall_density
            * math.pi
            * (self.outer_radius**2 - self.inner_radius**2)
            * self.inner_height
        )

    @property
    def total_mass(self) -> float:
        """Empty container plus liquid: the payload the arm carries (kg)."""
        return self.water_mass + self.bottom_mass + self.wall_mass

    def mass_properties(self) -> tuple[float, np.ndarray, np.ndarray]:
        """Mass (kg), centre of mass (m) and inertia about it (kg m^2, 3x3) in the container frame.

        The water is counted as a rigid body at rest: that is what a URDF link can carry. Its
        sloshing part moves relative to the wall and is the liquid model's business, not the
        rigid-body plant's.
        """
        t, ro, ri = self.wall_thickness, self.outer_radius, self.inner_radius
        # (mass, centre z, inner radius, outer radius, height) of the bottom disc, the wall and the
        # water
        parts = (
            (self.bottom_mass, -t / 2, 0.0, ro, t),
            (self.wall_mass, self.inner_height / 2, ri, ro, self.inner_height),
            (self.water_mass, self.fill_depth / 2, 0.0, ri, self.fill_depth),
        )
        mass = sum(m for m, *_ in parts)
        z_com = sum(m * z for m, z, *_ in parts) / mass
        ixx = izz = 0.0
        for m, z, r_in, r_out, h in parts:
            izz += m * (r_in**2 + r_out**2) / 2
            ixx += m * (3 * (r_in**2 + r_out**2) + h**2) / 12 + m * (z - z_com) ** 2
        return mass, np.array([0.0, 0.0, z_com]), np.diag([ixx, ixx, izz])

    # --- frames -----------------------------------------------------------------------------------
    def flange_to_container(self) -> np.ndarray:
        """4x4 pose of the container frame in the flange frame: up the flange z axis by the
        bottom thickness."""
        return _translation(0.0, 0.0, self.wall_thickness)

    def sensor_x(self) -> tuple[float, float]:
        """x (m) of level_sensor_1 and level_sensor_2 in the container frame: -Bp/2 and +Bp/2."""
        return (-self.sensor_spacing / 2, self.sensor_spacing / 2)

    def container_to_sensor(self, index: int) -> np.ndarray:
        """4x4 pose of level sensor ``index`` (1 or 2) in the container frame."""
        if index not in (1, 2):
            raise ValueError(f"level sensor index {index!r}: must be 1 or 2")
        return _translation(self.sensor_x()[index - 1], 0.0, 0.0)


DEFAULT_CONTAINER = ContainerGeometry()
