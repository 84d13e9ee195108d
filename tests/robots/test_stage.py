"""The linear stage on its own: the shipped URDF is the generator's output, PyBullet moves the
URDF's masses with the URDF's peak force, the joint stream refuses what the rail cannot do
(naming the time and why), and the world follows a constant acceleration on the parabola."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np
import pybullet as pb
import pytest

import scenarios
from bench.rigs.base import rig_for
from robots.seam import StreamError
from robots.stage.geometry import STAGE
from robots.stage.robot import OFF_LINE_TOLERANCE
from robots.stage.urdf import DEFAULT_URDF_PATH, stage_urdf
from robots.tank.container import DEFAULT_CONTAINER
from tests.robots.contract import time_named

ROOT = ET.fromstring(stage_urdf())
LINKS = {el.get("name"): el for el in ROOT.findall("link")}
JOINTS = {el.get("name"): el for el in ROOT.findall("joint")}
MOVING_LINKS = (
    "carriage",
    "container",
    "level_sensor_1",
    "level_sensor_2",
)  # everything the rail carries


def _floats(s: str) -> list[float]:
    return [float(v) for v in s.split()]


def _urdf_mass(link: str) -> float:
    return float(LINKS[link].find("inertial/mass").get("value"))


@pytest.fixture(scope="module")
def rig():
    return rig_for(scenarios.load("linear_stage"))


@pytest.fixture(scope="module")
def samples(rig):
    """The linear_stage plan's container samples at the control cycles (t, position, tilt)."""
    plan = rig.plan()
    idx = np.arange(0, len(plan.trajectory.t), rig.scenario.bench.steps_per_control)
    return plan.trajectory.t[idx], plan.trajectory.position[idx], plan.trajectory.tilt[idx]


@pytest.fixture()
def world(rig):
    w = rig.robot.open_world(np.array([0.1]), 1e-3)
    yield w
    w.close()


# --- the URDF -------------------------------------------------------------------------------------
def test_shipped_urdf_is_the_generators_output_byte_for_byte():
    assert DEFAULT_URDF_PATH.read_bytes() == stage_urdf().encode("utf-8"), (
        "regenerate with: python -m robots.stage.urdf"
    )


def test_the_rig_writes_the_shipped_urdf(rig, tmp_path):
    """The linear_stage scenario's tank is the default one, so its robot writes the shipped file."""
    assert rig.robot.container == DEFAULT_CONTAINER
    path = rig.robot.write_urdf(tmp_path / "sub" / "stage.urdf")
    assert path.read_bytes() == DEFAULT_URDF_PATH.read_bytes()
    assert rig.robot.urdf_text() == stage_urdf()


def test_the_rail_is_the_specs_prismatic_joint_along_x():
    rail = JOINTS[STAGE.joint]
    assert rail.get("type") == "prismatic"
    assert (rail.find("parent").get("link"), rail.find("child").get("link")) == (
        "base_link",
        "carriage",
    )
    assert _floats(rail.find("axis").get("xyz")) == [1.0, 0.0, 0.0]
    assert _floats(rail.find("origin").get("xyz")) == [0.0, 0.0, STAGE.deck_height]
    lim = {k: float(v) for k, v in rail.find("limit").attrib.items()}
    assert lim == {
        "lower": STAGE.lower,
        "upper": STAGE.upper,
        "effort": STAGE.max_force,
        "velocity": STAGE.max_velocity,
    }
    assert [j.get("type") for j in JOINTS.values()].count("prismatic") == 1
    assert {j.get("type") for j in JOINTS.values()} == {"prismatic", "fixed"}


def test_carried_pose_is_the_urdfs_chain(rig):
    """base_link -> rail (origin, then q along its axis) -> container_joint, read from the XML:
    the robot's FK."""

    def origin(joint: str) -> np.ndarray:
        o = JOINTS[joint].find("origin")
        assert _floats(o.get("rpy")) == [0.0, 0.0, 0.0]
        T = np.eye(4)
        T[:3, 3] = _floats(o.get("xyz"))
        return T

    q = np.array([[0.0], [0.1234], [STAGE.upper]])
    along = np.tile(np.eye(4), (3, 1, 1))
    along[:, :3, 3] = q * np.array(_floats(JOINTS[STAGE.joint].find("axis").get("xyz")))
    chain = origin(STAGE.joint) @ along @ origin("container_joint")
    np.testing.assert_array_equal(rig.robot.carried_pose(q), chain)


