"""The same command stream through both engines (robots/physics: PyBullet and MuJoCo) moves the
same URDF the same way: the carried frame within the tolerances below, measured on a 1.2 s quintic
move of each robot. The 4-UPU's loops close in both."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from robots.arm.urdf import write_arm_urdf
from robots.arm.world import ArmWorld
from robots.physics import ENGINES
from robots.stage.urdf import write_stage_urdf
from robots.stage.world import StageWorld
from robots.upu.geometry import WORKSPACE
from robots.upu.kinematics import inverse_kinematics
from robots.upu.world import UpuWorld
from scenarios.sections.clock import Clock

T = 1.2
t = np.arange(0.0, T + 0.4, 0.004)
u = np.clip(t / T, 0.0, 1.0)
S = 10 * u**3 - 15 * u**4 + 6 * u**5


def _frames(world) -> tuple[np.ndarray, np.ndarray]:
    return world.carried_frame()[:3, 3].copy(), world.joint_state()[0].copy()


def _follow(make, stream: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    out = {}
    for engine in ("pybullet", "mujoco"):
        world = make(engine)
        try:
            frames = []
            for k in range(1, len(stream)):
                world.move_cycle(stream[k - 1], stream[k], 4)
                frames.append(_frames(world)[0])
            out[engine] = np.array(frames)
        finally:
            world.close()
    return out["pybullet"], out["mujoco"]


def test_the_scenario_names_every_engine() -> None:
    import dataclasses

    choices = next(f for f in dataclasses.fields(Clock) if f.name == "physics").metadata["choices"]
    assert set(choices) == set(ENGINES)


def test_the_stage_moves_alike_in_both(tmp_path: Path) -> None:
    urdf = write_stage_urdf(tmp_path / "stage.urdf")
    stream = (0.1 + 0.3 * S)[:, None]
    pb, mj = _follow(lambda e: StageWorld(urdf, stream[0], 1e-3, engine=e), stream)
    assert np.abs(pb - mj).max() < 1e-7  # measured 1.5e-8 m: both reach each step's speed


def test_the_arm_moves_alike_in_both(tmp_path: Path) -> None:
    urdf = write_arm_urdf(tmp_path / "arm.urdf")
    q0 = np.array([0.7, -2.27, -1.57, 2.27, 1.57, 0.87])
    stream = q0 + np.outer(0.3 * S, np.ones(6))
    pb, mj = _follow(lambda e: ArmWorld(urdf, stream[0], 1e-3, engine=e), stream)
    # measured 1.3e-6 m: PyBullet's iterative constraint solver leaves ~1e-6 rad per joint that
    # MuJoCo's per-step force solution does not
    assert np.abs(pb - mj).max() < 1e-5


def test_the_closed_loop_mechanism_moves_alike_in_both() -> None:
    pose0 = WORKSPACE.centre.copy()
    pose0[1] = 0.0
    stream = inverse_kinematics(pose0 + np.outer(S, [0.03, 0.0, 0.05, 0.2]))
    worlds = {}

    def make(engine):
        worlds[engine] = UpuWorld(pose0, 1e-3, settle=1.0, engine=engine)
        return worlds[engine]

    pb, mj = _follow(make, stream)
    # measured 8.6e-5 m: the welds are soft in both (PyBullet's solver, MuJoCo's solref), and the
    # ladle's weight sags the loops differently
    assert np.abs(pb - mj).max() < 1e-4


def _holding_efforts(make) -> dict[str, np.ndarray]:
    """Each engine's motor efforts after 50 cycles holding the world's opening pose."""
    out = {}
    for engine in ("pybullet", "mujoco"):
        world = make(engine)
        try:
            q = world.joint_state()[0].copy()
            for _ in range(50):
                world.move_cycle(q, q, 4)
            out[engine] = world.axis_efforts()
        finally:
            world.close()
    return out


def test_the_arm_holds_the_same_gravity_load_in_both(tmp_path: Path) -> None:
    """At rest the motors carry the links' and the tank's weight alone: the same torques in both
    engines (measured: shoulder 48.5 N m in each, within 2e-7 relative; a PyBullet call of 4
    sub-steps reported a quarter of it until the sub-step count was taken into account)."""
    urdf = write_arm_urdf(tmp_path / "arm.urdf")
    q0 = np.array([0.7, -2.27, -1.57, 2.27, 1.57, 0.87])
    e = _holding_efforts(lambda engine: ArmWorld(urdf, q0, 1e-3, engine=engine))
    assert np.max(np.abs(e["pybullet"])) > 1.0  # the shoulder lifts the arm: not a world at rest
    np.testing.assert_allclose(e["pybullet"], e["mujoco"], rtol=1e-3, atol=1e-3)


def test_the_closed_loop_holds_the_same_load_in_both() -> None:
    """The legs' forces holding the platform and the ladle still: within 2 % of the largest
    (measured: legs 3 and 4 within 0.02 %, legs 1 and 2 share their 6.0 kN differently by 63 N,
    1.6 %)."""
    pose0 = WORKSPACE.centre.copy()
    pose0[1] = 0.0
    e = _holding_efforts(lambda engine: UpuWorld(pose0, 1e-3, settle=1.0, engine=engine))
    scale = float(np.max(np.abs(e["mujoco"])))
    assert scale > 100.0
    assert np.max(np.abs(e["pybullet"] - e["mujoco"])) < 0.02 * scale, e
