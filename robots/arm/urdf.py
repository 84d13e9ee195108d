"""URDF of the UR5e carrying the sensorised water container, generated from the DH table and a ContainerGeometry.

Generated rather than hand-written because the container's size and fill are scenario parameters. Frames:
URDF link i (shoulder .. wrist_3) is DH frame i-1 turned by q_i about its z axis, so joint i rotates about z of DH
frame i-1 and its origin is the fixed part Tz(d) Tx(a) Rx(alpha) of DH row i-1. The fixed `flange` link is DH
frame 6, so PyBullet's (or any URDF tool's) flange frame equals `ArmKinematics.fk`; `container` and the two
`level_sensor_*` links are the frames defined in `robots.arm.container`.

Geometry is primitive (cylinders and boxes) and is for viewing and coarse collision only. Inertials are UR's
published masses, centres of mass and tensors (see `robots.arm.ur5e`), moved from DH frame i into the link frame.
Regenerate the shipped default with ``python -m robots.arm.urdf``.
"""

from __future__ import annotations

import functools
import math
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from robots.arm.container import DEFAULT_CONTAINER, SENSOR_FRAMES, ContainerGeometry
from robots.arm.kinematics import dh_transform
from robots.arm.ur5e import UR5E, ArmSpec, DHRow

DEFAULT_URDF_PATH = Path(__file__).resolve().parents[1] / "urdf" / "ur5e_water_tank.urdf"
ARM_LINKS = ("base_link", "shoulder", "upper_arm", "forearm", "wrist_1", "wrist_2", "wrist_3")
TOOL_LINKS = ("flange", "container", *SENSOR_FRAMES)

# Radius (m) of the tube drawn from each link's joint to the next joint; links whose tube runs across their own
# joint axis (a != 0: upper arm, forearm) also get a motor housing (radius, length) along that axis.
_TUBE_RADIUS = (0.060, 0.045, 0.038, 0.045, 0.045, 0.0375)
_HOUSING = (0.060, 0.130)
_BASE_RADIUS, _BASE_HEIGHT = 0.075, 0.05
_FLANGE_RADIUS, _FLANGE_THICKNESS = 0.0315, 0.01  # ISO 9409-1-50-4-M6 tool flange, 63 mm across
_WALL_SEGMENTS = 24
_MARKER_MASS = 1e-3  # kg: frame-only links need a valid mass for PyBullet; 1 g is below every tolerance here

_COLOURS = {"arm": (0.70, 0.72, 0.75, 1.0), "joint": (0.20, 0.45, 0.75, 1.0), "acrylic": (0.85, 0.90, 0.95, 0.35),
            "water": (0.15, 0.40, 0.90, 0.55), "sensor": (0.90, 0.20, 0.15, 1.0)}


def _num(v: float) -> str:
    s = f"{v:.12g}"
    return "0" if s == "-0" else s


def _vec(v) -> str:
    return " ".join(_num(float(x)) for x in v)


def rpy_from_matrix(r: np.ndarray) -> tuple[float, float, float]:
    """URDF roll-pitch-yaw (R = Rz(yaw) Ry(pitch) Rx(roll)) of a rotation matrix."""
    pitch = math.atan2(-r[2, 0], math.hypot(r[0, 0], r[1, 0]))
    if math.cos(pitch) < 1e-9:  # gimbal lock: put all of the remaining rotation into yaw
        return 0.0, pitch, math.atan2(-r[0, 1], r[1, 1])
    return math.atan2(r[2, 1], r[2, 2]), pitch, math.atan2(r[1, 0], r[0, 0])


def _dh_fixed(row: DHRow) -> np.ndarray:
    """Tz(d) Tx(a) Rx(alpha): the part of a DH row that does not move with its joint."""
    return dh_transform(0.0, row.a, row.d, row.alpha)


def _origin(parent: ET.Element, t: np.ndarray) -> None:
    ET.SubElement(parent, "origin", xyz=_vec(t[:3, 3]), rpy=_vec(rpy_from_matrix(t[:3, :3])))


