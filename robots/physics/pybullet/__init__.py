"""PyBullet behind the physics seam (`robots.physics.engine`): the only folder that imports
pybullet."""

from __future__ import annotations

from robots.physics.pybullet.engine import PyBulletEngine
from robots.physics.stepping import GRAVITY


def open_engine(
    physics_dt: float, *, gravity: float = GRAVITY, solver_iterations: int | None = None
) -> PyBulletEngine:
    return PyBulletEngine(physics_dt, gravity=gravity, solver_iterations=solver_iterations)
