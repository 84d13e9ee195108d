"""Universal Robots UR5e: the 6-axis arm that stands in for the paper's unnamed verification robot
(sec. 5.3).

Sources (all numbers below are copied from them, converted to SI where needed):

- Kinematics, link masses and centres of mass: Universal Robots, "DH Parameters for calculations of
  kinematics and dynamics", https://www.universal-robots.com/articles/ur/application-installation/
  dh-parameters-for-calculations-of-kinematics-and-dynamics/ (UR5e table). Standard (distal) DH
  convention, T_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i); each centre of mass is given in DH
  frame i.
- Limits: UR5e technical specifications / user manual (e-Series): +-360 deg on every joint, 180
  deg/s on every joint, 5 kg payload, 850 mm reach; joint torques 150 Nm (size-3 joints: base,
  shoulder, elbow) and 28 Nm (size-1 wrist joints), as also tabulated in UR's ROS 2 description,
  config/ur5e/joint_limits.yaml. The elbow is restricted to +-180 deg here, as UR's ROS description
  does: the shoulder-lift housing stops the real elbow near +-pi anyway, and one elbow interval
  keeps the joint space connected for planners.
- Inertia tensors: UR's DH page calls UR5e inertias negligible and prints none; the tensors below
  are the ones Universal Robots ships in Universal_Robots_ROS2_Description,
  config/ur5e/physical_parameters.yaml, about each link's centre of mass with axes parallel to DH
  frame i. The base mass (4.0 kg, which that file itself marks as uncertain) only matters for a
  floating base; the bench bolts the base down.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class DHRow:
    """One standard DH row; theta is the joint variable (UR's theta offsets are all zero). Units
    m, rad."""

    a: float
    d: float
    alpha: float


@dataclass(frozen=True)
class JointLimits:
    """Datasheet limits of one revolute joint: position (rad), speed (rad/s), torque (N m)."""

    name: str
    lower: float
    upper: float
    max_velocity: float
    max_effort: float

    def __post_init__(self) -> None:
        if not self.lower < self.upper:
            raise ValueError(
                f"joint {self.name}: lower {self.lower} must be below upper {self.upper} rad"
            )
        if self.max_velocity <= 0 or self.max_effort <= 0:
            raise ValueError(f"joint {self.name}: max_velocity and max_effort must be positive")


@dataclass(frozen=True)
class LinkInertial:
    """Mass (kg), centre of mass (m) and inertia about it (kg m^2), both in DH frame i of link i."""

    name: str
    mass: float
    com: tuple[float, float, float]
    # (ixx, iyy, izz, ixy, ixz, iyz), the six independent entries of the symmetric tensor
    inertia: tuple[float, float, float, float, float, float]

    def tensor(self) -> np.ndarray:
        """The 3x3 inertia tensor about the centre of mass."""
        ixx, iyy, izz, ixy, ixz, iyz = self.inertia
        return np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])


@dataclass(frozen=True)
class ArmSpec:
    """A 6R arm in UR's kinematic family: DH table, joint limits, link inertials, payload and
    reach."""

    name: str
    dh: tuple[DHRow, ...]
    joints: tuple[JointLimits, ...]
    base: LinkInertial
    links: tuple[LinkInertial, ...]  # link i carries the mass moved by joint i, i = 1..6
    payload: float  # kg
    reach: float  # m, flange centre from the base axis, as the datasheet states it

    def __post_init__(self) -> None:
        if not len(self.dh) == len(self.joints) == len(self.links) == 6:
            raise ValueError(f"{self.name}: a 6R arm needs 6 DH rows, 6 joints and 6 links")

    @property
    def joint_names(self) -> tuple[str, ...]:
        return tuple(j.name for j in self.joints)

    @property
    def lower(self) -> np.ndarray:
        return np.array([j.lower for j in self.joints])

    @property
    def upper(self) -> np.ndarray:
        return np.array([j.upper for j in self.joints])

    @property
    def max_velocity(self) -> np.ndarray:
        return np.array([j.max_velocity for j in self.joints])

    @property
    def max_effort(self) -> np.ndarray:
        return np.array([j.max_effort for j in self.joints])


_FULL_TURN = 2.0 * math.pi  # +-360 deg
_SPEED = math.radians(180.0)  # every UR5e joint
# base: solid cylinder r = 0.06 m, l = 0.05 m standing on z0, as UR's ROS description models it
_BASE_IXX = 4.0 * (3 * 0.06**2 + 0.05**2) / 12


def _joint(name: str, half_range: float, effort: float) -> JointLimits:
    return JointLimits(name, -half_range, half_range, _SPEED, effort)


UR5E = ArmSpec(
    name="ur5e",
    dh=(
        DHRow(a=0.0, d=0.1625, alpha=math.pi / 2),
        DHRow(a=-0.425, d=0.0, alpha=0.0),
        DHRow(a=-0.3922, d=0.0, alpha=0.0),
        DHRow(a=0.0, d=0.1333, alpha=math.pi / 2),
        DHRow(a=0.0, d=0.0997, alpha=-math.pi / 2),
        DHRow(a=0.0, d=0.0996, alpha=0.0),
    ),
    joints=(
        _joint("shoulder_pan_joint", _FULL_TURN, 150.0),
        _joint("shoulder_lift_joint", _FULL_TURN, 150.0),
        _joint(
            "elbow_joint", math.pi, 150.0
        ),  # restricted as in UR's ROS description, see module doc
        _joint("wrist_1_joint", _FULL_TURN, 28.0),
        _joint("wrist_2_joint", _FULL_TURN, 28.0),
        _joint("wrist_3_joint", _FULL_TURN, 28.0),
    ),
    base=LinkInertial(
        "base_link",
        4.0,
        (0.0, 0.0, 0.025),
        (_BASE_IXX, _BASE_IXX, 4.0 * 0.06**2 / 2, 0.0, 0.0, 0.0),
    ),
    links=(
        LinkInertial(
            "shoulder",
            3.761,
            (0.0, -0.02561, 0.00193),
            (0.00700210, 0.00648091, 0.00657286, 0.00000073, -0.00001053, 0.00049994),
        ),
        LinkInertial(
            "upper_arm",
            8.058,
            (0.2125, 0.0, 0.11336),
            (0.01505885, 0.33388086, 0.33247207, -0.00005400, 0.00000563, -0.00000181),
        ),
        LinkInertial(
            "forearm",
            2.846,
            (0.15, 0.0, 0.0265),
            (0.00399632, 0.07879254, 0.07848510, -0.00001365, 0.00137272, -0.00000660),
        ),
        LinkInertial(
            "wrist_1",
            1.37,
            (0.0, -0.0018, 0.01634),
            (0.00165491, 0.00135962, 0.00126279, -0.00000282, -0.00000438, 0.00010157),
        ),
        LinkInertial(
            "wrist_2",
            1.3,
            (0.0, 0.0018, 0.01634),
            (0.00135617, 0.00127827, 0.00096614, -0.00000274, 0.00000444, -0.00005048),
        ),
        LinkInertial(
            "wrist_3",
            0.365,
            (0.0, 0.0, -0.001159),
            (0.00018694, 0.00018908, 0.00025756, 0.00000006, -0.00000017, -0.00000092),
        ),
    ),
    payload=5.0,
    reach=0.850,
)
