"""The seam between the bench's physics loop and a liquid plant: what a plant is given and what it
answers.

Input convention (container frame = the URDF `container` link: origin at the centre of the inner
bottom, z up the container axis), all SI:
- `specific_force` f = a_O - g_vec, the container origin's acceleration minus gravity, in container
  axes: what an accelerometer at the origin would read. At rest upright f = (0, 0, +9.80665). Its z
  component is the effective gravity g_eff (vertical acceleration of a climbing path raises it); its
  x, y components hold both lateral acceleration and the tilt of the container relative to gravity,
  so the plant needs no orientation.
- `omega`, `alpha`: the container's angular velocity and angular acceleration (rad/s, rad/s^2),
  container axes. alpha_x, alpha_y drive the pitching term; omega_z (spin about the axis) turns the
  frame under the liquid.
Output: heights above the still level at container-frame points, the free surface's slope at the
centre (the true slope formula 38 tries to measure), the gauge pressure on the inner bottom, and a
state for recording.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike

G0 = 9.80665  # standard gravity (m/s^2)


@dataclass(frozen=True)
class LiquidState:
    """A snapshot for the recorder. `modes` is model-specific: for `MultiModeSlosh` shape (2, 2,
    n) = (amplitude m | rate m/s) x (cos family | sin family) x mode, in the yaw-free frame."""

    time: float
    g_eff: float
    slope_x: float
    slope_y: float
    energy: float
    yaw: float
    modes: np.ndarray

    def as_dict(self) -> dict[str, float | np.ndarray]:
        return {
            "time": self.time,
            "g_eff": self.g_eff,
            "slope_x": self.slope_x,
            "slope_y": self.slope_y,
            "energy": self.energy,
            "yaw": self.yaw,
            "modes": self.modes,
        }


@runtime_checkable
class LiquidModel(Protocol):
    """A liquid plant stepped by the bench at its physics rate with the container's actual
    motion."""

    def reset(self) -> None:
        """Still liquid, upright container at rest, time 0."""

    def step(
        self, dt: float, specific_force: ArrayLike, omega: ArrayLike, alpha: ArrayLike
    ) -> None:
        """Advance by dt (s) with the inputs held constant over the step (zero-order hold); see
        module doc."""

    def elevation(self, points_xy: ArrayLike) -> np.ndarray:
        """Free-surface height above the still level (m) at container-frame points, shape (...,
        2) -> (...)."""

    def surface_slope(self) -> tuple[float, float]:
        """(d eta/dx, d eta/dy) of the free surface at the centre, container axes
        (dimensionless)."""

    def bottom_pressure(self, points_xy: ArrayLike) -> np.ndarray:
        """Gauge pressure (Pa) on the inner bottom at container-frame points, shape (..., 2) ->
        (...)."""

    @property
    def state(self) -> LiquidState:
        """A copy of the current state."""


def container_inputs(
    accel_world: ArrayLike,
    rot_world_from_container: ArrayLike,
    omega_world: ArrayLike,
    alpha_world: ArrayLike,
    g: float = G0,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """World-frame kinematics of the container origin (from the physics engine, z up) -> the plant's
    inputs.

    `accel_world` must be the acceleration of the container frame's origin (inner bottom centre),
    not of the link's centre of mass: a_O = a_P + alpha x (O - P) + omega x (omega x (O - P)).
    """
    rot = np.asarray(rot_world_from_container, dtype=float)
    if rot.shape != (3, 3):
        raise ValueError(f"rot_world_from_container has shape {rot.shape}: must be (3, 3)")
    rows = np.array(
        [accel_world, omega_world, alpha_world], dtype=float
    )  # one product for the three: the
    rows[0, 2] += g  # bench calls this every cycle
    f, w, a = rows @ rot  # row v @ rot = rot.T @ v
    return f, w, a