def _pose(xyz, rpy=(0.0, 0.0, 0.0)) -> np.ndarray:
    (r, p, y) = rpy
    rx = np.array([[1, 0, 0], [0, math.cos(r), -math.sin(r)], [0, math.sin(r), math.cos(r)]])
    ry = np.array([[math.cos(p), 0, math.sin(p)], [0, 1, 0], [-math.sin(p), 0, math.cos(p)]])
    rz = np.array([[math.cos(y), -math.sin(y), 0], [math.sin(y), math.cos(y), 0], [0, 0, 1]])
    t = np.eye(4)
    t[:3, :3], t[:3, 3] = rz @ ry @ rx, xyz
    return t


def _shape(link: ET.Element, t: np.ndarray, geometry: tuple[str, dict[str, str]], colour: str | None,
           collide: bool = True) -> None:
    """A visual (coloured) and, if `collide`, an identical collision element; colour None: collision only."""
    kinds = (["visual"] if colour else []) + (["collision"] if collide else [])
    for kind in kinds:
        el = ET.SubElement(link, kind)
        _origin(el, t)
        ET.SubElement(ET.SubElement(el, "geometry"), geometry[0], **geometry[1])
        if kind == "visual":
            ET.SubElement(ET.SubElement(el, "material", name=colour), "color", rgba=_vec(_COLOURS[colour]))


def _cylinder(radius: float, length: float) -> tuple[str, dict[str, str]]:
    return "cylinder", {"radius": _num(radius), "length": _num(length)}


def _box(size) -> tuple[str, dict[str, str]]:
    return "box", {"size": _vec(size)}


def _inertial(link: ET.Element, mass: float, com: np.ndarray, tensor: np.ndarray) -> None:
    el = ET.SubElement(link, "inertial")
    ET.SubElement(el, "origin", xyz=_vec(com), rpy="0 0 0")
    ET.SubElement(el, "mass", value=_num(mass))
    ET.SubElement(el, "inertia", ixx=_num(tensor[0, 0]), ixy=_num(tensor[0, 1]), ixz=_num(tensor[0, 2]),
                  iyy=_num(tensor[1, 1]), iyz=_num(tensor[1, 2]), izz=_num(tensor[2, 2]))


def _marker_inertial(link: ET.Element) -> None:
    """A 1 g solid sphere of 1 cm radius: valid and negligible."""
    _inertial(link, _MARKER_MASS, np.zeros(3), np.eye(3) * 0.4 * _MARKER_MASS * 0.01**2)


def _tube_pose(p: np.ndarray) -> np.ndarray:
    """Pose of a cylinder (axis z) spanning the segment from the origin to p."""
    n = p / np.linalg.norm(p) + 0.0  # + 0.0 turns -0.0 into 0.0: atan2 then gives +pi, not -pi
    return _pose(p / 2, (0.0, math.acos(np.clip(n[2], -1, 1)), math.atan2(n[1], n[0])))


def _arm_link(robot: ET.Element, spec: ArmSpec, i: int) -> None:
    """URDF link i+1 (frame: DH frame i turned by q_{i+1}) with its tube, housing and UR's inertial."""
    row, inertial = spec.dh[i], spec.links[i]
    link = ET.SubElement(robot, "link", name=inertial.name)
    fixed = _dh_fixed(row)
    p = fixed[:3, 3]
    if row.a != 0.0:
        _shape(link, np.eye(4), _cylinder(*_HOUSING), "joint")
    _shape(link, _tube_pose(p), _cylinder(_TUBE_RADIUS[i], float(np.linalg.norm(p))), "arm")
    rot = fixed[:3, :3]
    _inertial(link, inertial.mass, fixed[:3, :3] @ np.array(inertial.com) + p, rot @ inertial.tensor() @ rot.T)


def _base_link(robot: ET.Element, spec: ArmSpec) -> None:
    link = ET.SubElement(robot, "link", name="base_link")
    _shape(link, _pose((0, 0, _BASE_HEIGHT / 2)), _cylinder(_BASE_RADIUS, _BASE_HEIGHT), "joint")
    _inertial(link, spec.base.mass, np.array(spec.base.com), spec.base.tensor())


