"""Signed singularity function and normalised margin of the 4-UPU, for the planner (oy = 0, SI,
broadcasting).

Both kinds reduce to a sine of one angle in the XZ plane (derived in robots/upu/screws.py, checked
in tests/robots/test_upu_singularity.py against the Jacobian determinant and the constraint-wrench
rank):

- actuation: det(d actuators / d pose) = -2 (M - m) f G / (d1 d2 d3), G = ox sin(gamma) + oz
  cos(gamma), so s_act = -G / |(ox, oz)|, the cosine of the angle between the XZ direction of legs
  1-2 and the platform normal (zero when legs 1-2 lie in the platform plane; there the two assembly
  modes meet).
- constraint: the couples of legs 1-2 and 3-4 lie along their XZ directions (ox, oz) and (F, E), so
  s_con = (ox E - oz F) / (|(ox, oz)| |(F, E)|), the sine of the angle between them (zero: rank 1,
  the platform gains a rotation about the normal of that common direction).

The margin min(|s_act|, |s_con|) is in [0, 1], 0 exactly on the singular set; a band of 0.1 is about
5.7 deg of the governing angle.
"""

from __future__ import annotations

import numpy as np

from robots.errors import KinematicsError
from robots.upu.geometry import GEOMETRY, UpuGeometry

DEFAULT_BAND: float = 0.1


def _inputs(
    ox: np.ndarray, oz: np.ndarray, gamma: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    arrays = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (ox, oz, gamma)))
    for name, v in zip(("ox", "oz", "gamma"), arrays, strict=True):
        if not np.all(np.isfinite(v)):
            raise KinematicsError(f"{name}: must be finite (m for ox, oz; rad for gamma)")
    return arrays[0], arrays[1], arrays[2]


def leg3_xz(
    ox: np.ndarray, oz: np.ndarray, gamma: np.ndarray, geo: UpuGeometry = GEOMETRY
) -> tuple[np.ndarray, np.ndarray]:
    """XZ components (F, E) of legs 3 and 4 (identical, since CD // cd // Y): the paper's F and E
    with n = f."""
    F = ox - geo.f * np.cos(gamma) - geo.base_points[2, 0]
    E = oz + geo.f * np.sin(gamma)
    return F, E


def actuation_sine(ox: np.ndarray, oz: np.ndarray, gamma: np.ndarray) -> np.ndarray:
    """s_act = -G / |(ox, oz)|: signed, positive on the working assembly mode, 0 at actuation
    singularity."""
    ox, oz, gamma = _inputs(ox, oz, gamma)
    return -(ox * np.sin(gamma) + oz * np.cos(gamma)) / np.hypot(ox, oz)


def constraint_sine(
    ox: np.ndarray, oz: np.ndarray, gamma: np.ndarray, geo: UpuGeometry = GEOMETRY
) -> np.ndarray:
    """s_con: signed sine of the angle between the two constraint couples; 0 at constraint
    singularity."""
    ox, oz, gamma = _inputs(ox, oz, gamma)
    F, E = leg3_xz(ox, oz, gamma, geo)
    return (ox * E - oz * F) / (np.hypot(ox, oz) * np.hypot(F, E))


def singularity_function(ox: np.ndarray, oz: np.ndarray, gamma: np.ndarray) -> np.ndarray:
    """s = s_act * s_con: zero exactly on the union of both singular sets, sign change across
    each, > 0 in the working region of the paper's workspace."""
    return np.asarray(actuation_sine(ox, oz, gamma) * constraint_sine(ox, oz, gamma))


def singularity_margin(ox: np.ndarray, oz: np.ndarray, gamma: np.ndarray) -> np.ndarray:
    """min(|s_act|, |s_con|) in [0, 1]: normalised distance to the nearer singular set, 0 on it."""
    return np.asarray(
        np.minimum(np.abs(actuation_sine(ox, oz, gamma)), np.abs(constraint_sine(ox, oz, gamma)))
    )


def in_singular_band(
    ox: np.ndarray, oz: np.ndarray, gamma: np.ndarray, band: float = DEFAULT_BAND
) -> np.ndarray:
    """True where the margin is below `band` (0 < band <= 1): poses the planner must keep out of."""
    if not (0.0 < float(band) <= 1.0):
        raise KinematicsError(f"band = {band}: must be in (0, 1] (a sine of the governing angle)")
    return np.asarray(singularity_margin(ox, oz, gamma) < band)


class UpuSingularSet:
    """The 4-UPU's singular set as a path planner takes it (`planner.path.singular.SingularSet`):
    poses within `band` of the margin are singular; the margin is `singularity_margin`."""

    def __init__(self, band: float | None = None) -> None:
        self.band = DEFAULT_BAND if band is None else float(band)

    def predicate(self, ox: np.ndarray, oz: np.ndarray, gamma: np.ndarray) -> np.ndarray:
        return in_singular_band(ox, oz, gamma, self.band)

    def margin(self, ox: np.ndarray, oz: np.ndarray, gamma: np.ndarray) -> np.ndarray:
        return singularity_margin(ox, oz, gamma)
