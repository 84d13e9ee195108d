"""The optimum baselines on cases with a known answer."""

from __future__ import annotations

import math

import numpy as np
import pytest

from planner.path.cup import clearance
from planner.path.lattice import lattice_optimum
from planner.path.layout import DEG, MM, PAPER_CASE, TILT_STEP, Cup, PathCase, PlaneBand
from planner.path.optimum import around_disk, shortest_around_cup
from planner.path.singular import never, plane_band


def test_around_disk_symmetric_closed_form():
    a, b, c, r = np.array([-2.0, 0.0]), np.array([2.0, 0.0]), np.zeros(2), 1.0
    p = around_disk(a, b, c, r)
    want = 2 * math.sqrt(3) + r * (
        math.pi - 2 * math.acos(0.5)
    )  # two tangents and the arc between them
    assert p.wraps and abs(p.length - want) < 1e-12
    seg = np.hypot(*np.diff(p.xz, axis=0).T)
    assert abs(seg.sum() - want) < 1e-6 and np.all(np.hypot(*(p.xz - c).T) >= r - 1e-12)
    np.testing.assert_array_equal(p.xz[[0, -1]], [a, b])


def test_around_disk_is_straight_when_the_segment_misses():
    p = around_disk(np.array([-2.0, 1.5]), np.array([2.0, 1.5]), np.zeros(2), 1.0)
    assert not p.wraps and p.length == 4.0


def _seg_dist(p: np.ndarray, q: np.ndarray, c: np.ndarray) -> np.ndarray:
    d = q - p
    t = np.clip(np.sum((c - p) * d, axis=-1) / np.sum(d * d, axis=-1), 0, 1)
    return np.hypot(*(p + t[..., None] * d - c).T)


def test_around_disk_beats_every_two_leg_detour():
    """Any path a -> v -> b whose legs clear the disk is no shorter than tangent-arc-tangent."""
    a, b, c, r = np.array([-1.5, -0.4]), np.array([1.2, -0.7]), np.zeros(2), 1.0
    p = around_disk(a, b, c, r)
    g = np.linspace(-3, 3, 301)
    v = np.stack(np.meshgrid(g, g), axis=-1).reshape(-1, 2)
    ok = (_seg_dist(np.broadcast_to(a, v.shape), v, c) >= r) & (
        _seg_dist(v, np.broadcast_to(b, v.shape), c) >= r
    )
    via = np.hypot(*(v - a).T) + np.hypot(*(b - v).T)
    assert ok.sum() > 100 and p.length <= via[ok].min() + 1e-12
    assert via[ok].min() < p.length * 1.02  # and the grid gets close to it


def test_around_disk_rejects_an_end_inside():
    with pytest.raises(ValueError, match="r = 1"):
        around_disk(np.array([0.5, 0.0]), np.array([2.0, 0.0]), np.zeros(2), 1.0)


def test_paper_case_optimum_is_certified_and_active():
    p = shortest_around_cup(PAPER_CASE)
    straight = float(np.hypot(*(PAPER_CASE.goal_xz - PAPER_CASE.start_xz)))
    assert p.certified and p.wraps and straight < p.length < straight * 1.01
    assert np.min(clearance(p.xz, PAPER_CASE.cup)) >= PAPER_CASE.r * (1 - 1e-9)


def test_lattice_is_exact_along_a_lattice_direction():
    case = PathCase(
        "free",
        (-0.140, -0.700),
        (-0.110, -0.640),
        20 * DEG,
        cup=Cup(np.array([[1.0, 1.0], [1.1, 1.0], [1.1, 1.1]])),
    )  # far away: no constraint
    lp = lattice_optimum(case, never, 1.0, h=MM, margin=5 * MM)
    assert abs(lp.length - math.hypot(0.030, 0.060)) < 1e-12 and lp.tilt_steps == 0


def test_lattice_brackets_the_analytic_disk_optimum():
    exact = shortest_around_cup(PAPER_CASE).length
    lp = lattice_optimum(PAPER_CASE, never, 1.0, h=5 * MM, margin=10 * MM)
    assert exact - 1e-6 <= lp.length <= exact * (1 + 0.0131)
    assert np.min(clearance(lp.xz, PAPER_CASE.cup)) >= PAPER_CASE.r


def test_lattice_delta0_finds_the_least_tilt_change():
    """gamma_s falls 8 deg along x between start and goal; from below the face the least total
    tilt change is gamma0 - (gamma_s(goal) - half), rounded up to the 0.1 deg grid; delta = 0
    must find exactly that."""
    half, g0 = 2 * DEG, 20 * DEG
    start, goal = (-0.140, -0.600), (-0.060, -0.600)
    a = -8 * DEG / 0.080
    c = (g0 + half + 1.05 * DEG) - a * start[
        0
    ]  # clear at the start; band edge off the 0.1 deg grid
    band = PlaneBand(a, 0.0, c, half)
    case = PathCase(
        "face", start, goal, g0, cup=Cup(np.array([[1.0, 1.0], [1.1, 1.0], [1.1, 1.1]])), band=band
    )
    lp = lattice_optimum(case, plane_band(band), 0.0, h=5 * MM, margin=5 * MM, span=12 * DEG)
    need = math.ceil(round((g0 - (a * goal[0] + c - half)) / TILT_STEP, 6))
    assert lp.tilt_steps == pytest.approx(need) and lp.cost == pytest.approx(need, abs=1e-6)
    assert not np.any(plane_band(band)(lp.xz[:, 0], lp.xz[:, 1], lp.tilt))


def test_lattice_rejects_an_off_lattice_goal():
    with pytest.raises(ValueError, match="h = 0.003"):
        lattice_optimum(PAPER_CASE, never, 1.0, h=3 * MM)
