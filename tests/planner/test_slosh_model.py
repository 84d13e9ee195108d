"""The pendulum slosh model: exact integration, linear vs nonlinear, free decay, the paper's
parameters."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from planner.slosh.excitation import Excitation
from planner.slosh.linear import simulate_linear, state_space
from planner.slosh.metrics import residual_amplitude
from planner.slosh.nonlinear import simulate_nonlinear
from planner.slosh.params import (
    SloshParams,
    container_params,
    cylinder_omega,
    eq21_zeta,
    paper_params,
)


def _excitation(amp: float = 0.3, n: int = 2001, dt: float = 1e-3) -> Excitation:
    t = np.arange(n) * dt
    ax = amp * np.sin(7.0 * t) * (t < 1.2)
    k = amp / 0.3  # the tilt scales with the input too, so "small" means small everywhere
    eta = 0.05 * k * np.sin(2.0 * t)
    return Excitation(t, ax, 0.2 * ax, eta, 0.1 * k * np.cos(2.0 * t), -0.2 * k * np.sin(2.0 * t))


@pytest.mark.parametrize("variant", ["consistent", "paper"])
def test_exact_foh_equals_dop853(variant: str) -> None:
    p = paper_params()
    exc = _excitation()
    a, b = state_space(p, variant)
    u = np.column_stack([exc.ax, exc.eta_dot, exc.eta_ddot])

    def rhs(t: float, x: np.ndarray) -> np.ndarray:
        ui = np.array([np.interp(t, exc.t, u[:, k]) for k in range(3)])
        return a @ x + b @ ui

    ref = solve_ivp(
        rhs,
        (0.0, exc.t[-1]),
        [0.01, -0.02],
        method="DOP853",
        t_eval=exc.t,
        rtol=1e-12,
        atol=1e-14,
        max_step=exc.dt,
    )
    got = simulate_linear(p, exc, (0.01, -0.02), variant=variant, hold="foh")
    assert np.max(np.abs(got.phi - ref.y[0])) < 1e-10
    assert np.max(np.abs(got.phi_dot - ref.y[1])) < 1e-9


@pytest.mark.parametrize("variant", ["consistent", "paper"])
def test_nonlinear_rk4_agrees_with_dop853(variant: str) -> None:
    """The default fixed-step RK4 and adaptive DOP853 (rtol 1e-12) integrate the same eq. 18 with
    the same linear inputs: from a displaced start, through translation and tilt, they agree to
    1e-9 rad."""
    p = paper_params()
    exc = _excitation()
    ref = simulate_nonlinear(
        p, exc, (0.05, -0.1), variant=variant, method="dop853", rtol=1e-12, atol=1e-14
    )
    got = simulate_nonlinear(p, exc, (0.05, -0.1), variant=variant)
    assert np.max(np.abs(got.phi - ref.phi)) < 1e-9
    assert np.max(np.abs(got.phi_dot - ref.phi_dot)) < 1e-8


def test_nonlinear_rk4_converges_at_fourth_order() -> None:
    """Halving the substep (w h 0.08 -> 0.04 -> 0.02) divides the error against DOP853 by ~16
    each time."""
    p = paper_params()
    exc = _excitation(n=1001, dt=4e-3)
    ref = simulate_nonlinear(p, exc, (0.05, 0.0), method="dop853", rtol=1e-13, atol=1e-15)
    errs = [
        np.max(np.abs(simulate_nonlinear(p, exc, (0.05, 0.0), rk4_wh=wh).phi - ref.phi))
        for wh in (0.08, 0.04, 0.02)
    ]
    ratios = [errs[0] / errs[1], errs[1] / errs[2]]
    assert all(12.0 < r < 20.0 for r in ratios), (errs, ratios)


def test_nonlinear_method_and_substep_are_checked() -> None:
    exc = _excitation(n=11)
    with pytest.raises(ValueError, match="method = 'euler'"):
        simulate_nonlinear(paper_params(), exc, method="euler")
    with pytest.raises(ValueError, match="rk4_wh = 0"):
        simulate_nonlinear(paper_params(), exc, rk4_wh=0.0)


def test_zoh_is_exact_for_steps() -> None:
    """A constant acceleration a gives phi -> -a/g (the pendulum hangs back); zoh and foh agree
    for it."""
    p = SloshParams(omega_n=10.0, zeta=0.3)
    t = np.arange(4001) * 1e-3
    exc = Excitation.translation(t, np.full_like(t, 2.0))
    z = simulate_linear(p, exc, hold="zoh")
    f = simulate_linear(p, exc, hold="foh")
    assert np.max(np.abs(z.phi - f.phi)) < 1e-12
    assert z.phi[-1] == pytest.approx(-2.0 / p.g, rel=1e-4)


def test_linear_and_nonlinear_agree_for_small_input() -> None:
    p = paper_params()
    for amp, tol in ((0.003, 3e-4), (0.3, 3e-2)):  # error ~ a_z phi, O(input)
        exc = _excitation(amp)
        lin = simulate_linear(p, exc)
        non = simulate_nonlinear(p, exc)
        err = np.max(np.abs(lin.phi - non.phi)) / np.max(np.abs(lin.phi))
        assert err < tol, (amp, err)


def test_nonlinear_difference_grows_like_amplitude_squared() -> None:
    """The neglected terms are O(phi^3) and a_z phi: the relative error scales with the input,
    not as noise."""
    p = paper_params()
    errs = []
    for amp in (0.05, 0.1):
        exc = _excitation(amp)
        exc = Excitation(exc.t, exc.ax, 0.0 * exc.ax, 0.0 * exc.t, 0.0 * exc.t, 0.0 * exc.t)
        lin, non = simulate_linear(p, exc), simulate_nonlinear(p, exc)
        errs.append(np.max(np.abs(lin.phi - non.phi)) / np.max(np.abs(lin.phi)))
    assert errs[1] / errs[0] == pytest.approx(4.0, rel=0.15)


def test_free_decay_frequency_and_damping() -> None:
    p = SloshParams(omega_n=15.66, zeta=0.02)
    t = np.arange(8001) * 1e-3
    exc = Excitation.translation(t, np.zeros_like(t))
    r = simulate_linear(p, exc, (0.05, 0.0))
    up = np.flatnonzero((r.phi[:-1] < 0) & (r.phi[1:] >= 0))
    tz = t[up] - r.phi[up] * 1e-3 / (r.phi[up + 1] - r.phi[up])
    assert 2 * math.pi / np.mean(np.diff(tz)) == pytest.approx(p.omega_d, rel=1e-5)
    amp = residual_amplitude(p, r.phi, r.phi_dot)
    rate = -np.polyfit(t, np.log(amp), 1)[0]
    assert rate == pytest.approx(p.zeta * p.omega_n, rel=1e-6)


def test_paper_parameters() -> None:
    """The pendulum every paper entry uses swings and decays as the printed numbers say: period
    of l_f = 0.04 m at g = 9.81 and eq. 21's zeta = 6.06e-4, both measured on a simulated free
    decay, not read off the fields."""
    assert eq21_zeta(0.37, 1.0067e-6, 0.486) == pytest.approx(6.06e-4, rel=1e-3)
    p = paper_params()
    dt = 1e-3
    t = np.arange(40001) * dt  # 40 s: ~100 periods, amplitude falls ~4 %
    r = simulate_linear(p, Excitation.translation(t, np.zeros_like(t)), (0.05, 0.0))
    up = np.flatnonzero((r.phi[:-1] < 0) & (r.phi[1:] >= 0))
    tz = t[up] - r.phi[up] * dt / (r.phi[up + 1] - r.phi[up])
    w_printed = math.sqrt(9.81 / 0.04)
    assert 2 * math.pi / np.mean(np.diff(tz)) == pytest.approx(
        w_printed * math.sqrt(1 - 6.06e-4**2), rel=1e-5
    )
    peaks = np.array([np.max(np.abs(r.phi[a:b])) for a, b in zip(up[:-1], up[1:], strict=True)])
    rate = -np.polyfit(tz[:-1], np.log(peaks), 1)[0]  # envelope decay rate zeta w_n, 1/s
    assert rate == pytest.approx(6.06e-4 * w_printed, rel=2e-3)
    # The water tank's first mode is within 0.3 % of the paper's l_f = 0.04 m pendulum
    assert cylinder_omega(0.073, 0.1) == pytest.approx(w_printed, rel=3e-3)
    assert container_params(0.073, 0.1).length == pytest.approx(0.04, rel=6e-3)


def test_tilt_lever_sign_differs_between_readings() -> None:
    p = paper_params()
    _, bc = state_space(p, "consistent")
    _, bp = state_space(p, "paper")
    lever = p.pivot_distance * math.sin(p.pivot_angle) / p.length
    assert bc[1, 2] == pytest.approx(lever) and bp[1, 2] == pytest.approx(-lever)
    assert abs(lever) == pytest.approx(1.997, abs=1e-3)


@pytest.mark.parametrize(
    ("kw", "name"),
    [({"omega_n": -1.0, "zeta": 0.1}, "omega_n"), ({"omega_n": 1.0, "zeta": 1.5}, "zeta")],
)
def test_bad_parameters_name_themselves(kw: dict, name: str) -> None:
    with pytest.raises(ValueError, match=name):
        SloshParams(**kw)


@pytest.mark.parametrize(
    "lam", [np.exp(-3.6e-5 + 0.0156j), np.exp(-0.15 + 0.3j), 0.5 + 0.1j, np.exp(-1e-9 + 0.01j)]
)
def test_the_vectorised_first_order_recursion_is_the_plain_loop(lam: complex) -> None:
    """z_{k+1} = lam z_k + f_k, blocked and vectorised, against the loop it replaces (to 1e-12
    relative)."""
    from planner.slosh.linear import first_order_recursion

    rng = np.random.default_rng(1)
    f = rng.normal(size=3000) + 1j * rng.normal(size=3000)
    z, ref = 0.3 - 0.2j, np.empty(3000, dtype=complex)
    for k in range(3000):
        z = lam * z + f[k]
        ref[k] = z
    got = first_order_recursion(lam, f, 0.3 - 0.2j)
    assert np.max(np.abs(got - ref)) <= 1e-12 * np.max(np.abs(ref))
