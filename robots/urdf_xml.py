"""URDF XML written from numbers: origins, primitive shapes, inertials, joints, shared by the
generated robots (robots/arm/urdf.py, robots/stage/urdf.py) and the carried tank
(robots/tank/urdf.py). Numbers are printed with 12 significant digits, so a regenerated file is
byte for byte the shipped one."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

import numpy as np

MARKER_MASS = (
    1e-3  # kg: frame-only links need a valid mass for an engine; 1 g is below every tolerance here
)

COLOURS = {
    "arm": (0.70, 0.72, 0.75, 1.0),
    "joint": (0.20, 0.45, 0.75, 1.0),
    "acrylic": (0.85, 0.90, 0.95, 0.35),
    "water": (0.15, 0.40, 0.90, 0.55),
    "sensor": (0.90, 0.20, 0.15, 1.0),
}


def num(v: float) -> str:
    s = f"{v:.12g}"
    return "0" if s == "-0" else s


def vec(v) -> str:
    return " ".join(num(float(x)) for x in v)


def rpy_from_matrix(r: np.ndarray) -> tuple[float, float, float]:
    """URDF roll-pitch-yaw (R = Rz(yaw) Ry(pitch) Rx(roll)) of a rotation matrix."""
    pitch = math.atan2(-r[2, 0], math.hypot(r[0, 0], r[1, 0]))
    if math.cos(pitch) < 1e-9:  # gimbal lock: put all of the remaining rotation into yaw
        return 0.0, pitch, math.atan2(-r[0, 1], r[1, 1])
    return math.atan2(r[2, 1], r[2, 2]), pitch, math.atan2(r[1, 0], r[0, 0])


def origin(parent: ET.Element, t: np.ndarray) -> None:
    ET.SubElement(parent, "origin", xyz=vec(t[:3, 3]), rpy=vec(rpy_from_matrix(t[:3, :3])))


def pose(xyz, rpy=(0.0, 0.0, 0.0)) -> np.ndarray:
    (r, p, y) = rpy
    rx = np.array([[1, 0, 0], [0, math.cos(r), -math.sin(r)], [0, math.sin(r), math.cos(r)]])
    ry = np.array([[math.cos(p), 0, math.sin(p)], [0, 1, 0], [-math.sin(p), 0, math.cos(p)]])
    rz = np.array([[math.cos(y), -math.sin(y), 0], [math.sin(y), math.cos(y), 0], [0, 0, 1]])
    t = np.eye(4)
    t[:3, :3], t[:3, 3] = rz @ ry @ rx, xyz
    return t


def shape(
    link: ET.Element,
    t: np.ndarray,
    geometry: tuple[str, dict[str, str]],
    colour: str | None,
    collide: bool = True,
) -> None:
    """A visual (coloured) and, if `collide`, an identical collision element; colour None:
    collision only."""
    kinds = (["visual"] if colour else []) + (["collision"] if collide else [])
    for kind in kinds:
        el = ET.SubElement(link, kind)
        origin(el, t)
        ET.SubElement(ET.SubElement(el, "geometry"), geometry[0], **geometry[1])
        if kind == "visual":
            ET.SubElement(
                ET.SubElement(el, "material", name=colour), "color", rgba=vec(COLOURS[colour])
            )


def cylinder(radius: float, length: float) -> tuple[str, dict[str, str]]:
    return "cylinder", {"radius": num(radius), "length": num(length)}


def box(size) -> tuple[str, dict[str, str]]:
    return "box", {"size": vec(size)}


def inertial(link: ET.Element, mass: float, com: np.ndarray, tensor: np.ndarray) -> None:
    el = ET.SubElement(link, "inertial")
    ET.SubElement(el, "origin", xyz=vec(com), rpy="0 0 0")
    ET.SubElement(el, "mass", value=num(mass))
    ET.SubElement(
        el,
        "inertia",
        ixx=num(tensor[0, 0]),
        ixy=num(tensor[0, 1]),
        ixz=num(tensor[0, 2]),
        iyy=num(tensor[1, 1]),
        iyz=num(tensor[1, 2]),
        izz=num(tensor[2, 2]),
    )


def marker_inertial(link: ET.Element) -> None:
    """A 1 g solid sphere of 1 cm radius: valid and negligible."""
    inertial(link, MARKER_MASS, np.zeros(3), np.eye(3) * 0.4 * MARKER_MASS * 0.01**2)


def joint(
    robot: ET.Element,
    name: str,
    kind: str,
    parent: str,
    child: str,
    origin_t: np.ndarray,
    limits: tuple[float, float, float, float] | None = None,
    axis: str = "0 0 1",
) -> None:
    """A joint; `limits` (lower, upper, effort, velocity) for a revolute or prismatic one, along
    `axis`."""
    j = ET.SubElement(robot, "joint", name=name, type=kind)
    origin(j, origin_t)
    ET.SubElement(j, "parent", link=parent)
    ET.SubElement(j, "child", link=child)
    if kind in ("revolute", "prismatic") and limits is not None:
        lower, upper, effort, velocity = limits
        ET.SubElement(j, "axis", xyz=axis)
        ET.SubElement(
            j,
            "limit",
            lower=num(lower),
            upper=num(upper),
            effort=num(effort),
            velocity=num(velocity),
        )


def document(robot: ET.Element) -> str:
    """The URDF text of `robot`, indented, with its XML declaration."""
    ET.indent(robot)
    return '<?xml version="1.0"?>\n' + ET.tostring(robot, encoding="unicode") + "\n"
