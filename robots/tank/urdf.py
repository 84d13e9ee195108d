"""The sensorised water tank as URDF links, for whichever robot carries it: the container
(acrylic bottom and wall, the water's mass and inertia) and the two bottom-mounted level sensors
(frames in robots/tank/container.py), fixed to a mounting link of the robot (the arm's flange,
the stage's carriage)."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

from robots.tank.container import SENSOR_FRAMES, ContainerGeometry
from robots.urdf_xml import box, cylinder, inertial, joint, marker_inertial, pose, shape

_WALL_SEGMENTS = 24


def container_link(robot: ET.Element, c: ContainerGeometry) -> None:
    """Acrylic bottom disc and a ring of wall boxes (visual), one cylinder (collision), water
    (visual + mass)."""
    link = ET.SubElement(robot, "link", name="container")
    t, h_in = c.wall_thickness, c.inner_height
    shape(link, pose((0, 0, -t / 2)), cylinder(c.outer_radius, t), "acrylic", collide=False)
    chord = (
        2 * c.outer_radius * math.tan(math.pi / _WALL_SEGMENTS)
    )  # boxes overlap at the outer edge: no gaps
    r_mid = c.inner_radius + t / 2
    for k in range(_WALL_SEGMENTS):
        th = 2 * math.pi * k / _WALL_SEGMENTS
        shape(
            link,
            pose((r_mid * math.cos(th), r_mid * math.sin(th), h_in / 2), (0, 0, th)),
            box((t, chord, h_in)),
            "acrylic",
            collide=False,
        )
    shape(
        link,
        pose((0, 0, c.fill_depth / 2)),
        cylinder(c.inner_radius, c.fill_depth),
        "water",
        collide=False,
    )
    shape(link, pose((0, 0, (h_in - t) / 2)), cylinder(c.outer_radius, h_in + t), None)
    inertial(link, *c.mass_properties())


def sensor_link(robot: ET.Element, name: str) -> None:
    link = ET.SubElement(robot, "link", name=name)
    shape(link, pose((0, 0, 0.001)), cylinder(0.006, 0.002), "sensor", collide=False)
    marker_inertial(link)


def tank_links(robot: ET.Element, c: ContainerGeometry) -> None:
    """The container link and its two sensor links (written where the robot's own links end)."""
    container_link(robot, c)
    for name in SENSOR_FRAMES:
        sensor_link(robot, name)


def tank_joints(robot: ET.Element, c: ContainerGeometry, mount: str) -> None:
    """The container bolted to `mount`'s frame (its base on the mounting face), the sensors to
    the container."""
    joint(robot, "container_joint", "fixed", mount, "container", c.flange_to_container())
    for k, name in enumerate(SENSOR_FRAMES, start=1):
        joint(robot, f"{name}_joint", "fixed", "container", name, c.container_to_sensor(k))
