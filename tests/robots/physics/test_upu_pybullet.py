"""The closed-loop PyBullet model: shipped URDF is the generator's, tracking along a 10 s path,
3T1R mobility."""

from __future__ import annotations

import numpy as np
import pytest

from robots.upu.geometry import WORKSPACE
from robots.upu.sim_checks import mobility_probe, track_path
from robots.upu.urdf import URDF_PATH, urdf_text


def test_shipped_urdf_is_the_generator_output() -> None:
    assert URDF_PATH.read_text() == urdf_text(), "run `python -m robots.upu.urdf` to regenerate"


def test_actuators_at_1khz_keep_the_platform_on_the_ik_pose_along_10_s() -> None:
    tr = track_path(10.0, every=5)
    assert tr.steps == 10_000
    assert tr.position < 1e-3
    assert tr.gamma < np.radians(0.1)
    assert tr.off_axis < np.radians(0.1)
    assert tr.loop_position < 0.5e-3
    assert tr.loop_rotation < np.radians(0.1)


@pytest.fixture(scope="module")
def free_response() -> dict[str, np.ndarray]:
    return mobility_probe(WORKSPACE.centre)


def test_released_mechanism_moves_in_x_y_z_and_tilts_about_y_only(free_response) -> None:
    r = free_response
    for k, name in enumerate(("force_x", "force_y", "force_z")):
        assert abs(r[name][k]) > 3e-3, name  # 200 N for 0.2 s on ~700 kg: millimetres
    ry = r["torque_y"][4]
    assert ry > 0.05
    for name in ("torque_x", "torque_z"):  # the legs' constraint couples forbid these rotations
        assert np.max(np.abs(r[name][3:])) < 1e-4 * ry, name
        assert np.max(np.abs(r[name][:3])) < 1e-5, name
    for name in ("force_x", "force_y", "force_z", "torque_y"):
        assert abs(r[name][3]) < 1e-4 and abs(r[name][5]) < 1e-4, name


def test_actuated_mechanism_holds_against_every_push() -> None:
    r = mobility_probe(WORKSPACE.centre, actuated=True)
    for name, v in r.items():
        assert np.max(np.abs(v[:3])) < 1e-3 and np.max(np.abs(v[3:])) < 1e-3, name
