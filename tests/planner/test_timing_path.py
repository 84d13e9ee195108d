"""Corner splitting of a sampled path and the tilt carried by the path parameter."""

from __future__ import annotations

import math

import numpy as np
import pytest

from planner.curves.corners import split_at_corners
from planner.paper.profiles import piecewise_profile
from planner.profiles.tilt import TiltProfile, path_parameter, with_tilt
from planner.trajectory import polyline_trajectory

LENGTHS = (0.103, 0.014, 0.016, 0.044)
ANGLES = (1.221, 1.954, 0.139, 0.872)


def _rounded_polyline(radius: float, step: float = 2e-4) -> np.ndarray:
    """The water-tank polyline with every corner replaced by a tangent arc of `radius`, sampled
    every `step`."""
    corners = np.vstack(
        [
            [0.0, 0.0],
            np.cumsum(
                [[L * math.cos(a), L * math.sin(a)] for L, a in zip(LENGTHS, ANGLES, strict=True)],
                axis=0,
            ),
        ]
    )
    pts = [corners[0]]
    for k in range(1, len(corners) - 1):
        d_in = (corners[k] - corners[k - 1]) / np.linalg.norm(corners[k] - corners[k - 1])
        d_out = (corners[k + 1] - corners[k]) / np.linalg.norm(corners[k + 1] - corners[k])
        turn = math.atan2(d_in[0] * d_out[1] - d_in[1] * d_out[0], d_in @ d_out)
        cut = radius * math.tan(abs(turn) / 2)
        p0 = corners[k] - cut * d_in
        normal = np.array([-d_in[1], d_in[0]]) * math.copysign(1.0, turn)
        centre = p0 + radius * normal
        a0 = math.atan2(*(p0 - centre)[::-1])
        for th in np.linspace(0.0, turn, 12):
            pts.append(centre + radius * np.array([math.cos(a0 + th), math.sin(a0 + th)]))
    pts.append(corners[-1])
    dense = [pts[0]]
    for p, q in zip(pts[:-1], pts[1:], strict=True):
        n = max(1, int(np.linalg.norm(q - p) / step))
        dense += list(p + (q - p) * np.arange(1, n + 1)[:, None] / n)
    return np.array(dense)


def test_rounded_polyline_splits_back_into_its_four_segments() -> None:
    pts = _rounded_polyline(radius=0.0015)  # three arcs, together about 0.005 m like the paper's
    segs = split_at_corners(pts)
    assert len(segs) == 4
    assert [s.angle for s in segs] == pytest.approx(
        ANGLES, abs=1e-3
    )  # fitted lines, clear of the arcs
    assert [s.length for s in segs] == pytest.approx(
        LENGTHS, abs=1e-4
    )  # corners where the lines meet
    assert sum(s.length for s in segs) > np.sum(
        np.hypot(*np.diff(pts, axis=0).T)
    )  # arcs cut corners


def test_gentle_bends_below_the_threshold_stay_one_segment() -> None:
    x = np.linspace(0.0, 0.2, 400)
    pts = np.column_stack(
        [x, 0.02 * np.sin(x * 5.0) + 1e-5 * np.sin(x * 900)]
    )  # a 5.7 deg wobble and noise
    assert len(split_at_corners(pts, angle_threshold=math.radians(10))) == 1
    assert len(split_at_corners(pts, tol=1e-5, angle_threshold=math.radians(2))) > 1


def test_tilt_follows_the_path_and_rests_with_it() -> None:
    profs = [piecewise_profile(L, 1.0) for L in LENGTHS]
    traj = polyline_trajectory([0.0, 0.0, 0.0], ANGLES, profs, 1e-3, 5.0, 0.2)
    s_knots = np.linspace(0.0, sum(LENGTHS), 9)
    tilt = TiltProfile.fit(s_knots, 0.35 * (s_knots / sum(LENGTHS)) ** 2, degree=3)
    out = with_tilt(traj, tilt, profs)
    s, v, a = path_parameter(traj.t, profs, 0.2)
    assert out.tilt[-1] == pytest.approx(0.35, abs=1e-9) and out.tilt[0] == pytest.approx(
        0.0, abs=1e-9
    )
    assert np.allclose(np.gradient(out.tilt, traj.t), out.tilt_rate, atol=2e-3)
    assert np.all(out.tilt_rate[traj.t < 0.2] == 0.0) and abs(out.tilt_rate[-1]) < 1e-9
    with pytest.raises(ValueError, match="degree"):
        TiltProfile.fit([0.0, 1.0], [0.0, 1.0], degree=3)
