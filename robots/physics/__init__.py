"""The physics seam: every robot world is built on an `Engine` (robots/physics/engine.py) opened
by name here; PyBullet is the one engine so far (robots/physics/pybullet/). A second engine is
one more folder with an `open_engine` beside it and one line in ENGINES."""

from __future__ import annotations

import importlib

from robots.physics.engine import Engine
from robots.physics.stepping import GRAVITY

#: name -> module with `open_engine(physics_dt, *, gravity, solver_iterations) -> Engine`
ENGINES = {"pybullet": "robots.physics.pybullet", "mujoco": "robots.physics.mujoco"}


def open_engine(
    name: str = "pybullet",
    physics_dt: float = 1e-3,
    *,
    gravity: float = GRAVITY,
    solver_iterations: int | None = None,
) -> Engine:
    """A new, empty world of the named engine: fixed step `physics_dt`, gravity along -z."""
    if name not in ENGINES:
        raise ValueError(f"physics = {name!r}: must be one of {sorted(ENGINES)}")
    module = importlib.import_module(ENGINES[name])
    return module.open_engine(physics_dt, gravity=gravity, solver_iterations=solver_iterations)
