"""Eq. 19, the linearised pendulum, as a state-space model x = (phi, phi'), integrated exactly.

Two readings of the input terms:
  consistent: phi'' = -2 zeta w (phi' - eta') - w^2 phi - a_x / l + (D sin theta_g / l) eta''
  paper:      phi'' = -2 zeta w phi'          - w^2 phi - a_x / l - (D sin theta_g / l) eta''
The consistent one follows from the pivot kinematics (a point at D, theta_g from the tilt centre
moves by D eta (-sin theta_g, cos theta_g)) and damps the motion of the liquid relative to the wall;
the paper's damps the absolute swing and flips the tilt lever's sign. With no tilt the two coincide.
Input u = (a_x, eta', eta''). The exact step uses the matrix exponential with a zero- or first-order
hold.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import expm

from planner.slosh.excitation import Excitation
from planner.slosh.params import SloshParams

VARIANTS = ("consistent", "paper")
HOLDS = ("zoh", "foh")


def state_space(p: SloshParams, variant: str = "consistent") -> tuple[np.ndarray, np.ndarray]:
    """(A, B) of x' = A x + B u, x = (phi, phi'), u = (a_x, eta', eta'')."""
    if variant not in VARIANTS:
        raise ValueError(f"variant = {variant!r}: must be one of {VARIANTS}")
    w, c, length = p.omega_n, p.damping_per_mass, p.length
    lever = p.pivot_distance * np.sin(p.pivot_angle) / length
    a = np.array([[0.0, 1.0], [-(w**2), -c]])
    if variant == "consistent":
        b = np.array([[0.0, 0.0, 0.0], [-1.0 / length, c, lever]])
    else:
        b = np.array([[0.0, 0.0, 0.0], [-1.0 / length, 0.0, -lever]])
    return a, b


def discretize(
    a: np.ndarray, b: np.ndarray, h: float, hold: str = "foh"
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Exact step x_{k+1} = Phi x_k + G0 u_k + G1 u_{k+1} for an input held constant (zoh) or
    linear (foh)."""
    if hold not in HOLDS:
        raise ValueError(f"hold = {hold!r}: must be one of {HOLDS}")
    if not h > 0.0:
        raise ValueError(f"h = {h} s: must be > 0")
    n, m = b.shape
    big = np.zeros((n + 2 * m, n + 2 * m))
    big[:n, :n] = a * h
    big[:n, n : n + m] = b * h
    big[n : n + m, n + m :] = np.eye(m)
    e = expm(big)
    phi, f1, f2 = e[:n, :n], e[:n, n : n + m], e[:n, n + m :]
    if hold == "zoh":
        return phi, f1, np.zeros_like(f1)
    return phi, f1 - f2, f2


@dataclass(frozen=True)
class SloshResponse:
    t: np.ndarray  # (N,) s
    phi: np.ndarray  # (N,) rad, absolute pendulum angle (the paper's phi = eta + varphi)
    phi_dot: np.ndarray  # (N,) rad/s
    eta: np.ndarray  # (N,) rad, container tilt

    @property
    def surface(self) -> np.ndarray:
        """Slosh angle relative to the container wall (what two level sensors see): phi - eta."""
        return self.phi - self.eta


def first_order_recursion(lam: complex, f: np.ndarray, z0: complex) -> np.ndarray:
    """z_{k+1} = lam z_k + f_k for k = 0..N-1, returned as z_1..z_N, vectorised without scipy.signal
    (whose import costs seconds): in blocks of m steps, z_{s+k} = lam^k (z_s + sum_{j<k} lam^-(j+1)
    f_{s+j}); m keeps |lam|^-m <= e^4, so the block's cumulative sum loses at most ~2 digits to the
    spread of its terms."""
    n = f.shape[0]
    out = np.empty(n, dtype=complex)
    decay = -np.log(max(abs(lam), 1e-300))
    m = n if decay <= 4.0 / max(n, 1) else max(1, int(4.0 / decay))
    z = complex(z0)
    for s in range(0, n, m):
        blk = f[s : s + m]
        k = np.arange(1, blk.shape[0] + 1)
        powers = lam**k  # lam^1 .. lam^m
        out[s : s + blk.shape[0]] = powers * (z + np.cumsum(blk / powers))
        z = out[s + blk.shape[0] - 1]
    return out


def propagate(phi_m: np.ndarray, forcing: np.ndarray, x0: np.ndarray) -> np.ndarray:
    """x_{k+1} = Phi x_k + forcing_k for all k at once, in Phi's eigenbasis (two first-order
    complex filters)."""
    lam, vec = np.linalg.eig(phi_m)
    if np.linalg.cond(vec) > 1e8:  # (near-)defective Phi: plain recursion
        out = np.empty((forcing.shape[0] + 1, 2))
        out[0] = x0
        for k in range(forcing.shape[0]):
            out[k + 1] = phi_m @ out[k] + forcing[k]
        return out
    inv = np.linalg.inv(vec)
    z0 = inv @ x0
    fz = forcing @ inv.T
    z = np.empty((forcing.shape[0] + 1, 2), dtype=complex)
    z[0] = z0
    for i in range(2):
        z[1:, i] = first_order_recursion(lam[i], fz[:, i], z0[i])
    return np.real(z @ vec.T)


def simulate_linear(
    p: SloshParams,
    exc: Excitation,
    x0: tuple[float, float] = (0.0, 0.0),
    variant: str = "consistent",
    hold: str = "foh",
) -> SloshResponse:
    """Eq. 19 integrated exactly on the excitation's grid (exact for piecewise-linear input with
    foh)."""
    a, b = state_space(p, variant)
    phi_m, g0, g1 = discretize(a, b, exc.dt, hold)
    u = np.column_stack([exc.ax, exc.eta_dot, exc.eta_ddot])
    forcing = u[:-1] @ g0.T + u[1:] @ g1.T
    x = propagate(phi_m, forcing, np.asarray(x0, dtype=float))
    return SloshResponse(exc.t, x[:, 0], x[:, 1], exc.eta)
