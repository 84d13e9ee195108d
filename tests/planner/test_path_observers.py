"""Observers and cup geometry: mathematical facts on synthetic shapes of known answer."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from planner.path.cup import clearance, nearest_edge_point
from planner.path.layout import DEG, MM, PAPER_CASE, TILT_STEP, Cup, PlaneBand
from planner.path.observers import angle_observer, crossings, distance_observer, tilt_levels
from planner.path.singular import plane_band

SQUARE = Cup(np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]), source="unit square")


def test_nearest_edge_point_of_a_square():
    pts = np.array([[2.0, 0.5], [-1.0, -1.0], [0.5, 0.9], [0.5, 3.0]])
    q, d = nearest_edge_point(pts, SQUARE)
    np.testing.assert_allclose(q, [[1.0, 0.5], [0.0, 0.0], [0.5, 1.0], [0.5, 1.0]])
    np.testing.assert_allclose(d, [1.0, np.sqrt(2), 0.1, 2.0])
    np.testing.assert_allclose(clearance(pts, SQUARE), [1.0, np.sqrt(2), -0.1, 2.0])


def test_cup_must_be_convex_counter_clockwise():
    with pytest.raises(ValueError, match="convex"):
        Cup(SQUARE.vertices[::-1])


@settings(max_examples=60, deadline=None)
@given(st.floats(-3, 4), st.floats(-3, 4))
@example(0.0, 0.75)  # on an edge
@example(0.0, 8.3e-59)  # on an edge, next to a vertex
def test_distance_observer_reaches_r_in_whole_steps_along_the_ray(x, z):
    r, step = 0.7, 0.01
    p = np.array([[x, z]])
    out = distance_observer(p, SQUARE, r, step, None)
    q0, d0 = nearest_edge_point(p, SQUARE)
    q1, d1 = nearest_edge_point(out, SQUARE)
    assert d1[0] >= r - 1e-12 and clearance(out, SQUARE)[0] > 0
    if d0[0] >= r and clearance(p, SQUARE)[0] > 0:
        assert np.array_equal(out, p)  # feasible points are left bit for bit
    elif clearance(p, SQUARE)[0] > 0:
        np.testing.assert_allclose(
            q1, q0, atol=1e-9
        )  # pushed along the ray from its nearest edge point
        k = (d1[0] - d0[0]) / step
        assert (
            abs(k - round(k)) < 1e-6 and d1[0] - r < step + 1e-12
        )  # whole steps, the fewest that suffice


def test_distance_observer_rounds_outward_to_the_grid():
    case = PAPER_CASE
    corner = case.cup.vertices[0]
    rng = np.random.default_rng(3)
    ang = rng.uniform(np.pi / 2, np.pi, 200)
    rad = rng.uniform(0.3, case.r, 200)
    p = corner + rad[:, None] * np.column_stack([np.cos(ang), np.sin(ang)])
    out = distance_observer(p, case.cup, case.r, MM, MM)
    assert np.all(nearest_edge_point(out, case.cup)[1] >= case.r)
    assert np.allclose(out / MM, np.round(out / MM), atol=1e-9)


def test_tilt_levels_are_the_0p1_degree_grid_below_gamma0():
    lv = tilt_levels(20 * DEG, -28 * DEG, TILT_STEP)
    assert len(lv) == 481 and lv[0] == 20 * DEG and abs(lv[-1] + 28 * DEG) < 1e-12
    with pytest.raises(ValueError, match="gamma_min"):
        tilt_levels(0.0, 0.1, TILT_STEP)


def _paper_search(pred, x, z, g, g0, gmin, step):
    """The paper's loop of sec. 3.2, literally: step up (<= gamma0) and down (>= gamma_min)
    together."""
    if not pred(x, z, g):
        return g
    up = down = g
    for _ in range(10_000):
        up, down = up - step * 0 + step, down - step
        if up <= g0 + 1e-12 and not pred(x, z, up):
            return up
        if down >= gmin - 1e-12 and not pred(x, z, down):
            return down
        if up > g0 and down < gmin:
            return None
    return None


def test_angle_observer_takes_the_nearest_clear_tilt_like_the_paper_loop():
    band = PlaneBand(a=0.4, b=-0.3, c=0.1, half_width=3 * DEG)
    pred = plane_band(band)
    g0 = 20 * DEG
    lv = tilt_levels(g0, -28 * DEG, TILT_STEP)
    rng = np.random.default_rng(7)
    pts = np.column_stack([rng.uniform(-0.15, -0.05, 40), rng.uniform(-0.8, -0.45, 40)])
    pts[0] = [-0.2, 0.8]  # a start clear at gamma0
    assert not pred(pts[0, 0], pts[0, 1], g0)
    lvl, bad = angle_observer(pts[None], pred, lv)
    g = g0
    for j in range(1, len(pts)):
        want = _paper_search(pred, pts[j, 0], pts[j, 1], g, g0, -28 * DEG, TILT_STEP)
        if want is None:
            assert bad[0, j]
        else:
            g = want
            assert abs(lv[lvl[0, j]] - g) < 1e-9
    tilt = lv[lvl[0]]
    assert not np.any(pred(pts[:, 0], pts[:, 1], tilt)[~bad[0]]) and np.all(tilt <= g0)


def test_angle_observer_follows_a_face_from_below():
    """gamma_s falls along x; a path at gamma0 below the face must end at the face's lower edge
    (on the grid)."""
    half = 2 * DEG
    band = PlaneBand(a=-1.0, b=0.0, c=24 * DEG, half_width=half)  # gamma_s = 24 deg - x rad/m
    pred = plane_band(band)
    g0 = 20 * DEG
    lv = tilt_levels(g0, -28 * DEG, TILT_STEP)
    x = np.linspace(0.0, 0.2, 400)
    lvl, bad = angle_observer(np.column_stack([x, np.zeros_like(x)])[None], pred, lv)
    tilt = lv[lvl[0]]
    assert not bad.any() and np.all(np.diff(tilt) <= 0)  # only ever lowered
    edge = 24 * DEG - x - half  # lower band edge
    below = edge < g0
    assert np.all(tilt[below] <= edge[below] + 1e-12) and np.all(
        edge[below] - tilt[below] < TILT_STEP + 1e-12
    )
    assert not crossings(np.column_stack([x, 0 * x]), lvl[0], pred, lv).any()


def test_a_jump_over_the_band_is_flagged_as_a_crossing():
    """From above the face, the nearest clear tilt is across it: points clear, the rotation
    between them not."""
    half = 2 * DEG
    pred = plane_band(PlaneBand(a=1.0, b=0.0, c=10 * DEG, half_width=half))  # gamma_s rises with x
    lv = tilt_levels(20 * DEG, -28 * DEG, TILT_STEP)
    x = np.linspace(0.0, 0.2, 200)
    pts = np.column_stack([x, 0 * x])
    lvl, bad = angle_observer(pts[None], pred, lv)
    assert not bad.any()
    assert crossings(pts, lvl[0], pred, lv).sum() == 1
