"""Antisymmetric (n = 1) sloshing modes of liquid in an upright rigid circular cylinder, potential
flow.

Sources: Ibrahim, "Liquid Sloshing Dynamics" (2005), ch. 1-2; Abramson (ed.), NASA SP-106 (1966),
ch. 2. Container frame: origin at the centre of the inner bottom, z up the axis, still surface at z
= h. Mode m of the cos family: eta = A_m J1(k_m r) cos(theta), k_m = xi_m / R, J1'(xi_m) = 0.

Every coefficient here is the one `MultiModeSlosh` integrates; the docstring of each says where it
comes from.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
from scipy.special import j1, jnp_zeros


def need(name: str, value: float, ok: bool, allowed: str) -> None:
    if not (
        isinstance(value, (int, float, np.floating, np.integer)) and math.isfinite(value) and ok
    ):
        raise ValueError(f"{name} = {value!r}: must be {allowed}")


_RADIAL_CACHE = 16


@functools.lru_cache(maxsize=8)
def _j1_prime_zeros(n: int) -> np.ndarray:
    """The first n roots of J1'(x) = 0, read-only: the same few counts are asked by every plant
    and spill model of a process (scipy's search is ~1 ms per call)."""
    xi = jnp_zeros(1, n)
    xi.flags.writeable = False
    return xi


@dataclass(frozen=True, eq=False)
class CylinderModes:
    """Geometry-only tables of the first `n` n=1 modes (SI). Build with `CylinderModes.build`."""

    radius: float
    depth: float
    xi: np.ndarray  # roots of J1'(xi) = 0
    k: np.ndarray  # wavenumbers xi/R (1/m)
    lam: np.ndarray  # k tanh(k h) (1/m): w^2 = g_eff * lam
    c: np.ndarray  # Dini coefficients of x = r cos(theta): x = sum c_m J1(k_m r) cos(theta) (m)
    lever: (
        np.ndarray
    )  # h - (2/k) tanh(k h / 2) (m): pitching acts like lateral acceleration at this height
    sech: (
        np.ndarray
    )  # 1/cosh(k h): attenuation of a mode's dynamic pressure from the surface to the bottom
    norm: np.ndarray  # integral of (J1(k r) cos(theta))^2 over the disk (m^2)

    @classmethod
    def build(cls, radius: float, depth: float, n: int) -> CylinderModes:
        need("radius", radius, radius > 0, "> 0 m")
        need("depth", depth, depth > 0, "> 0 m")
        if not (isinstance(n, (int, np.integer)) and 1 <= n <= 20000):
            raise ValueError(f"n_modes = {n!r}: must be an integer in [1, 20000]")
        xi = _j1_prime_zeros(int(n))
        k = xi / radius
        kh = k * depth
        j1xi = j1(xi)
        return cls(
            radius=float(radius),
            depth=float(depth),
            xi=xi,
            k=k,
            lam=k * np.tanh(kh),
            # x = sum c_m J1(k_m r) cos: c_m = int r^2 J1 dr / int r J1^2 dr = 2R / ((xi^2 - 1)
            # J1(xi))
            c=2.0 * radius / ((xi**2 - 1.0) * j1xi),
            lever=depth - (2.0 / k) * np.tanh(0.5 * kh),
            sech=1.0 / np.cosh(np.minimum(kh, 700.0)),
            norm=0.5 * math.pi * radius**2 * (1.0 - 1.0 / xi**2) * j1xi**2,
        )

    @property
    def n(self) -> int:
        return int(self.xi.size)

    def omega(self, g_eff: float) -> np.ndarray:
        """Natural frequencies (rad/s): w_m^2 = g_eff (xi_m/R) tanh(xi_m h/R) (Ibrahim 2005, eq.
        2.x)."""
        return np.sqrt(g_eff * self.lam)

    def radial(self, r: np.ndarray) -> np.ndarray:
        """J1(k_m r)/r, shape (len(r), n), with the limit k_m/2 at r = 0, so psi_m = radial * x (or
        * y).

        The bench asks for the same few point sets (the sensors, the plane-fit nodes, the surface
        grid) every sample, and the Bessel evaluations of the tail modes dominate the plant's cost:
        results for up to `_RADIAL_CACHE` point sets are kept, read-only.
        """
        r = np.asarray(r, dtype=float)
        key = r.tobytes()
        cache = self.__dict__.setdefault(
            "_radial", {}
        )  # frozen dataclass: the cache is not a field
        hit = cache.get(key)
        if hit is not None:
            return hit
        kr = np.multiply.outer(r, self.k)
        safe = np.where(r > 0.0, r, 1.0)[:, None]
        out = np.where(r[:, None] > 0.0, j1(kr) / safe, 0.5 * self.k)
        if len(cache) < _RADIAL_CACHE:
            out.flags.writeable = False
            cache[key] = out
        return out

    def centre_slope_of_plane(self) -> float:
        """Centre slope of the n-mode truncation of the unit plane eta = x: sum c_m k_m / 2, -> 1 as
        n -> inf.

        The series converges only like n**-1/2 (alternating), e.g. 1.197 for n = 3, 0.9965 for n =
        10000: a pure modal truncation misstates the centre slope of a tilted surface;
        `MultiModeSlosh` adds the quasi-static rest of the series (static correction) instead.
        """
        return float(np.sum(self.c * self.k) / 2.0)
