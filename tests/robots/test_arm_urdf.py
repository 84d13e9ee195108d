"""The generated URDF: shipped file up to date, a valid tree with datasheet limits and physical
inertias, and the same frames as our FK in an independent XML reading and in rerun's URDF loader."""

from __future__ import annotations

import dataclasses
import math
import warnings
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from rerun.urdf import UrdfTree

from robots.arm.kinematics import ArmKinematics
from robots.arm.ur5e import UR5E
from robots.arm.urdf import ARM_LINKS, DEFAULT_URDF_PATH, TOOL_LINKS, arm_urdf, write_arm_urdf
from robots.tank.container import DEFAULT_CONTAINER

KIN = ArmKinematics()
ROOT = ET.fromstring(arm_urdf())
Q = np.array(
    [
        [0.3, -1.2, 1.4, -1.0, 1.2, 0.5],
        [-2.0, -2.2, -0.8, 0.4, -1.9, 2.9],
        [5.0, 1.0, -3.0, -6.0, 0.2, 4.0],
    ]
)


def _rpy_matrix(r: float, p: float, y: float) -> np.ndarray:
    cr, sr, cp, sp, cy, sy = (
        math.cos(r),
        math.sin(r),
        math.cos(p),
        math.sin(p),
        math.cos(y),
        math.sin(y),
    )
    return (
        np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
        @ np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
        @ np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    )


def _transform(xyz, rpy) -> np.ndarray:
    t = np.eye(4)
    t[:3, :3], t[:3, 3] = _rpy_matrix(*rpy), xyz
    return t


def _floats(s: str) -> list[float]:
    return [float(v) for v in s.split()]


def _quat_matrix(x: float, y: float, z: float, w: float) -> np.ndarray:
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def test_shipped_file_is_the_generators_output():
    assert DEFAULT_URDF_PATH.read_text(encoding="utf-8") == arm_urdf(), (
        "regenerate with: python -m robots.arm.urdf"
    )


def test_write_arm_urdf(tmp_path):
    path = write_arm_urdf(tmp_path / "sub" / "arm.urdf")
    assert path.read_text(encoding="utf-8") == arm_urdf()


def test_links_and_joints_form_one_tree():
    links = [el.get("name") for el in ROOT.findall("link")]
    assert sorted(links) == sorted(ARM_LINKS + TOOL_LINKS) and len(set(links)) == len(links)
    parent_of = {}
    for j in ROOT.findall("joint"):
        parent, child = j.find("parent").get("link"), j.find("child").get("link")
        assert parent in links and child in links
        assert child not in parent_of, f"{child} has two parents"
        parent_of[child] = parent
    roots = set(links) - set(parent_of)
    assert roots == {"base_link"}
    for link in links:  # every link reaches the root without a cycle
        seen = set()
        while link != "base_link":
            assert link not in seen
            seen.add(link)
            link = parent_of[link]


def test_revolute_joints_carry_the_datasheet_limits():
    revolute = [j for j in ROOT.findall("joint") if j.get("type") == "revolute"]
    assert [j.get("name") for j in revolute] == list(UR5E.joint_names)
    for j, spec in zip(revolute, UR5E.joints, strict=True):
        lim = j.find("limit")
        assert _floats(j.find("axis").get("xyz")) == [0.0, 0.0, 1.0]
        assert float(lim.get("lower")) == pytest.approx(spec.lower, abs=1e-10)
        assert float(lim.get("upper")) == pytest.approx(spec.upper, abs=1e-10)
        assert float(lim.get("velocity")) == pytest.approx(math.pi, abs=1e-10)  # 180 deg/s
        assert float(lim.get("effort")) == spec.max_effort
    assert [float(j.find("limit").get("effort")) for j in revolute] == [150, 150, 150, 28, 28, 28]
    assert float(revolute[2].find("limit").get("upper")) == pytest.approx(
        math.pi, abs=1e-10
    )  # elbow +-180
    assert {j.get("type") for j in ROOT.findall("joint")} == {"revolute", "fixed"}


def test_every_inertia_is_physical_and_masses_are_urs():
    masses = {}
    for link in ROOT.findall("link"):
        el = link.find("inertial")
        assert el is not None, link.get("name")
        i = {k: float(v) for k, v in el.find("inertia").attrib.items()}
        tensor = np.array(
            [
                [i["ixx"], i["ixy"], i["ixz"]],
                [i["ixy"], i["iyy"], i["iyz"]],
                [i["ixz"], i["iyz"], i["izz"]],
            ]
        )
        ev = np.linalg.eigvalsh(tensor)
        assert ev[0] > 0, f"{link.get('name')}: not positive definite"
        assert ev[0] + ev[1] >= ev[2] * (1 - 1e-9), f"{link.get('name')}: triangle inequality"
        masses[link.get("name")] = float(el.find("mass").get("value"))
    assert [masses[n] for n in ARM_LINKS[1:]] == [3.761, 8.058, 2.846, 1.37, 1.3, 0.365]
    assert masses["container"] == pytest.approx(DEFAULT_CONTAINER.total_mass, rel=1e-10)


