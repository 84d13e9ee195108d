"""Viscous damping ratio of the n = 1 sloshing modes of a clean free surface in an upright circular
cylinder.

Boundary layers (wall and bottom): the Stokes-layer dissipation (rho/2) |U|^2 sqrt(nu w / 2) per
unit area, with U the potential-flow slip velocity of the mode, integrated over the wetted wall and
bottom and divided by twice the mode's energy (the procedure of Case & Parkinson 1957, J. Fluid
Mech. 2, and Miles 1967, Proc. R. Soc. A 297; see Ibrahim 2005, ch. 4). Carried out for J1'(xi) = 0
it gives

    zeta_bl = 1/2 sqrt(nu / (2 w R^2)) [ (xi^2 + 1)/(xi^2 - 1) + 2 xi (1 - h/R) / sinh(2 xi h/R) ]

Interior (potential-flow) dissipation adds the deep-water value zeta_int = 2 nu k^2 / w (Lamb 1932,
sec. 348); it is 3.6 % of the total for mode 1 of the bench's container, comparable for modes 2-3.
Not included: contact-line and surface-film dissipation, which in practice can raise the damping of
water in small containers well above this clean-surface estimate (see docs/liquid_plant.md).

Empirical law (Stephens, Leonard & Perry; Abramson 1966, NASA SP-106, ch. 4), what water in real
tanks shows: zeta_1 = 0.83 Ga^-1/2 = 0.83 sqrt(nu / (g^1/2 R^3/2)), deep fill, mode 1.
`empirical_scale` carries it to every mode by one factor on the boundary-layer estimate (same g^-1/4
and nu^1/2 scaling, the theory's mode shape kept).
"""

from __future__ import annotations

import math

import numpy as np

#: The liquid plant's damping laws ([liquid] damping): the clean-surface theory or the experiment's
#: fit.
DAMPING_LAWS = ("boundary_layer", "empirical")

#: Stephens et al.'s coefficient of Ga^-1/2 (deep fill); planner/slosh/params.py uses the same
#: value.
STEPHENS_COEFF = 0.83


def boundary_layer_damping(
    xi: np.ndarray, radius: float, depth: float, omega: np.ndarray, nu: float
) -> np.ndarray:
    """zeta of the wall + bottom Stokes layers (formula in the module docstring)."""
    xi = np.asarray(xi, dtype=float)
    x2 = xi * xi
    arg = np.minimum(2.0 * xi * depth / radius, 700.0)
    bracket = (x2 + 1.0) / (x2 - 1.0) + 2.0 * xi * (1.0 - depth / radius) / np.sinh(arg)
    return 0.5 * np.sqrt(nu / (2.0 * omega * radius**2)) * bracket


def interior_damping(k: np.ndarray, omega: np.ndarray, nu: float) -> np.ndarray:
    """zeta of the irrotational interior flow, deep-water value 2 nu k^2 / w."""
    return 2.0 * nu * np.asarray(k) ** 2 / omega


def damping_ratio(
    xi: np.ndarray, radius: float, depth: float, omega: np.ndarray, nu: float
) -> np.ndarray:
    """Total estimated damping ratio per mode: boundary layers plus interior."""
    k = np.asarray(xi) / radius
    return boundary_layer_damping(xi, radius, depth, omega, nu) + interior_damping(k, omega, nu)


def empirical_damping(radius: float, nu: float, g: float) -> float:
    """Mode-1 zeta of Stephens et al.'s empirical law, deep fill: 0.83 sqrt(nu / (g^1/2 R^3/2))."""
    for name, v in (("radius", radius), ("nu", nu), ("g", g)):
        if not (math.isfinite(v) and v > 0):
            raise ValueError(f"{name} = {v!r}: must be > 0")
    return STEPHENS_COEFF * math.sqrt(nu / (math.sqrt(g) * radius**1.5))


def empirical_scale(
    xi1: float, radius: float, depth: float, omega1: float, nu: float, g: float
) -> float:
    """Factor that takes the boundary-layer estimate of mode 1 (at g) to the empirical law;
    applied to every mode."""
    theory = float(damping_ratio(np.array([xi1]), radius, depth, np.array([omega1]), nu)[0])
    return empirical_damping(radius, nu, g) / theory
