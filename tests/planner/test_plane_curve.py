"""The paper's polyline with its corners restored as tangent arcs: same ends, C1, the arcs' total
length."""

from __future__ import annotations

import math

import numpy as np
import pytest

from planner.curves.plane import ArcPolyline

LENGTHS, ANGLES = [0.103, 0.014, 0.016, 0.044], [1.221, 1.954, 0.139, 0.872]


def test_arcs_keep_the_polyline_s_ends_and_total_the_given_length() -> None:
    c = ArcPolyline.build(LENGTHS, ANGLES, 0.005)
    end = sum(
        ln * np.array([math.cos(a), math.sin(a)]) for ln, a in zip(LENGTHS, ANGLES, strict=True)
    )
    s = np.linspace(0.0, c.length, 40001)
    x, d1, d2 = c.geometry(s)
    assert x[-1] == pytest.approx(end, abs=1e-12)
    turn = sum(abs(b - a) for a, b in zip(ANGLES, ANGLES[1:], strict=False))
    assert c.radius == pytest.approx(
        0.005 / turn, rel=1e-12
    )  # ~1.52 mm: 5 mm of arc over the turns
    arc_len = sum(pc[2] for pc in c.pieces if pc[0] == "arc")
    assert arc_len == pytest.approx(0.005, rel=1e-12)
    # unit speed, continuous position and tangent (chord lengths sum to the arclength)
    assert np.allclose(np.linalg.norm(d1, axis=1), 1.0, atol=1e-12)
    assert np.sum(np.linalg.norm(np.diff(x, axis=0), axis=1)) == pytest.approx(c.length, rel=1e-8)
    assert np.max(np.linalg.norm(np.diff(d1, axis=0), axis=1)) < 2 * (s[1] - s[0]) / c.radius
    # curvature 1/r on the arcs, 0 on the lines
    k = np.linalg.norm(d2, axis=1)
    assert set(np.round(k * c.radius, 9)) <= {0.0, 1.0}


def test_derivatives_are_those_of_the_position() -> None:
    c = ArcPolyline.build(LENGTHS, ANGLES, 0.005)
    s = np.linspace(0.001, c.length - 0.001, 997)
    eps = 1e-7
    x0, d1, _ = c.geometry(s)
    xp, _, _ = c.geometry(s + eps)
    xm, _, _ = c.geometry(s - eps)
    assert np.allclose((xp - xm) / (2 * eps), d1, atol=1e-6)


def test_arcs_longer_than_their_segments_are_refused() -> None:
    with pytest.raises(ValueError, match="arcs longer than the segments"):
        ArcPolyline.build(LENGTHS, ANGLES, 0.05)
