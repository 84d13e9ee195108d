"""URDF of the 4-UPU with its ladle, generated from the geometry: a tree whose other legs close at
load time.

URDF cannot express closed loops, so the tree is base -> leg 1 (r1 about Y, r2 about x, p along -z,
r4 about x, r5 about Y) -> platform -> ladle -> melt, and legs 2-4 are complete five-joint chains
hanging from the base whose last link (leg{i}_l5, at the platform U centre, carrying the platform's
orientation) is fixed rigidly to the platform by a weld of the physics engine (robots/upu/model.py).
Every inertial frame sits at its link origin (rpy 0) except where `INERTIAL_OFFSET` says, so
constraint frames are plain geometry. robots/upu/upu_ladle.urdf is this module's output;
tests/robots/physics/test_upu_pybullet.py checks that they are equal.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from robots.upu.geometry import GEOMETRY, STROKE, UpuGeometry
from robots.upu.ladle import LADLE, Ladle

URDF_PATH = Path(__file__).resolve().with_name("upu_ladle.urdf")
LEG_LINKS = ("l1", "l2", "l3", "l4", "l5")
LEG_JOINTS = ("r1", "r2", "p", "r4", "r5")
TUBE = 0.40  # length of the outer tube and of the inner rod (m): visual only
LINK_MASS = {"l1": 2.0, "l2": 12.0, "l3": 8.0, "l4": 2.0, "l5": 2.0}
# Rotational inertia of the U-joint crosses (kg m^2): a solver-conditioning choice, not a measured
# part. PyBullet's sequential-impulse solver closes the loops through these links; with a true
# ~0.002 kg m^2 against the ~30 kg m^2 of platform + ladle the loops' rotational rows go soft and
# the platform strays 18 mm from the IK pose on the demo path (rotation about x, amplified ~5x into
# oy by the small M - m). 1 kg m^2 keeps it below 0.3 mm.
CROSS_INERTIA = 1.0
PLATFORM_MASS = 60.0
PASSIVE_LIMIT = 3.0  # rad: passive U joints are never near this in the workspace


def _v(x: np.ndarray | tuple | list) -> str:
    return " ".join(f"{float(c):.9g}" for c in x)


def _inertial(mass: float, ixx: float, iyy: float, izz: float, xyz=(0.0, 0.0, 0.0)) -> str:
    return (
        f'    <inertial><origin xyz="{_v(xyz)}" rpy="0 0 0"/><mass value="{mass:.9g}"/>'
        f'<inertia ixx="{ixx:.9g}" ixy="0" ixz="0" iyy="{iyy:.9g}" iyz="0" '
        f'izz="{izz:.9g}"/></inertial>\n'
    )


def _cyl_inertia(mass: float, r: float, h: float) -> tuple[float, float, float]:
    side = mass * (3 * r**2 + h**2) / 12
    return side, side, mass * r**2 / 2


def _visual(
    geom: str, xyz=(0.0, 0.0, 0.0), rgba: str = "0.6 0.6 0.6 1", rpy=(0.0, 0.0, 0.0)
) -> str:
    return (
        f'    <visual><origin xyz="{_v(xyz)}" rpy="{_v(rpy)}"/><geometry>{geom}</geometry>'
        f'<material name="rgba_{rgba.replace(" ", "_")}"><color '
        f'rgba="{rgba}"/></material></visual>\n'
    )


def _link(name: str, body: str) -> str:
    return f'  <link name="{name}">\n{body}  </link>\n'


def _joint(
    name: str,
    kind: str,
    parent: str,
    child: str,
    xyz=(0.0, 0.0, 0.0),
    axis=None,
    limit: tuple[float, float] | None = None,
) -> str:
    s = (
        f'  <joint name="{name}" type="{kind}">\n    <parent link="{parent}"/><child '
        f'link="{child}"/>\n'
    )
    s += f'    <origin xyz="{_v(xyz)}" rpy="0 0 0"/>\n'
    if axis is not None:
        s += f'    <axis xyz="{_v(axis)}"/>\n'
    if limit is not None:
        s += (
            f'    <limit lower="{limit[0]:.9g}" upper="{limit[1]:.9g}" effort="1e6" '
            'velocity="10"/>\n'
        )
        s += '    <dynamics damping="0" friction="0"/>\n'
    return s + "  </joint>\n"


def _leg_links(i: int) -> str:
    out = []
    for ln in LEG_LINKS:
        mass = LINK_MASS[ln]
        if ln == "l2":  # outer tube, hanging from the base U centre
            I = _cyl_inertia(mass, 0.04, TUBE)
            body = _inertial(mass, *I, xyz=(0, 0, -TUBE / 2))
            body += _visual(
                f'<cylinder radius="0.04" length="{TUBE}"/>', (0, 0, -TUBE / 2), "0.25 0.35 0.6 1"
            )
        elif ln == "l3":  # inner rod, reaching up from the platform U centre
            I = _cyl_inertia(mass, 0.025, TUBE)
            body = _inertial(mass, *I, xyz=(0, 0, TUBE / 2))
            body += _visual(
                f'<cylinder radius="0.025" length="{TUBE}"/>', (0, 0, TUBE / 2), "0.75 0.75 0.8 1"
            )
        else:  # U-joint crosses
            body = _inertial(mass, CROSS_INERTIA, CROSS_INERTIA, CROSS_INERTIA)
            body += _visual('<sphere radius="0.035"/>', rgba="0.9 0.6 0.1 1")
        out.append(_link(f"leg{i}_{ln}", body))
    return "".join(out)


def _leg_joints(i: int, geo: UpuGeometry) -> str:
    base = geo.base_points[i - 1]
    stroke = STROKE[f"leg{i}_p"]
    r1_limit = (
        (STROKE["leg4_r1"].lo, STROKE["leg4_r1"].hi) if i == 4 else (-PASSIVE_LIMIT, PASSIVE_LIMIT)
    )
    names = [f"leg{i}_{ln}" for ln in LEG_LINKS]
    s = _joint(f"leg{i}_r1", "revolute", "base", names[0], base, (0, 1, 0), r1_limit)
    s += _joint(
        f"leg{i}_r2",
        "revolute",
        names[0],
        names[1],
        axis=(1, 0, 0),
        limit=(-PASSIVE_LIMIT, PASSIVE_LIMIT),
    )
    s += _joint(
        f"leg{i}_p", "prismatic", names[1], names[2], axis=(0, 0, -1), limit=(stroke.lo, stroke.hi)
    )
    s += _joint(
        f"leg{i}_r4",
        "revolute",
        names[2],
        names[3],
        axis=(1, 0, 0),
        limit=(-PASSIVE_LIMIT, PASSIVE_LIMIT),
    )
    s += _joint(
        f"leg{i}_r5",
        "revolute",
        names[3],
        names[4],
        axis=(0, 1, 0),
        limit=(-PASSIVE_LIMIT, PASSIVE_LIMIT),
    )
    return s


def _bar(p: np.ndarray, q: np.ndarray, rgba: str, w: float = 0.05) -> str:
    mid, d = (p + q) / 2, q - p
    size = (abs(d[0]) + w, abs(d[1]) + w, w)
    return _visual(f'<box size="{_v(size)}"/>', mid, rgba)


def _platforms(geo: UpuGeometry) -> tuple[str, str]:
    A, B, C, D = geo.base_points
    a, b, c, d = geo.platform_points
    base = _inertial(500.0, 50.0, 50.0, 50.0)
    base += "".join(_bar(p, q, "0.3 0.3 0.3 1", 0.08) for p, q in ((A, B), (B, C), (C, D), (D, A)))
    plat = _inertial(PLATFORM_MASS, 2.0, 2.0, 3.0)
    plat += "".join(_bar(p, q, "0.2 0.5 0.3 1") for p, q in ((a, b), (b, c), (c, d), (d, a)))
    return _link("base", base), _link("platform", plat)


def _ladle_links(ladle: Ladle) -> str:
    r_out = ladle.top_diameter / 2 + ladle.wall
    h_out = ladle.height + ladle.wall
    axis_xy = ladle.cavity_bottom
    centre = axis_xy + np.array([0.0, 0.0, ladle.height / 2 - ladle.wall / 2])
    shell = _inertial(ladle.shell_mass, *_cyl_inertia(ladle.shell_mass, r_out, h_out), xyz=centre)
    shell += _visual(
        f'<cylinder radius="{r_out:.6g}" length="{h_out:.6g}"/>', centre, "0.35 0.2 0.15 0.5"
    )
    melt_centre = axis_xy + np.array([0.0, 0.0, ladle.fill_depth / 2])
    I = _cyl_inertia(ladle.melt_mass, ladle.mean_radius, ladle.fill_depth)
    melt = _inertial(ladle.melt_mass, *I, xyz=ladle.o_g)
    melt += _visual(
        f'<cylinder radius="{ladle.mean_radius:.6g}" length="{ladle.fill_depth:.6g}"/>',
        melt_centre,
        "1.0 0.45 0.05 1",
    )
    return _link("ladle", shell) + _link("melt", melt)


def urdf_text(geo: UpuGeometry = GEOMETRY, ladle: Ladle = LADLE) -> str:
    """The whole URDF as a string (deterministic, so the shipped file can be compared with it)."""
    base, plat = _platforms(geo)
    body = [base]
    for i in range(1, 5):
        body.append(_leg_links(i))
        body.append(_leg_joints(i, geo))
    body.append(plat)
    body.append(_joint("platform_mount", "fixed", "leg1_l5", "platform", -geo.platform_points[0]))
    body.append(_ladle_links(ladle))
    body.append(_joint("ladle_mount", "fixed", "platform", "ladle"))
    body.append(_joint("melt_mount", "fixed", "ladle", "melt"))
    head = (
        '<?xml version="1.0"?>\n<!-- Generated by robots/upu/urdf.py: do not edit. 4-UPU pouring '
        "mechanism "
        "(tree; legs 2-4 close on the platform by rigid constraints at load time). SI units. -->\n"
    )
    return head + '<robot name="upu_ladle">\n' + "".join(body) + "</robot>\n"


def write_urdf(path: Path = URDF_PATH) -> Path:
    """Regenerate the shipped URDF."""
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(urdf_text())
    return path


if __name__ == "__main__":  # pragma: no cover
    print(write_urdf())
