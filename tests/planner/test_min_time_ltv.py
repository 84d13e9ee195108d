"""The LTV pendulum (effective gravity kept) against eq. 19 and physics, and the robot's
Cartesian envelope."""

from __future__ import annotations

import math

import numpy as np
import pytest

from planner.min_time.ltv import jerk_steps, simulate_ltv
from planner.min_time.segment import segment_step
from planner.slosh.excitation import Excitation
from planner.slosh.linear import simulate_linear
from planner.slosh.params import paper_params

P = paper_params()


def test_ltv_reduces_to_eq19_when_the_path_is_horizontal() -> None:
    t = np.linspace(0.0, 1.5, 3001)
    a = 1.2 * np.sin(7.0 * t) * np.exp(-t)
    phi, dphi = simulate_ltv(P, t, a, 0.0, (0.01, 0.2))
    ref = simulate_linear(P, Excitation.along_path(t, a, 0.0), (0.01, 0.2))
    assert np.max(np.abs(phi - ref.phi)) < 1e-12 and np.max(np.abs(dphi - ref.phi_dot)) < 1e-10


def test_closed_form_steps_equal_the_matrix_exponential() -> None:
    w2 = P.omega_n**2 * np.array([0.87, 1.0, 1.13])  # a_z = -13 %, 0, +13 % of g
    ad, bd = jerk_steps(P, math.cos(1.221), 3e-3, w2)
    ad_ref, bd_ref = segment_step(P, math.cos(1.221), 3e-3, w2)
    assert np.max(np.abs(ad - ad_ref)) < 1e-13 and np.max(np.abs(bd - bd_ref)) < 1e-15


def test_upward_acceleration_stiffens_the_pendulum() -> None:
    """Accelerating straight up at a, the liquid swings at sqrt((g + a) / l): effective gravity g
    + a."""
    a_up = 2.0
    t = np.linspace(0.0, 2.0, 8001)
    phi, _ = simulate_ltv(P, t, np.full_like(t, a_up), math.pi / 2, (0.01, 0.0))
    up = np.flatnonzero((phi[:-1] < 0.0) & (phi[1:] >= 0.0))  # upward zero crossings
    tc = t[up] - phi[up] * (t[up + 1] - t[up]) / (
        phi[up + 1] - phi[up]
    )  # interpolated crossing times
    period = (tc[-1] - tc[0]) / (tc.size - 1)
    sig = P.zeta * P.omega_n
    assert period == pytest.approx(
        2 * math.pi / math.sqrt((P.g + a_up) / P.length - sig**2), rel=1e-4
    )
    assert period < P.period * 0.95  # 2 m/s^2 up: ~10 % faster than at rest
