"""Path -> Trajectory timing (planner/path/timing.py): the chain rule is consistent with finite
differences, the ladle ends at rest on the goal, the tilt follows the path's, and the peak path
acceleration is the one asked."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from planner.path.timing import arc_profile, time_path

R = 0.30  # m: the test path is an arc of this radius
LENGTH = 0.20  # m
A_PEAK = 0.5  # m/s^2
DT = 1e-3


def arc_path(n: int = 201) -> SimpleNamespace:
    """An arc at 1 mm spacing with the tilt falling 20 -> 10 deg in the planner's 0.1 deg steps."""
    s = np.linspace(0.0, LENGTH, n)
    th = s / R
    xz = np.column_stack([-0.14 + R * np.sin(th), -0.69 + R * (1 - np.cos(th))])
    tilt = np.radians(np.round(np.linspace(20.0, 10.0, n) * 10) / 10)
    return SimpleNamespace(xz=xz, tilt=tilt, s=s)


@pytest.fixture(scope="module", params=["paper_piecewise_corrected", "quintic"])
def timed(request):
    return request.param, time_path(
        arc_path(),
        peak_acceleration=A_PEAK,
        dt=DT,
        duration=3.0,
        start_delay=0.2,
        method=request.param,
    )


def test_velocity_and_acceleration_are_the_derivatives(timed) -> None:
    _, tr = timed
    vf = np.gradient(tr.position, tr.t, axis=0)
    af = np.gradient(tr.velocity, tr.t, axis=0)
    inner = slice(2, -2)
    assert np.max(np.abs(vf - tr.velocity)[inner]) < 1e-5  # m/s, against a peak of ~0.2 m/s
    assert np.max(np.abs(af - tr.acceleration)[inner]) < 5e-3  # m/s^2, against a peak of ~0.5 m/s^2
    gf = np.gradient(tr.tilt, tr.t)
    assert np.max(np.abs(gf - tr.tilt_rate)[inner]) < 1e-4  # rad/s
    assert np.all(tr.position[:, 1] == 0.0)  # the mechanism's XZ plane, y = 0


def test_starts_and_ends_at_rest_on_the_path_ends(timed) -> None:
    _, tr = timed
    p = arc_path()
    before, after = tr.t < tr.motion_start, tr.t >= tr.arrival
    assert before.any() and after.any()
    assert np.allclose(tr.position[before][:, [0, 2]], p.xz[0], atol=1e-9)
    assert np.allclose(tr.position[after][:, [0, 2]], p.xz[-1], atol=1e-6)  # the goal to 1 um
    for arr in (tr.velocity, tr.acceleration):
        assert np.all(arr[before] == 0.0) and np.all(arr[after] == 0.0)
    # the speed along the path never reverses: the ladle does not back up
    along = np.einsum("ij,ij->i", tr.velocity[1:], np.diff(tr.position, axis=0))
    assert along.min() > -1e-12


def test_peak_path_acceleration_and_duration(timed) -> None:
    method, tr = timed
    speed = np.linalg.norm(tr.velocity, axis=1)
    tangential = np.gradient(speed, tr.t)
    assert np.max(np.abs(tangential)) == pytest.approx(A_PEAK, rel=0.01)
    assert tr.arrival - tr.motion_start == pytest.approx(
        arc_profile(LENGTH, A_PEAK, method).duration, rel=1e-12
    )
    # on an arc the normal acceleration is v^2 / R
    moving = speed > 0.3 * speed.max()
    normal = np.sqrt(np.maximum(np.sum(tr.acceleration**2, axis=1) - tangential**2, 0.0))
    assert np.allclose(normal[moving], speed[moving] ** 2 / R, rtol=0.02)


def test_tilt_follows_the_paths_tilt(timed) -> None:
    _, tr = timed
    p = arc_path()
    speed = np.linalg.norm(tr.velocity, axis=1)
    s = np.concatenate(
        [[0.0], np.cumsum(0.5 * (speed[1:] + speed[:-1]) * DT)]
    )  # arc length travelled
    assert s[-1] == pytest.approx(LENGTH, rel=1e-4)
    want = np.interp(s, p.s, p.tilt)
    assert np.max(np.abs(tr.tilt - want)) < math.radians(
        0.15
    )  # 0.1 deg steps fitted by a quintic in s
    assert tr.tilt[0] == pytest.approx(math.radians(20.0), abs=math.radians(0.1))
    assert tr.tilt[-1] == pytest.approx(math.radians(10.0), abs=math.radians(0.1))
    assert np.all(tr.tilt_rate[tr.t >= tr.arrival] == 0.0)


def test_refuses_a_duration_too_short_and_unknown_methods() -> None:
    with pytest.raises(ValueError, match="needs start delay"):
        time_path(arc_path(), peak_acceleration=A_PEAK, dt=DT, duration=0.5)
    with pytest.raises(ValueError, match="timing"):
        arc_profile(LENGTH, A_PEAK, "min_time")
