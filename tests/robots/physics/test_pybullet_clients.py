"""A PyBullet world on a reused client (`robots.physics.pybullet.clients`) steps exactly as one on a
new client, whatever the world before it changed: sub-steps, solver iterations, bodies."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pybullet as pb

from robots.arm.world import ArmWorld
from robots.physics.pybullet import clients
from robots.physics.pybullet.engine import PyBulletEngine

URDF = Path(__file__).parents[3] / "robots" / "arm" / "ur5e_water_tank.urdf"
Q0 = np.array([0.7, -2.25, -1.56, 2.25, 1.57, 0.88])


def _forget_idle() -> None:
    """The next world gets a new connection."""
    with clients._lock:
        idle, clients._idle[:] = list(clients._idle), []
    for c in idle:
        pb.disconnect(c)


def _motion(steps: int) -> tuple[np.ndarray, int]:
    """The arm driven along a ramp of cycles of `steps` sub-steps; every cycle's joint state,
    and the client the world ran on."""
    world = ArmWorld(URDF, Q0, 1e-3)
    client = world.engine.client
    out = []
    try:
        for k in range(60):
            start = Q0 + 0.004 * k
            world.move_cycle(start, start + 0.004, steps)
            q, qd = world.joint_state()
            out.append(np.concatenate([q, qd]))
    finally:
        world.close()
    return np.array(out), client


def test_a_reused_client_steps_as_a_new_one() -> None:
    _forget_idle()
    fresh, c1 = _motion(4)
    again, c2 = _motion(4)
    assert c2 == c1  # the same client, emptied
    assert np.array_equal(again, fresh)


def test_what_a_world_changed_does_not_reach_the_next() -> None:
    _forget_idle()
    fresh, _ = _motion(4)
    _forget_idle()
    other = PyBulletEngine(1e-3, solver_iterations=7, gravity=3.0)  # a world unlike the arm's
    other.load(URDF)
    other.advance(3)  # 3 sub-steps per call from here on
    client = other.client
    other.close()
    after, c = _motion(4)
    assert c == client
    assert np.array_equal(after, fresh)
    params = pb.getPhysicsEngineParameters(physicsClientId=c)
    assert params["numSubSteps"] == clients._fresh["numSubSteps"]  # closed: back to new


def test_a_closed_world_leaves_no_body_behind() -> None:
    engine = PyBulletEngine(1e-3)
    engine.load(URDF)
    client = engine.client
    engine.close()
    assert pb.getNumBodies(physicsClientId=client) == 0
