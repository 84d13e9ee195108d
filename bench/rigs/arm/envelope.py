"""The UR5e's Cartesian envelope along a [path] scenario's polyline (`planner.studies.envelope`
on the arm's kinematics): what the timing study's "robot" envelope is."""

from __future__ import annotations

import numpy as np

from planner.studies.envelope import Envelope, envelope, joint_gains, path_points
from robots.arm.axes import ARM_MAX_ACCELERATION
from robots.arm.kinematics import ArmKinematics
from robots.tank.container import ContainerGeometry


def scenario_envelope(sc, qdd_max: float | None = None) -> Envelope:
    """The envelope of a [path] scenario's arm (UR5e: 180 deg/s every joint; the bench's 15
    rad/s^2)."""
    c = sc.container
    geom = ContainerGeometry(
        inner_radius=c.inner_radius,
        inner_height=c.inner_height,
        wall_thickness=c.wall_thickness,
        fill_depth=c.fill_depth,
        sensor_spacing=c.sensor_spacing,
    )
    kin = ArmKinematics()
    pts = path_points(sc.path.start, sc.path.segment_lengths, sc.path.segment_angles)
    gains = joint_gains(kin, geom, np.asarray(sc.arm.ik_seed), pts, sc.path.segment_angles)
    return envelope(
        gains,
        sc.path.segment_lengths,
        kin.spec.max_velocity,
        ARM_MAX_ACCELERATION if qdd_max is None else qdd_max,
    )