def test_inertials_sit_at_urs_centres_of_mass():
    links = {el.get("name"): el for el in ROOT.findall("link")}
    frames = KIN.fk_frames(Q[0])
    for i, li in enumerate(UR5E.links):
        # URDF link i+1 is DH frame i turned by q; UR's COM is given in DH frame i+1
        link_pose = frames[i] @ _transform([0, 0, 0], [0, 0, Q[0, i]])
        com_urdf = link_pose @ np.array(
            [*_floats(links[li.name].find("inertial/origin").get("xyz")), 1.0]
        )
        com_ur = frames[i + 1] @ np.array([*li.com, 1.0])
        np.testing.assert_allclose(com_urdf, com_ur, atol=1e-10)


def test_xml_joint_chain_equals_fk():
    joints = {j.find("child").get("link"): j for j in ROOT.findall("joint")}
    revolute_index = {n: k for k, n in enumerate(UR5E.joint_names)}

    def pose(link: str, q: np.ndarray) -> np.ndarray:
        if link == "base_link":
            return np.eye(4)
        j = joints[link]
        o = j.find("origin")
        t = pose(j.find("parent").get("link"), q) @ _transform(
            _floats(o.get("xyz")), _floats(o.get("rpy"))
        )
        if j.get("type") == "revolute":
            t = t @ _transform([0, 0, 0], [0, 0, q[revolute_index[j.get("name")]]])
        return t

    for q in Q:
        np.testing.assert_allclose(pose("flange", q), KIN.fk(q), atol=1e-10)
        np.testing.assert_allclose(
            pose("container", q), KIN.container_pose(q, DEFAULT_CONTAINER), atol=1e-10
        )
        sensors = KIN.sensor_poses(q, DEFAULT_CONTAINER)
        for k, name in enumerate(("level_sensor_1", "level_sensor_2")):
            np.testing.assert_allclose(pose(name, q), sensors[k], atol=1e-10)


def test_rerun_loads_it_with_the_limits_and_our_frames():
    tree = UrdfTree.from_file_path(DEFAULT_URDF_PATH)
    assert tree.root_link().name == "base_link"
    revolute = [j for j in tree.joints() if j.joint_type == "revolute"]
    assert [j.name for j in revolute] == list(UR5E.joint_names)
    for j, spec in zip(revolute, UR5E.joints, strict=True):
        assert (j.limit_lower, j.limit_upper) == pytest.approx((spec.lower, spec.upper), abs=1e-10)
        assert (j.limit_velocity, j.limit_effort) == pytest.approx(
            (spec.max_velocity, spec.max_effort), abs=1e-10
        )
    by_child = {j.child_link: j for j in tree.joints()}
    for q in Q:
        values = dict(zip(UR5E.joint_names, q, strict=True))
        link, chain = "level_sensor_2", np.eye(4)
        while link != "base_link":
            j = by_child[link]
            with warnings.catch_warnings():
                warnings.simplefilter("error")  # no clamping: every q here is within the limits
                tf = j.compute_transform(float(values.get(j.name, 0.0)))
            t = np.eye(4)
            t[:3, :3] = _quat_matrix(*tf.quaternion.as_arrow_array().to_pylist()[0])
            t[:3, 3] = tf.translation.as_arrow_array().to_pylist()[0]
            chain = t @ chain
            link = j.parent_link
        # rerun computes in float32: agreement to 1e-6
        np.testing.assert_allclose(chain, KIN.sensor_poses(q, DEFAULT_CONTAINER)[1], atol=1e-6)


def test_container_is_parametric_and_payload_checked():
    small = dataclasses.replace(DEFAULT_CONTAINER, wall_thickness=0.005, sensor_spacing=0.1)
    root = ET.fromstring(arm_urdf(small))
    origin = {j.get("name"): _floats(j.find("origin").get("xyz")) for j in root.findall("joint")}
    assert origin["container_joint"] == [0.0, 0.0, 0.005]
    assert origin["level_sensor_1_joint"] == [-0.05, 0.0, 0.0]
    assert origin["level_sensor_2_joint"] == [0.05, 0.0, 0.0]
    big = dataclasses.replace(
        DEFAULT_CONTAINER, inner_radius=0.15, inner_height=0.3, fill_depth=0.2
    )
    with pytest.raises(ValueError, match="payload"):
        arm_urdf(big)