# --- PyBullet's masses and force ------------------------------------------------------------------
def test_pybullet_has_the_urdfs_masses_inertias_and_centres_of_mass(world):
    body = world.body
    for link in MOVING_LINKS:
        mass, _, inertia, com = pb.getDynamicsInfo(
            body.id, body.link_index(link), physicsClientId=body.client
        )[:4]
        inertial = LINKS[link].find("inertial")
        i = {k: float(v) for k, v in inertial.find("inertia").attrib.items()}
        assert (i["ixy"], i["ixz"], i["iyz"]) == (0.0, 0.0, 0.0), (
            link
        )  # diagonal: PyBullet's local inertia is
        assert mass == _urdf_mass(link), link
        assert inertia == pytest.approx((i["ixx"], i["iyy"], i["izz"]), rel=1e-12), link
        assert com == pytest.approx(_floats(inertial.find("origin").get("xyz")), abs=1e-15), link
    assert _urdf_mass("carriage") == STAGE.carriage_mass
    assert _urdf_mass("container") == pytest.approx(DEFAULT_CONTAINER.total_mass, rel=1e-10)


def test_the_rail_motor_moves_the_urdfs_carriage_and_tank(world):
    """One 1 ms step from rest to 10 mm/s (4.07 kg x 10 m/s^2 = 41 N, within the 200 N): the
    force the motor applied is (carriage + tank + sensors) x dv / dt. Measured: equal to 1.7e-16
    relative (tolerance 1e-9)."""
    moving = sum(_urdf_mass(n) for n in MOVING_LINKS)
    world.joints.velocity_control([0.01], [STAGE.max_force], [1.0])
    world.step(1)
    force = world.joints.efforts()[0]
    dv = world.joint_state()[1][0]
    assert dv == pytest.approx(0.01, rel=1e-12)
    assert force == pytest.approx(moving * dv / 1e-3, rel=1e-9)
    assert force < STAGE.max_force


def _saturated_mean_force(world, substeps: int) -> float:
    """Mean force over one engine call of `substeps` 1 ms sub-steps with a velocity target far
    beyond reach: the motor at its force limit the whole call; from the carriage's change of
    speed (momentum / time)."""
    moving = sum(_urdf_mass(n) for n in MOVING_LINKS)
    world.step(substeps)  # the engine's sub-step setting first (robots/physics/pybullet)
    v0 = world.joint_state()[1][0]
    world.joints.velocity_control([10.0], [STAGE.max_force], [1.0])
    world.step(substeps)
    return moving * (world.joint_state()[1][0] - v0) / (substeps * world.physics_dt)


def test_the_rail_motor_is_capped_at_the_peak_force_in_a_one_step_call(world):
    """Measured: 200.0 N to 2.8e-16 relative (tolerance 1e-9)."""
    assert _saturated_mean_force(world, 1) == pytest.approx(STAGE.max_force, rel=1e-9)


def test_the_rail_motor_is_capped_at_the_peak_force_in_a_batched_cycle(world):
    """A call of 4 sub-steps gives each the same per-step force limit as a call of one."""
    assert _saturated_mean_force(world, 4) == pytest.approx(STAGE.max_force, rel=1e-6)


@pytest.mark.parametrize("substeps", [1, 4])
def test_a_saturated_motor_reports_its_force_limit(world, substeps):
    """The effort the world reports is the force of the call's last sub-step, whatever the call's
    sub-step count: a motor held at its limit reports the limit (PyBullet divides the sub-step's
    impulse by the whole call's time step; robots/physics/pybullet scales it back)."""
    _saturated_mean_force(world, substeps)
    assert world.axis_efforts()[0] == pytest.approx(STAGE.max_force, rel=1e-9)


# --- what the rail cannot do ----------------------------------------------------------------------
@pytest.mark.parametrize(
    ("field", "offset"),
    [("y", 1e-3), ("y", -1e-3), ("z", 1e-3), ("z", -1e-3), ("tilt", 1e-3), ("tilt", -1e-3)],
)
def test_a_sample_off_the_rails_line_or_tilted_is_refused(rig, samples, field, offset):
    t, position, tilt = samples[0], samples[1].copy(), samples[2].copy()
    k = len(t) // 3 + 1  # mid-move (t = 1.0040 s)
    if field == "tilt":
        tilt[k] += offset
    else:
        position[k, "xyz".index(field)] += offset
    with pytest.raises(StreamError) as exc:
        rig.robot.joint_stream(t, position, tilt)
    msg = str(exc.value)
    assert msg.startswith(
        f"planned pose at {time_named(t[k])} (x {position[k, 0]:.4f}, y {position[k, 1]:.4f}, "
        f"z {position[k, 2]:.4f} m, tilt {np.degrees(tilt[k]):.3f} deg)"
    ), msg
    assert msg.endswith(
        "the stage moves the container along x only, upright at y = 0.0000 m, z = 0.1030 m"
    ), msg
    assert exc.value.sample == k


