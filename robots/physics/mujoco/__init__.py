"""MuJoCo behind the physics seam (`robots.physics.engine`): the only folder that imports mujoco."""

from __future__ import annotations

from robots.physics.mujoco.engine import MujocoEngine
from robots.physics.stepping import GRAVITY


def open_engine(
    physics_dt: float, *, gravity: float = GRAVITY, solver_iterations: int | None = None
) -> MujocoEngine:
    return MujocoEngine(physics_dt, gravity=gravity, solver_iterations=solver_iterations)
