"""The planner's output `Path`: the control polygon fitted with a smoothing cubic B-spline (scipy),
resampled at <= 1 mm, with both observers run once more on the samples so that every output point is
clear of the cup and of the singular set, and its margins recorded.

The smoothing budget is the rounding noise: control points are rounded to whole mm, an error of
variance grid^2 / 12 per coordinate, so s = m * 2 * grid^2 / 12 over m points. Start and goal carry
large weights and are then set exactly (the fit already meets them to < 1 um).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.interpolate import splev, splprep

from planner.path.cost import PENALTY
from planner.path.cup import clearance
from planner.path.layout import GRID, LENGTH_STEP, PathCase
from planner.path.observers import angle_observer, crossings, distance_observer
from planner.path.singular import Predicate


@dataclass(frozen=True)
class Path:
    xz: np.ndarray  # (m, 2) tilt-centre positions (ox, oz), m
    tilt: np.ndarray  # (m,) gamma, rad
    s: np.ndarray  # (m,) arc length from the start, m
    singular_margin: (
        np.ndarray
    )  # (m,) the case's margin (model: normalised; synthetic: rad past the band edge)
    clearance: np.ndarray  # (m,) distance to the cup edge minus r, m (>= 0)
    crossing: np.ndarray  # (m,) True where the tilt change into this sample rotates through the set
    unrepaired: (
        np.ndarray
    )  # (m,) True where no tilt in [gamma_min, gamma0] is clear (should never be)
    control: np.ndarray  # (n + 2, 2) the control polygon the swarm returned
    tilt_step: float  # rad per tilt step of the cost
    delta: float

    @property
    def length(self) -> float:
        return float(self.s[-1])

    @property
    def length_steps(self) -> float:
        return self.length / LENGTH_STEP

    @property
    def tilt_steps(self) -> float:
        return float(np.sum(np.abs(np.diff(self.tilt)))) / self.tilt_step

    @property
    def cost(self) -> float:
        """Eq. 17 on the output path (steps)."""
        g = self.delta * self.length_steps + (1 - self.delta) * self.tilt_steps
        return g + PENALTY * int(self.unrepaired.sum())

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready, SI (m, rad)."""
        return {
            "units": {"xz": "m", "tilt": "rad", "s": "m", "clearance": "m"},
            "delta": self.delta,
            "length": self.length,
            "tilt_steps": self.tilt_steps,
            "cost": self.cost,
            "crossings": int(self.crossing.sum()),
            "xz": self.xz.tolist(),
            "tilt": self.tilt.tolist(),
            "s": self.s.tolist(),
            "singular_margin": self.singular_margin.tolist(),
            "clearance": self.clearance.tolist(),
            "control": self.control.tolist(),
        }


def _arc(xz: np.ndarray) -> np.ndarray:
    d = np.diff(xz, axis=0)
    return np.concatenate([[0.0], np.cumsum(np.hypot(d[:, 0], d[:, 1]))])


def smooth_polyline(
    control: np.ndarray, grid: float = GRID, spacing: float = LENGTH_STEP
) -> np.ndarray:
    """Smoothing cubic B-spline through the control polygon, sampled at <= `spacing`; ends exact."""
    c = np.asarray(control, dtype=float)
    keep = np.concatenate(
        [[True], np.hypot(*np.diff(c, axis=0).T) > 0]
    )  # splprep needs distinct points
    c = c[keep] if keep[-1] else np.vstack([c[keep][:-1], c[-1]])
    if len(c) < 4:
        m = max(2, int(np.ceil(_arc(c)[-1] / spacing)) + 1)
        u = np.linspace(0, 1, m)
        return np.column_stack([np.interp(u * _arc(c)[-1], _arc(c), c[:, k]) for k in range(2)])
    u = _arc(c) / _arc(c)[-1]
    w = np.ones(len(c))
    w[[0, -1]] = 1e4
    tck, _ = splprep(c.T, u=u, w=w, k=3, s=len(c) * 2 * grid**2 / 12)
    fine = np.column_stack(splev(np.linspace(0, 1, 20 * len(c)), tck))
    m = max(2, int(np.ceil(_arc(fine)[-1] / spacing)) + 1)
    # resample at equal arc length, via the fine samples' arc
    sa = _arc(fine)
    uu = np.interp(np.linspace(0, sa[-1], m), sa, np.linspace(0, 1, len(fine)))
    xz = np.column_stack(splev(uu, tck))
    if np.max(np.abs(xz[[0, -1]] - c[[0, -1]])) > 1e-6:
        raise RuntimeError(
            f"spline fit misses an end by {np.max(np.abs(xz[[0, -1]] - c[[0, -1]])):.3g} m"
        )
    xz[0], xz[-1] = c[0], c[-1]
    return xz


def fit_path(
    case: PathCase,
    predicate: Predicate,
    margin: Any,
    levels: np.ndarray,
    control: np.ndarray,
    delta: float,
    tilt_step: float,
) -> Path:
    """The output Path of one control polygon (n + 2, 2), ends included."""
    xz = smooth_polyline(control)
    xz[1:-1] = distance_observer(xz[1:-1], case.cup, case.r, None, None)
    lvl, bad = angle_observer(xz[None], predicate, levels)
    lvl, bad = lvl[0], bad[0]
    tilt = levels[lvl]
    return Path(
        xz=xz,
        tilt=tilt,
        s=_arc(xz),
        singular_margin=np.asarray(margin(xz[:, 0], xz[:, 1], tilt)),
        clearance=clearance(xz, case.cup) - case.r,
        crossing=crossings(xz, lvl, predicate, levels),
        unrepaired=bad,
        control=np.asarray(control, dtype=float),
        tilt_step=tilt_step,
        delta=delta,
    )