def _container_link(robot: ET.Element, c: ContainerGeometry) -> None:
    """Acrylic bottom disc and a ring of wall boxes (visual), one cylinder (collision), water (visual + mass)."""
    link = ET.SubElement(robot, "link", name="container")
    t, h_in = c.wall_thickness, c.inner_height
    _shape(link, _pose((0, 0, -t / 2)), _cylinder(c.outer_radius, t), "acrylic", collide=False)
    chord = 2 * c.outer_radius * math.tan(math.pi / _WALL_SEGMENTS)  # boxes overlap at the outer edge: no gaps
    r_mid = c.inner_radius + t / 2
    for k in range(_WALL_SEGMENTS):
        th = 2 * math.pi * k / _WALL_SEGMENTS
        _shape(link, _pose((r_mid * math.cos(th), r_mid * math.sin(th), h_in / 2), (0, 0, th)),
               _box((t, chord, h_in)), "acrylic", collide=False)
    _shape(link, _pose((0, 0, c.fill_depth / 2)), _cylinder(c.inner_radius, c.fill_depth), "water", collide=False)
    _shape(link, _pose((0, 0, (h_in - t) / 2)), _cylinder(c.outer_radius, h_in + t), None)
    _inertial(link, *c.mass_properties())


def _sensor_link(robot: ET.Element, name: str) -> None:
    link = ET.SubElement(robot, "link", name=name)
    _shape(link, _pose((0, 0, 0.001)), _cylinder(0.006, 0.002), "sensor", collide=False)
    _marker_inertial(link)


def _joint(robot: ET.Element, name: str, kind: str, parent: str, child: str, origin: np.ndarray,
           spec: ArmSpec | None = None, index: int = 0) -> None:
    j = ET.SubElement(robot, "joint", name=name, type=kind)
    _origin(j, origin)
    ET.SubElement(j, "parent", link=parent)
    ET.SubElement(j, "child", link=child)
    if kind == "revolute" and spec is not None:
        lim = spec.joints[index]
        ET.SubElement(j, "axis", xyz="0 0 1")
        ET.SubElement(j, "limit", lower=_num(lim.lower), upper=_num(lim.upper), effort=_num(lim.max_effort),
                      velocity=_num(lim.max_velocity))


@functools.lru_cache(maxsize=32)
def arm_urdf(container: ContainerGeometry = DEFAULT_CONTAINER, spec: ArmSpec = UR5E) -> str:
    """The URDF XML text of `spec` with `container` bolted to its flange; raises ValueError over payload.
    Remembered per (frozen) geometry: a run asks for it twice (the world, the run folder's copy), a campaign's
    worker for every run."""
    if container.total_mass > spec.payload:
        raise ValueError(f"container with water weighs {container.total_mass:.3f} kg: must be <= the "
                         f"{spec.name} payload {spec.payload} kg")
    robot = ET.Element("robot", name=f"{spec.name}_water_tank")
    robot.append(ET.Comment(" generated by robots/arm/urdf.py from the DH table and a ContainerGeometry; "
                            "do not edit "))
    _base_link(robot, spec)
    for i in range(6):
        _arm_link(robot, spec, i)
    flange = ET.SubElement(robot, "link", name="flange")
    _shape(flange, _pose((0, 0, -_FLANGE_THICKNESS / 2)), _cylinder(_FLANGE_RADIUS, _FLANGE_THICKNESS), "joint")
    _marker_inertial(flange)
    _container_link(robot, container)
    for name in SENSOR_FRAMES:
        _sensor_link(robot, name)

    parent, origin = "base_link", np.eye(4)
    for i, lim in enumerate(spec.joints):
        child = spec.links[i].name
        _joint(robot, lim.name, "revolute", parent, child, origin, spec, i)
        parent, origin = child, _dh_fixed(spec.dh[i])
    _joint(robot, "flange_joint", "fixed", parent, "flange", origin)
    _joint(robot, "container_joint", "fixed", "flange", "container", container.flange_to_container())
    for k, name in enumerate(SENSOR_FRAMES, start=1):
        _joint(robot, f"{name}_joint", "fixed", "container", name, container.container_to_sensor(k))
    ET.indent(robot)
    return '<?xml version="1.0"?>\n' + ET.tostring(robot, encoding="unicode") + "\n"


def write_arm_urdf(path: str | Path, container: ContainerGeometry = DEFAULT_CONTAINER,
                   spec: ArmSpec = UR5E) -> Path:
    """Write `arm_urdf(container, spec)` to `path` (parents created) and return the path."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(arm_urdf(container, spec), encoding="utf-8")
    return path


if __name__ == "__main__":
    print(write_arm_urdf(DEFAULT_URDF_PATH))
