"""Parameters of the equivalent pendulum (the paper's eqs. 20-22), from the paper's numbers or the
container.

The pendulum stands for the first antisymmetric slosh mode: w_n fixes its length l_f = g / w_n^2,
zeta its damping. Two sources: the paper's ladle numbers (eq. 21 for zeta, l_f = 0.04 m), or the
cylinder's geometry (potential-flow mode w^2 = g k tanh(k h), k = 1.8412 / R, and a Stokes-layer
damping estimate).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

G = 9.81  # m/s^2: the paper's g (its printed numbers are reproduced with 9.81)
BESSEL_J1P_ROOT = 1.8412  # first zero of J1', the first antisymmetric mode of a cylinder
WATER_NU = 1.0067e-6  # m^2/s: the paper's kinematic viscosity (water at 20 C)
STEPHENS_COEFF = (
    0.83  # zeta = 0.83 sqrt(nu / (g^1/2 R^3/2)), deep fill (Stephens et al. 1962, NASA TN D-1367)
)


@dataclass(frozen=True)
class SloshParams:
    """Pendulum slosh model: natural frequency, damping ratio, and where the pivot sits relative to
    the tilt axis.

    pivot_distance / pivot_angle are the paper's D_f / theta_g: the lever from the rotation centre
    o_r to the point whose acceleration drives the pendulum (the paper gives them for o_g; we use
    them as given).
    """

    omega_n: float  # rad/s
    zeta: float  # 1
    pivot_distance: float = 0.0  # m
    pivot_angle: float = 0.0  # rad, from +x toward +z
    g: float = G  # m/s^2

    def __post_init__(self) -> None:
        if not (0.0 < self.omega_n < 1e3):
            raise ValueError(f"omega_n = {self.omega_n} rad/s: must be in (0, 1000)")
        if not (0.0 <= self.zeta < 1.0):
            raise ValueError(f"zeta = {self.zeta}: must be in [0, 1) (underdamped slosh)")
        if not (0.0 <= self.pivot_distance < 10.0):
            raise ValueError(f"pivot_distance = {self.pivot_distance} m: must be in [0, 10)")
        if not (0.0 < self.g < 100.0):
            raise ValueError(f"g = {self.g} m/s^2: must be in (0, 100)")

    @property
    def length(self) -> float:
        """Equivalent pendulum length l_f = g / w_n^2 (eq. 20 read backwards)."""
        return self.g / self.omega_n**2

    @property
    def omega_d(self) -> float:
        """Damped frequency: the one a free decay shows."""
        return self.omega_n * math.sqrt(1.0 - self.zeta**2)

    @property
    def damping_per_mass(self) -> float:
        """c_f / m_f of eq. 19 = 2 zeta w_n (eq. 20 solved for c_f / m)."""
        return 2.0 * self.zeta * self.omega_n

    @property
    def period(self) -> float:
        return 2.0 * math.pi / self.omega_d

    @classmethod
    def from_pendulum(cls, length: float, zeta: float, **kw: float) -> SloshParams:
        """Eq. 20: w_n = sqrt(g / l_f)."""
        if not (0.0 < length < 100.0):
            raise ValueError(f"length = {length} m: must be in (0, 100)")
        g = kw.get("g", G)
        return cls(omega_n=math.sqrt(g / length), zeta=zeta, **kw)


def eq21_zeta(d1: float, nu: float, b1: float, g: float = G) -> float:
    """Eq. 21 as printed: zeta = d1 nu^1/2 (B1/2)^-3/4 g^-1/4.

    With d1 a depth in m the right side has the unit m, not 1: the group nu^1/2 (B1/2)^-3/4 g^-1/4
    is already the dimensionless inverse root Galilei number, so d1 can only be a dimensionless
    coefficient (Stephens' 0.83 has this place). We evaluate it with the paper's numbers as printed.
    """
    for name, val in (("d1", d1), ("nu", nu), ("b1", b1)):
        if not val > 0.0:
            raise ValueError(f"{name} = {val}: must be > 0")
    return d1 * math.sqrt(nu) * (b1 / 2.0) ** -0.75 * g**-0.25


def cylinder_omega(radius: float, depth: float, g: float = G) -> float:
    """First antisymmetric mode of an upright cylinder: w^2 = g (1.8412/R) tanh(1.8412 h/R)."""
    if not (0.0 < radius < 10.0):
        raise ValueError(f"radius = {radius} m: must be in (0, 10)")
    if not (0.0 < depth < 100.0):
        raise ValueError(f"depth = {depth} m: must be in (0, 100)")
    k = BESSEL_J1P_ROOT / radius
    return math.sqrt(g * k * math.tanh(k * depth))


def cylinder_zeta(radius: float, nu: float = WATER_NU, g: float = G) -> float:
    """Stokes boundary-layer damping of a deep-filled cylinder: 0.83 sqrt(nu / (g^1/2 R^3/2)); an
    estimate (+-30 %)."""
    if not (0.0 < radius < 10.0):
        raise ValueError(f"radius = {radius} m: must be in (0, 10)")
    if not nu > 0.0:
        raise ValueError(f"nu = {nu} m^2/s: must be > 0")
    return STEPHENS_COEFF * math.sqrt(nu / (math.sqrt(g) * radius**1.5))


# The paper's ladle (sec. 5.2.1): d1 = 0.37, nu = 1.0067e-6 m^2/s, B1 = 0.486 m, l_f = 0.04 m, D_f =
# 0.085 m, theta_g = -1.919 rad.
PAPER_D1 = 0.37
PAPER_B1 = 0.486
PAPER_LF = 0.04
PAPER_DF = 0.085
PAPER_THETA_G = -1.919
PAPER_ZETA_PRINTED = 6.06e-4


def paper_params() -> SloshParams:
    """The paper's pendulum: l_f = 0.04 m, zeta from eq. 21 with its numbers, D_f and theta_g as
    printed."""
    zeta = eq21_zeta(PAPER_D1, WATER_NU, PAPER_B1)
    return SloshParams.from_pendulum(
        PAPER_LF, zeta, pivot_distance=PAPER_DF, pivot_angle=PAPER_THETA_G
    )


def container_params(
    radius: float, depth: float, nu: float = WATER_NU, g: float = G
) -> SloshParams:
    """The pendulum of a water-filled cylinder from its geometry alone (no tilt lever: pure
    translation)."""
    return SloshParams(
        omega_n=cylinder_omega(radius, depth, g), zeta=cylinder_zeta(radius, nu, g), g=g
    )