def test_rounding_off_the_line_is_not_motion(rig, samples):
    """Within OFF_LINE_TOLERANCE (1e-9 m, rad) a sample is on the line: the same stream."""
    t, position, tilt = samples[0], samples[1].copy(), samples[2].copy()
    position[:, 1] += 0.5 * OFF_LINE_TOLERANCE
    position[:, 2] -= 0.5 * OFF_LINE_TOLERANCE
    tilt = tilt + 0.5 * OFF_LINE_TOLERANCE
    assert np.array_equal(
        rig.robot.joint_stream(t, position, tilt), rig.robot.joint_stream(*samples)
    )


@pytest.mark.parametrize(
    ("x", "shown"), [(STAGE.upper + 1e-4, "0.5001"), (STAGE.lower - 1e-4, "-0.0001")]
)
def test_a_sample_outside_the_stroke_is_refused_naming_the_stroke(rig, samples, x, shown):
    t, position, tilt = samples[0], samples[1].copy(), samples[2]
    k = 2 * len(t) // 3 + 1  # t = 2.0040 s
    position[k, 0] = x
    with pytest.raises(StreamError) as exc:
        rig.robot.joint_stream(t, position, tilt)
    assert str(exc.value) == (
        f"planned pose at {time_named(t[k])} (x {shown} m): carriage position {shown} m is "
        "outside the stroke [0, 0.5] m"
    )
    assert exc.value.sample == k


def test_the_ends_of_the_stroke_are_reached(rig):
    line = rig.robot.line
    position = np.array([line, line + [STAGE.upper, 0.0, 0.0]])
    q = rig.robot.joint_stream(np.array([0.0, 1.0]), position, np.zeros(2))
    assert q.tolist() == [[STAGE.lower], [STAGE.upper]]
    np.testing.assert_array_equal(rig.robot.carried_pose(q)[:, :3, 3], position)


# --- the world on a parabola ----------------------------------------------------------------------
def test_the_world_follows_a_constant_acceleration_on_the_parabola(rig, world):
    """2 m/s^2 for 0.3 s from rest at 0.1 m, 4 ms CSP cycles (each setpoint on x0 + a t^2 / 2).

    The motor needs 4.07 kg x 2 m/s^2 = 8 N, each cycle's 8 mm/s step of speed 33 N in its first
    sub-step: far within the 200 N, so each cycle's velocity is made in full and the cycle ends on
    its setpoint, on the parabola, to rounding (measured: 5.6e-17 m; tolerance 1e-12 m for the order
    of float sums), with the cycle's mean speed a (t_k + T/2) (measured 8.9e-15 m/s; tolerance 1e-12
    m/s). The container frame rides along, x = q (the rail's zero is the line's) to PyBullet's
    float32 link frames (measured 7.2e-9 m; tolerance 1e-7 m).
    """
    x0, a, T, n = 0.1, 2.0, 0.004, 75
    t = np.arange(n + 1) * T
    x = x0 + a * t**2 / 2
    pos_err, vel_err, frame_err = [], [], []
    for k in range(n):
        world.move_cycle(x[k : k + 1], x[k + 1 : k + 2], 4)
        q, qd = world.joint_state()
        pos_err.append(q[0] - x[k + 1])
        vel_err.append(qd[0] - a * (t[k] + T / 2))
        F = world.carried_frame()
        frame_err.append(
            max(
                abs(F[0, 3] - x[k + 1]),
                abs(F[1, 3] - rig.robot.line[1]),
                abs(F[2, 3] - rig.robot.line[2]),
            )
        )
    assert world.time == pytest.approx(0.3, abs=1e-12)
    assert np.max(np.abs(pos_err)) <= 1e-12
    assert np.max(np.abs(vel_err)) <= 1e-12
    assert np.max(frame_err) <= 1e-7
    assert x[-1] == pytest.approx(0.19, abs=1e-15)  # 0.09 m travelled: 90 mm, 0.6 m/s at the end
