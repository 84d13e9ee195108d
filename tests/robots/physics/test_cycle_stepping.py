"""One PyBullet call per control cycle: the sub-steps are the physics steps, a velocity-motor cycle
tracks like the step-by-step position motor, and the liquid plant's split steps are exact."""

from __future__ import annotations

import numpy as np

from bench.plant.liquid.base import G0
from bench.plant.liquid.multimode import MultiModeSlosh
from robots.arm.urdf import DEFAULT_URDF_PATH
from robots.arm.world import ArmWorld
from robots.physics.stepping import interpolate_cycle

Q0 = np.array([0.0, -1.2, 1.5, -1.9, -1.57, 0.0])


def test_a_batched_call_runs_exactly_its_sub_steps_of_physics_dt() -> None:
    world = ArmWorld(DEFAULT_URDF_PATH, Q0)
    try:
        seen: list[int] = []
        world.observers.append(lambda w: seen.append(w.steps))
        world.arm.set_velocity_targets(
            np.array([0.0, 0.0, 0.0, 0.0, 0.0, 1.0])
        )  # wrist 3 at 1 rad/s
        for k in range(300):
            world.step(1 if k % 7 == 0 else 4)
        assert seen[-1] == world.steps == 43 * 1 + 257 * 4 and len(seen) == 300
        moved = world.joint_state()[0][5] - Q0[5]
        assert (
            abs(moved - world.time * 1.0) < 1e-4
        )  # one missing or extra 1 ms sub-step would be 1e-3
    finally:
        world.close()


def test_a_velocity_cycle_tracks_like_the_step_by_step_position_motor() -> None:
    """The same CSP stream (a smooth 0.2 rad move of every joint in 1 s) through `move_cycle`
    (one call, velocity motor) and through `interpolate_cycle` (four position-motor steps): the
    actual joints agree."""
    t = np.arange(0.0, 1.0 + 1e-9, 0.004)
    s = 0.2 * (10 * t**3 - 15 * t**4 + 6 * t**5)
    finals, errors = [], []
    for batched in (True, False):
        world = ArmWorld(DEFAULT_URDF_PATH, Q0)
        world.batched = batched
        try:
            worst = 0.0
            for k in range(1, len(t)):
                start, end = Q0 + s[k - 1], Q0 + s[k]
                if batched:
                    world.move_cycle(start, end, 4)
                else:
                    interpolate_cycle(world, start, end, 4)
                worst = max(worst, float(np.abs(world.joint_state()[0] - end).max()))
            finals.append(world.joint_state()[0])
            errors.append(worst)
        finally:
            world.close()
    assert max(errors) < 1e-4  # following error below 0.006 deg either way
    assert np.abs(finals[0] - finals[1]).max() < 1e-5


def test_a_split_liquid_step_equals_the_whole_step() -> None:
    """The rig advances to a sensor instant inside a cycle and on to its end with the same held
    input: the zero-order-hold solution over a + b is the one over a, then over b (also across
    the cached exponentials). Without spin: a spin about the axis turns the inputs at each step's
    mid-yaw, a second-order rule."""
    whole, split = MultiModeSlosh(), MultiModeSlosh()
    f, w, a = (0.8, -0.3, G0 + 0.2), (0.0, 0.0, 0.0), (0.5, -0.4, 0.0)
    for _ in range(50):
        whole.step(0.004, f, w, a)
        split.step(0.002, f, w, a)
        split.step(0.002, f, w, a)
    np.testing.assert_allclose(split.amplitudes, whole.amplitudes, rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(split.rates, whole.rates, rtol=1e-9, atol=1e-15)
    pts = np.array([[-0.03, 0.0], [0.03, 0.01]])
    np.testing.assert_allclose(split.elevation(pts), whole.elevation(pts), rtol=1e-9, atol=1e-15)
