"""Certified shortest path for delta = 1: straight, or tangent-arc-tangent around the safety disk.

Around one disk (centre c, radius r) with both ends outside, the shortest path is the straight
segment if it misses the open disk, else tangent, arc, tangent on the side the segment cuts: L = tA
+ tB + r (theta - aA - aB), t = sqrt(d^2 - r^2), a = acos(r / d), theta the angle A-c-B. The cup's
keep-out set {dist(p, cup) < r} contains the disk of each cup vertex, so each vertex's disk path
length is a lower bound; the longest of them is the optimum whenever its path also clears the whole
cup, which `shortest_around_cup` checks (`certified`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from planner.path.cup import clearance
from planner.path.layout import PathCase


@dataclass(frozen=True)
class DiskPath:
    length: float  # m
    xz: np.ndarray  # (m, 2) samples, m
    wraps: bool  # True: tangent-arc-tangent; False: the straight segment
    certified: bool = True


def _segment_hits_disk(a: np.ndarray, b: np.ndarray, c: np.ndarray, r: float) -> bool:
    d = b - a
    t = float(np.clip(np.dot(c - a, d) / np.dot(d, d), 0.0, 1.0))
    return bool(np.hypot(*(a + t * d - c)) < r)


def around_disk(
    a: np.ndarray, b: np.ndarray, c: np.ndarray, r: float, spacing: float = 1e-3
) -> DiskPath:
    """Shortest path from a to b outside the open disk (c, r); a and b must be at >= r from c."""
    a, b, c = (np.asarray(v, dtype=float) for v in (a, b, c))
    da, db = float(np.hypot(*(a - c))), float(np.hypot(*(b - c)))
    if not (r > 0 and da >= r and db >= r):
        raise ValueError(
            f"ends at {da:g} m and {db:g} m from the centre: must both be >= r = {r:g} m (r > 0)"
        )
    if not _segment_hits_disk(a, b, c, r):
        m = max(2, int(math.ceil(np.hypot(*(b - a)) / spacing)) + 1)
        s = np.linspace(0.0, 1.0, m)[:, None]
        return DiskPath(float(np.hypot(*(b - a))), a + s * (b - a), False)
    ua, ub = (a - c) / da, (b - c) / db
    theta = math.acos(float(np.clip(np.dot(ua, ub), -1.0, 1.0)))
    aa, ab = math.acos(r / da), math.acos(r / db)
    sweep = theta - aa - ab
    sign = 1.0 if ua[0] * ub[1] - ua[1] * ub[0] >= 0 else -1.0  # turn from ua toward ub
    phi_a = math.atan2(ua[1], ua[0]) + sign * aa
    ta, tb = math.sqrt(da * da - r * r), math.sqrt(db * db - r * r)
    pa = c + r * np.array([math.cos(phi_a), math.sin(phi_a)])
    phis = phi_a + sign * np.linspace(0.0, sweep, max(2, int(math.ceil(r * sweep / spacing)) + 1))
    arc = c + r * np.column_stack([np.cos(phis), np.sin(phis)])
    n1 = max(2, int(math.ceil(ta / spacing)) + 1)
    n2 = max(2, int(math.ceil(tb / spacing)) + 1)
    leg1 = a + np.linspace(0, 1, n1)[:, None] * (pa - a)
    leg2 = arc[-1] + np.linspace(0, 1, n2)[:, None] * (b - arc[-1])
    xz = np.vstack([leg1[:-1], arc, leg2[1:]])
    return DiskPath(ta + tb + r * sweep, xz, True)


def shortest_around_cup(case: PathCase, spacing: float = 1e-3) -> DiskPath:
    """The delta = 1 optimum of the case: the longest vertex-disk path, certified if it clears
    the whole cup."""
    a, b = case.start_xz, case.goal_xz
    paths = [around_disk(a, b, v, case.r, spacing) for v in case.cup.vertices]
    best = max(paths, key=lambda p: p.length)
    ok = bool(np.min(clearance(best.xz, case.cup)) >= case.r * (1 - 1e-9))
    return DiskPath(best.length, best.xz, best.wraps, ok)
