"""The robot's Cartesian envelope: a motion at its a_max keeps every UR5e joint within speed and
acceleration."""

from __future__ import annotations

import numpy as np

import scenarios
from bench.rigs.arm.envelope import scenario_envelope
from planner.profiles.ruckig import ruckig_profile
from planner.trajectory import polyline_trajectory
from robots.arm.axes import ARM_MAX_ACCELERATION
from robots.arm.kinematics import ArmKinematics
from robots.tank.container import ContainerGeometry


def test_ruckig_at_the_robot_envelope_stays_inside_the_joint_limits() -> None:
    sc = scenarios.load("water_tank_fast")
    env = scenario_envelope(sc)
    assert 0.0 < env.a_max <= env.a_max_at_rest and env.v_max > 0.0
    lengths, angles = sc.path.segment_lengths, sc.path.segment_angles
    j_huge = 1e4  # near bang-bang: the hardest acceleration the envelope admits
    profs = [ruckig_profile(float(L), env.a_max, j_huge, env.v_max) for L in lengths]
    dt = 2e-3
    traj = polyline_trajectory(sc.path.start, angles, profs, dt, sum(p.duration for p in profs))
    c = sc.container
    geom = ContainerGeometry(
        inner_radius=c.inner_radius,
        inner_height=c.inner_height,
        wall_thickness=c.wall_thickness,
        fill_depth=c.fill_depth,
        sensor_spacing=c.sensor_spacing,
    )
    T = np.tile(np.eye(4), (traj.t.size, 1, 1))
    T[:, :3, 3] = traj.position
    kin = ArmKinematics()
    q = kin.joint_path(kin.flange_pose_for_container(T, geom), np.asarray(sc.arm.ik_seed))
    qd = np.gradient(q, dt, axis=0)
    qdd = np.diff(q, 2, axis=0) / dt**2
    assert np.all(np.abs(qd) <= kin.spec.max_velocity * 1.001)
    # sampled second differences of a bang-bang a(t) smear the steps: the bound holds within 1 %
    assert np.max(np.abs(qdd)) <= ARM_MAX_ACCELERATION * 1.01
    assert (
        np.max(np.abs(qdd)) >= 0.9 * ARM_MAX_ACCELERATION
    )  # and it is the limit, not a padded one
