"""The paper's printed singularity condition, eq. 7 (E F G with H) and eq. 8 (gamma_H), implemented
literally.

Eq. 7 uses a symbol n that the paper never defines. Read as n = f (= oc), its E and F are exactly
the Z and X components of legs 3-4 (C on the negative X axis, c on the negative x axis) and H = E^2
+ F^2 is their squared XZ length; m (ob) and K (DC) lie along y / Y and cannot be multiplied by cos
or sin of a rotation about y. So n = f is the only reading consistent with the geometry, and it is
the default here.

With Psi the (pose-dependent) angle of plane CDdc to the fixed platform, sin Psi = -E / sqrt(H) and
cos Psi = F / sqrt(H), so csc Psi sec Psi E F / H = -1 and eq. 7 collapses to 2 n (M - m) G / (d1 d2
d3): the E and F factors are artefacts of treating Psi as a constant (see docs/upu_geometry.md).
"""

from __future__ import annotations

import numpy as np

from robots.upu.geometry import GEOMETRY, UpuGeometry
from robots.upu.kinematics import inverse_kinematics

N_READING = "f"


def _n(n: float | None, geo: UpuGeometry) -> float:
    return geo.f if n is None else float(n)


def eq7_factors(
    ox: np.ndarray,
    oz: np.ndarray,
    gamma: np.ndarray,
    n: float | None = None,
    geo: UpuGeometry = GEOMETRY,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """E, F, G, H of eq. 7 as printed (SI: m, m, m, m^2)."""
    n_ = _n(n, geo)
    ox, oz, gamma = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (ox, oz, gamma)))
    N = geo.N
    E = n_ * np.sin(gamma) + oz
    F = N + ox - n_ * np.cos(gamma)
    G = ox * np.sin(gamma) + oz * np.cos(gamma)
    H = (
        n_**2
        - 2 * n_ * np.cos(gamma) * (N + ox)
        + 2 * n_ * oz * np.sin(gamma)
        + (N + ox) ** 2
        + oz**2
    )
    return E, F, G, H


def paper_efg(
    ox: np.ndarray,
    oz: np.ndarray,
    gamma: np.ndarray,
    n: float | None = None,
    geo: UpuGeometry = GEOMETRY,
) -> np.ndarray:
    """E * F * G of eq. 7 (m^3): the paper's singular set is where this vanishes."""
    E, F, G, _ = eq7_factors(ox, oz, gamma, n, geo)
    return E * F * G


def paper_efg_margin(
    ox: np.ndarray,
    oz: np.ndarray,
    gamma: np.ndarray,
    n: float | None = None,
    geo: UpuGeometry = GEOMETRY,
) -> np.ndarray:
    """min(|E|/sqrt(H), |F|/sqrt(H), |G|/|(ox, oz)|) in [0, 1]: eq. 7's factors made
    dimensionless alike."""
    E, F, G, H = eq7_factors(ox, oz, gamma, n, geo)
    rh = np.sqrt(H)
    return np.minimum(np.minimum(np.abs(E) / rh, np.abs(F) / rh), np.abs(G) / np.hypot(ox, oz))


def psi_of_pose(
    ox: np.ndarray, oz: np.ndarray, gamma: np.ndarray, geo: UpuGeometry = GEOMETRY
) -> np.ndarray:
    """Angle of plane CDdc to the fixed platform at this pose (rad): the paper's Psi is not a
    constant."""
    E, F, _, _ = eq7_factors(ox, oz, gamma, geo.f, geo)
    return np.arctan2(-E, F)


def eq7_determinant(
    ox: np.ndarray,
    oz: np.ndarray,
    gamma: np.ndarray,
    psi: np.ndarray | float,
    n: float | None = None,
    geo: UpuGeometry = GEOMETRY,
) -> np.ndarray:
    """det(Jacob) as printed in eq. 7, with leg lengths d1..d3 from our IK at oy = 0 (units 1/m^2
    as printed)."""
    n_ = _n(n, geo)
    E, F, G, H = eq7_factors(ox, oz, gamma, n_, geo)
    pose = np.stack(np.broadcast_arrays(ox, np.zeros_like(E), oz, gamma), axis=-1)
    d = inverse_kinematics(pose, geo, limits=False)
    return (
        2
        * n_
        / (np.sin(psi) * np.cos(psi))
        * (geo.m - geo.M)
        * E
        * F
        * G
        / (d[..., 0] * d[..., 1] * d[..., 2] * H)
    )


def eq8_i_squared(
    ox: np.ndarray, oz: np.ndarray, n: float | None = None, geo: UpuGeometry = GEOMETRY
) -> np.ndarray:
    """I^2 of eq. 8 = -n^2 oz^2 (-n^2 + (N + ox)^2 + oz^2): gamma_H is real only where this is >=
    0."""
    n_ = _n(n, geo)
    P = geo.N + np.asarray(ox, dtype=float)
    oz = np.asarray(oz, dtype=float)
    return -(n_**2) * oz**2 * (-(n_**2) + P**2 + oz**2)


def eq8_gamma_h(
    ox: np.ndarray, oz: np.ndarray, n: float | None = None, geo: UpuGeometry = GEOMETRY
) -> np.ndarray:
    """gamma_H of eq. 8 as printed (rad), complex where I is imaginary."""
    n_ = _n(n, geo)
    P = geo.N + np.asarray(ox, dtype=float)
    oz = np.asarray(oz, dtype=float)
    eye = np.emath.sqrt(eq8_i_squared(ox, oz, n_, geo))
    num = oz * P * (n_**2 + P**2 + oz**2) - eye
    den = n_**3 * oz**2 + P * eye + n_ * oz**2 * (P**2 + oz**2)
    return -np.arctan(num / den)
