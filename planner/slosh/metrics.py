"""Slosh figures of merit: peak |phi| in a window and the amplitude of the free oscillation left
behind."""

from __future__ import annotations

import numpy as np

from planner.slosh.params import SloshParams


def residual_amplitude(
    p: SloshParams, phi: np.ndarray | float, phi_dot: np.ndarray | float
) -> np.ndarray:
    """Amplitude of the damped free oscillation that starts from (phi, phi'): sqrt(phi^2 + ((phi' +
    z w phi)/w_d)^2).

    The peak of the free decay that follows is at most this (it decays by exp(-zeta w t) from it).
    """
    phi = np.asarray(phi, dtype=float)
    q = (np.asarray(phi_dot, dtype=float) + p.zeta * p.omega_n * phi) / p.omega_d
    return np.hypot(phi, q)


def peak_abs(t: np.ndarray, x: np.ndarray, t0: float = -np.inf, t1: float = np.inf) -> float:
    """max |x| over samples with t0 <= t <= t1 (0 if the window holds none)."""
    m = (t >= t0) & (t <= t1)
    return float(np.max(np.abs(x[m]))) if np.any(m) else 0.0
