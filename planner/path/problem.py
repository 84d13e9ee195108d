"""The path problem as the swarms see it: interior control points (P, n, 2) in, repaired points and
G out.

Start and goal are not decision variables: every path is [start, interior..., goal], so no operator
can move them. Evaluation = clip to the box, round to whole mm, distance observer on the control
points (as the paper), psi on the control polygon, and the angle observer on the polygon resampled
at `samples` equal arc-length steps: walked at the control points only (the paper), a swarm learns
to bunch its points on either side of a thin singular band and jump it in one segment, a tilt saving
the resampled walk does not allow.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from planner.path.cost import PENALTY
from planner.path.layout import GRID, LENGTH_STEP, TILT_STEP, PathCase, PlannerParams
from planner.path.observers import angle_observer, distance_observer, tilt_levels
from planner.path.singular import Predicate


@dataclass
class PathProblem:
    case: PathCase
    predicate: Predicate
    delta: float
    init_spread: float = 20e-3
    push_step: float = LENGTH_STEP
    grid: float = GRID
    samples: int = 128

    def __post_init__(self) -> None:
        if not 0.0 <= self.delta <= 1.0:
            raise ValueError(f"delta = {self.delta}: must be in [0, 1]")
        self.levels = tilt_levels(self.case.gamma0, self.case.gamma_min, TILT_STEP)
        s = self.case.start_xz
        if bool(np.asarray(self.predicate(s[0], s[1], self.case.gamma0))):
            raise ValueError(
                f"start {s} m is singular at gamma0 = {self.case.gamma0} rad: choose another start"
            )
        self.lo, self.hi = self.case.lo, self.case.hi

    @classmethod
    def from_params(
        cls, case: PathCase, predicate: Predicate, params: PlannerParams
    ) -> PathProblem:
        return cls(case, predicate, params.delta, params.init_spread)

    def ideal(self, n: int) -> np.ndarray:
        """x_ideal of eqs. 15-16: n points evenly spaced on the straight start-goal segment."""
        s = np.arange(1, n + 1) / (n + 1)
        a, b = self.case.start_xz, self.case.goal_xz
        return a + s[:, None] * (b - a)

    def initial(self, rng: np.random.Generator, particles: int, n: int) -> np.ndarray:
        """Straight line plus a random smooth bulge (half sine, amplitude U(-spread, spread)) per
        particle."""
        a, b = self.case.start_xz, self.case.goal_xz
        u = (b - a) / np.hypot(*(b - a))
        normal = np.array([u[1], -u[0]])
        s = np.arange(1, n + 1) / (n + 1)
        amp = rng.uniform(-self.init_spread, self.init_spread, size=(particles, 1, 1))
        return self.ideal(n)[None] + amp * np.sin(np.pi * s)[None, :, None] * normal

    def polygon(self, interior: np.ndarray) -> np.ndarray:
        """[start, interior..., goal] for each particle: (P, n + 2, 2)."""
        X = np.asarray(interior, dtype=float)
        P = X.shape[0]
        a = np.broadcast_to(self.case.start_xz, (P, 1, 2))
        b = np.broadcast_to(self.case.goal_xz, (P, 1, 2))
        return np.concatenate([a, X, b], axis=1)

    def repair(self, interior: np.ndarray) -> np.ndarray:
        """Clip to the box, round to the grid, push out of the cup's safety distance."""
        X = np.clip(np.asarray(interior, dtype=float), self.lo, self.hi)
        X = np.round(X / self.grid) * self.grid
        return distance_observer(X, self.case.cup, self.case.r, self.push_step, self.grid)

    def tilt(self, polygon: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(level index, unrepaired) at `samples` equal arc-length points of each polygon (P, m,
        2)."""
        return angle_observer(resample(polygon, self.samples), self.predicate, self.levels)

    def evaluate(self, interior: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(repaired interior, G in steps) for each particle."""
        X = self.repair(interior)
        poly = self.polygon(X)
        lvl, bad = self.tilt(poly)
        d = np.diff(poly, axis=1)
        psi = np.sum(np.hypot(d[..., 0], d[..., 1]), axis=1) / LENGTH_STEP
        phi = np.sum(np.abs(np.diff(lvl, axis=1)), axis=1).astype(float)
        return X, self.delta * psi + (1.0 - self.delta) * phi + PENALTY * bad.sum(axis=1)


def resample(polygon: np.ndarray, m: int) -> np.ndarray:
    """m points at equal arc-length steps along each polygon (P, k, 2), both ends included
    exactly."""
    poly = np.asarray(polygon, dtype=float)
    P, k = poly.shape[:2]
    seg = np.hypot(*np.moveaxis(np.diff(poly, axis=1), -1, 0))  # (P, k - 1)
    cum = np.concatenate([np.zeros((P, 1)), np.cumsum(seg, axis=1)], axis=1)
    t = np.linspace(0.0, 1.0, m)[None, :] * cum[:, -1:]
    big = cum[:, -1].max() + 1.0
    j = (
        np.searchsorted(
            (cum + big * np.arange(P)[:, None]).ravel(),
            (t + big * np.arange(P)[:, None]).ravel(),
            side="right",
        ).reshape(P, m)
        - 1
        - k * np.arange(P)[:, None]
    )
    j = np.clip(j, 0, k - 2)
    rows = np.arange(P)[:, None]
    frac = np.divide(t - cum[rows, j], seg[rows, j], out=np.zeros((P, m)), where=seg[rows, j] > 0)
    out = poly[rows, j] + np.clip(frac, 0.0, 1.0)[..., None] * (poly[rows, j + 1] - poly[rows, j])
    out[:, 0], out[:, -1] = poly[:, 0], poly[:, -1]
    return out
