"""Eq. 17, G = delta psi + (1 - delta) phi: psi the path length in 1 mm steps, phi the tilt change
in 0.1 deg steps.

Steps, not SI, because the paper's fitness values (Tables 1-2) are counted so; a point the angle
observer could not clear costs PENALTY steps, so an infeasible path never beats a feasible one of
any sane length.
"""

from __future__ import annotations

import numpy as np

from planner.path.layout import LENGTH_STEP, TILT_STEP

PENALTY = 1e4  # steps per unrepaired (singular) point


def length_steps(points: np.ndarray) -> np.ndarray:
    """psi: polyline length of (..., m, 2) in units of LENGTH_STEP."""
    d = np.diff(np.asarray(points, dtype=float), axis=-2)
    return np.sum(np.hypot(d[..., 0], d[..., 1]), axis=-1) / LENGTH_STEP


def tilt_steps(tilt: np.ndarray) -> np.ndarray:
    """phi: total tilt change of (..., m) in units of TILT_STEP."""
    return np.sum(np.abs(np.diff(np.asarray(tilt, dtype=float), axis=-1)), axis=-1) / TILT_STEP


def fitness(
    points: np.ndarray, tilt: np.ndarray, delta: float, unrepaired: np.ndarray | None = None
) -> np.ndarray:
    """G of eq. 17 (steps), plus PENALTY per unrepaired point."""
    if not 0.0 <= delta <= 1.0:
        raise ValueError(f"delta = {delta}: must be in [0, 1]")
    g = delta * length_steps(points) + (1.0 - delta) * tilt_steps(tilt)
    if unrepaired is not None:
        g = g + PENALTY * np.sum(unrepaired, axis=-1)
    return g
