"""Smooth planar paths in the world XZ plane, parametrised by a path coordinate s: X(s), X'(s),
X''(s).

The paths the whole-path min-time planner times (planner/min_time/path.py):
* `ArcPolyline`: the paper's straight segments with each corner replaced by a tangent circular arc;
  the arcs share one radius chosen so that their total length is given (the paper's 0.005 m of arcs
  that its sec. 5.3 gave "straight-line processing"). Exact unit-speed arclength.
* `SplineCurve`: a B-spline xz(s) (the GA-IPSO path's `PathCurve`), s its sample arclength (|X'| ~
  1).
* `Polyline`: the sharp segments themselves, for a plan that stops at each corner.
Beyond [0, L] both continue along the end tangent (the LP evaluates the geometry on a guessed
schedule).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.interpolate import BSpline


class PlaneCurve:
    length: float

    def geometry(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(X, X', X'') at s, each (n, 2) (x, z) in m, 1, 1/m."""
        raise NotImplementedError

    def start(self) -> np.ndarray:
        return self.geometry(np.zeros(1))[0][0]

    def features(self) -> tuple[np.ndarray, bool] | None:
        """(cuts, rest): the path coordinates where the curvature jumps, ends included (a planner
        pins the times it reaches them), and whether the motion must stop there (a sharp corner);
        None for a smooth curve."""
        return None


@dataclass(frozen=True)
class ArcPolyline(PlaneCurve):
    """Straight segments at angles theta_a joined by tangent arcs of one radius (total arc length
    given)."""

    origin: np.ndarray  # (2,) xz of the start
    pieces: tuple  # (kind, s0, length, start xz, angle at start, curvature)
    length: float
    radius: float

    @classmethod
    def build(
        cls,
        lengths: Sequence[float],
        angles: Sequence[float],
        arc_total: float,
        origin: Sequence[float] = (0.0, 0.0),
    ) -> ArcPolyline:
        turns = np.diff(np.asarray(angles, dtype=float))
        if len(lengths) != len(angles) or len(lengths) < 2:
            raise ValueError("lengths and angles: need >= 2 segments of equal count")
        if np.any(np.abs(turns) >= math.pi) or not arc_total > 0:
            raise ValueError("corners must turn by less than pi and arc_total must be > 0 m")
        radius = arc_total / float(np.sum(np.abs(turns)))
        cut = radius * np.tan(np.abs(turns) / 2.0)  # each arc takes this off both neighbours
        trims = np.concatenate([[0.0], cut]) + np.concatenate([cut, [0.0]])
        straight = np.asarray(lengths, dtype=float) - trims
        if np.any(straight < 0):
            raise ValueError(f"arc_total = {arc_total} m: arcs longer than the segments they join")
        pieces, s, p = [], 0.0, np.asarray(origin, dtype=float)
        for i, (ln, th) in enumerate(zip(straight, angles, strict=True)):
            u = np.array([math.cos(th), math.sin(th)])
            pieces.append(("line", s, float(ln), p.copy(), float(th), 0.0))
            s, p = s + ln, p + ln * u
            if i < len(turns):
                k = math.copysign(1.0 / radius, turns[i])
                arc = abs(turns[i]) * radius
                pieces.append(("arc", s, arc, p.copy(), float(th), k))
                p = p + _arc_offset(th, k, arc)
                s += arc
        return cls(np.asarray(origin, dtype=float), tuple(pieces), s, radius)

    def features(self) -> tuple[np.ndarray, bool]:
        """Every line's and arc's start, and the end: the arcs' curvature steps from 0 to 1 /
        radius there."""
        return np.array([pc[1] for pc in self.pieces] + [self.length], dtype=float), False

    def geometry(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        s = np.asarray(s, dtype=float)
        x, d1, d2 = np.zeros((s.size, 2)), np.zeros((s.size, 2)), np.zeros((s.size, 2))
        starts = np.array([pc[1] for pc in self.pieces])
        idx = np.clip(np.searchsorted(starts, s, side="right") - 1, 0, len(self.pieces) - 1)
        for i, (_, s0, _ln, p0, th, k) in enumerate(self.pieces):
            m = idx == i
            if not m.any():
                continue
            u = s[m] - s0
            ang = th + k * u
            d1[m] = np.column_stack([np.cos(ang), np.sin(ang)])
            d2[m] = k * np.column_stack([-np.sin(ang), np.cos(ang)])
            if k == 0.0:
                x[m] = p0 + u[:, None] * np.array([math.cos(th), math.sin(th)])
            else:
                x[m] = p0 + np.column_stack(
                    [(np.sin(ang) - math.sin(th)) / k, (math.cos(th) - np.cos(ang)) / k]
                )
        return x, d1, d2


@dataclass(frozen=True)
class Polyline(PlaneCurve):
    """The sharp polyline itself: straight segments, X'' = 0, X' jumps at the corners (a plan
    must stop there: `min_time_path.Phases(rest=True)` cuts it at `corners`)."""

    origin: np.ndarray
    lengths: np.ndarray
    angles: np.ndarray
    length: float

    @classmethod
    def build(
        cls, lengths: Sequence[float], angles: Sequence[float], origin: Sequence[float] = (0.0, 0.0)
    ) -> Polyline:
        ln, an = np.asarray(lengths, dtype=float), np.asarray(angles, dtype=float)
        if ln.shape != an.shape or ln.size < 1 or np.any(ln <= 0):
            raise ValueError(
                "lengths and angles: need >= 1 segment of positive length, one angle each"
            )
        return cls(np.asarray(origin, dtype=float), ln, an, float(ln.sum()))

    @property
    def corners(self) -> np.ndarray:
        """Path coordinates of the corners (m), ends included."""
        return np.concatenate([[0.0], np.cumsum(self.lengths)])

    def features(self) -> tuple[np.ndarray, bool]:
        return self.corners, True

    def geometry(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        s = np.asarray(s, dtype=float)
        c = self.corners
        k = np.clip(np.searchsorted(c, s, side="right") - 1, 0, self.lengths.size - 1)
        u = np.column_stack([np.cos(self.angles), np.sin(self.angles)])
        starts = (
            self.origin
            + np.concatenate([[np.zeros(2)], np.cumsum(self.lengths[:, None] * u, axis=0)])[:-1]
        )
        d1 = u[k]
        return starts[k] + (s - c[k])[:, None] * d1, d1, np.zeros((s.size, 2))


def _arc_offset(th: float, k: float, arc: float) -> np.ndarray:
    ang = th + k * arc
    return np.array([(math.sin(ang) - math.sin(th)) / k, (math.cos(th) - math.cos(ang)) / k])


@dataclass(frozen=True)
class SplineCurve(PlaneCurve):
    """xz(s) from a B-spline (e.g. `PathCurve.spline` of the GA-IPSO path), moved by `shift` (m)."""

    spline: BSpline
    length: float
    shift: np.ndarray

    def geometry(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        s = np.asarray(s, dtype=float)
        c = np.clip(s, 0.0, self.length)
        x, d1, d2 = (
            np.asarray(self.spline(c, k)).reshape(2, c.size).T for k in range(3)
        )  # splprep: (2, n)
        out = c != s
        x = x + (s - c)[:, None] * d1 + self.shift
        d2 = np.where(out[:, None], 0.0, d2)
        return x, d1, d2
