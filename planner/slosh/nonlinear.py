"""Eq. 18, the nonlinear pendulum, inputs linear between samples: classical RK4 on a substep grid
that divides the sample step (so the inputs' kinks fall on step boundaries and the method keeps its
4th order), or scipy's DOP853 as the reference. RK4 is the default: the timing study integrates eq.
18 some seventy times, and DOP853 through a Python right-hand side cost 1.2 s per run (80 of the
study's 95 s); RK4 on precomputed stage inputs agrees with it to ~1e-10 rad at a tenth of the time
(tests/planner/test_slosh_model.py).

consistent (from the pendulum in an accelerating, turning frame, z up):
  l phi'' = -l 2 zeta w (phi' - eta') - (g + a_pz) sin phi - a_px cos phi
  a_px = a_x - D [sin(th_g + eta) eta'' + cos(th_g + eta) eta'^2]
  a_pz = a_z + D [cos(th_g + eta) eta'' - sin(th_g + eta) eta'^2]
paper (eq. 18 as printed, divided by m_f l_f^2, d^2{(D cos th_g) eta}/dt^2 read as D cos th_g
eta''):
  l phi'' = -l 2 zeta w phi' cos phi - g sin phi - D cos th_g eta'' sin phi - D sin th_g eta'' cos
  phi
            - a_x cos phi + a_z sin phi
The printed "+ a sin(theta_a) sin" makes an upward acceleration soften the pendulum; physically it
stiffens it.
"""

from __future__ import annotations

import math

import numpy as np

from planner.slosh.excitation import Excitation
from planner.slosh.linear import VARIANTS, SloshResponse
from planner.slosh.params import SloshParams


def _rhs(p: SloshParams, exc: Excitation, variant: str):
    t0, h = float(exc.t[0]), exc.dt
    cols = np.column_stack([exc.ax, exc.az, exc.eta, exc.eta_dot, exc.eta_ddot])
    last = cols.shape[0] - 1
    c, length, d, thg, g = p.damping_per_mass, p.length, p.pivot_distance, p.pivot_angle, p.g

    def inputs(t: float) -> np.ndarray:
        x = (t - t0) / h
        k = min(max(int(x), 0), last - 1)
        f = min(max(x - k, 0.0), 1.0)
        return cols[k] * (1.0 - f) + cols[k + 1] * f

    def consistent(t: float, y: np.ndarray) -> list[float]:
        ax, az, eta, ed, edd = inputs(t)
        ang = thg + eta
        apx = ax - d * (np.sin(ang) * edd + np.cos(ang) * ed**2)
        apz = az + d * (np.cos(ang) * edd - np.sin(ang) * ed**2)
        s, co = np.sin(y[0]), np.cos(y[0])
        return [y[1], -c * (y[1] - ed) - ((g + apz) * s + apx * co) / length]

    def paper(t: float, y: np.ndarray) -> list[float]:
        ax, az, eta, ed, edd = inputs(t)
        s, co = np.sin(y[0]), np.cos(y[0])
        rot = d * edd * (np.cos(thg) * s + np.sin(thg) * co)
        return [y[1], -c * y[1] * co - (g * s + rot + ax * co - az * s) / length]

    return consistent if variant == "consistent" else paper


#: RK4 substep: (effective natural frequency) x h at most this; RK4's global error then is ~(w h)^4
#: ~ 1e-9 relative
RK4_WH = 0.005
METHODS = ("rk4", "dop853")


def _stage_inputs(p: SloshParams, exc: Excitation, variant: str, m: int):
    """Per half substep (2 m per sample step): the coefficients of phi'' = -c (w k_w - e) - (P sin +
    Q cos) / l.

    The stage inputs are the excitation interpolated linearly, exactly as the DOP853 right-hand
    side sees them."""
    n = exc.t.shape[0]
    x = np.linspace(0.0, n - 1.0, 2 * m * (n - 1) + 1)
    grid = np.arange(n, dtype=float)
    ax, az, eta, ed, edd = (
        np.interp(x, grid, col) for col in (exc.ax, exc.az, exc.eta, exc.eta_dot, exc.eta_ddot)
    )
    d, thg, g = p.pivot_distance, p.pivot_angle, p.g
    if variant == "consistent":
        ang = thg + eta
        P = g + az + d * (np.cos(ang) * edd - np.sin(ang) * ed**2)
        Q = ax - d * (np.sin(ang) * edd + np.cos(ang) * ed**2)
        e = ed
    else:
        P = g + d * edd * np.cos(thg) - az
        Q = d * edd * np.sin(thg) + ax
        e = np.zeros_like(ed)
    return P, Q, e


def _rk4(
    p: SloshParams, exc: Excitation, x0: tuple[float, float], variant: str, wh: float
) -> tuple[np.ndarray, np.ndarray]:
    length, c, h = p.length, p.damping_per_mass, exc.dt
    P, _, _ = _stage_inputs(p, exc, variant, 1)
    w_eff = math.sqrt(max(float(np.max(np.abs(P))), p.g) / length)  # the stiffest the pendulum gets
    m = max(1, math.ceil(w_eff * h / wh))
    P, Q, e = (a.tolist() for a in _stage_inputs(p, exc, variant, m))
    paper = variant == "paper"
    hs = h / m
    sin, cos = math.sin, math.cos

    def acc(ph: float, om: float, i: int) -> float:
        s, co = sin(ph), cos(ph)
        return -c * ((om * co if paper else om) - e[i]) - (P[i] * s + Q[i] * co) / length

    phi, w = float(x0[0]), float(x0[1])
    out_phi, out_w = [phi], [w]
    j = 0  # index of the half substep at the start of the current substep
    for _ in range(exc.t.shape[0] - 1):
        for _ in range(m):
            k1p, k1w = w, acc(phi, w, j)
            k2p, k2w = w + 0.5 * hs * k1w, acc(phi + 0.5 * hs * k1p, w + 0.5 * hs * k1w, j + 1)
            k3p, k3w = w + 0.5 * hs * k2w, acc(phi + 0.5 * hs * k2p, w + 0.5 * hs * k2w, j + 1)
            k4p, k4w = w + hs * k3w, acc(phi + hs * k3p, w + hs * k3w, j + 2)
            phi += hs / 6.0 * (k1p + 2.0 * k2p + 2.0 * k3p + k4p)
            w += hs / 6.0 * (k1w + 2.0 * k2w + 2.0 * k3w + k4w)
            j += 2
        out_phi.append(phi)
        out_w.append(w)
    return np.array(out_phi), np.array(out_w)


def simulate_nonlinear(
    p: SloshParams,
    exc: Excitation,
    x0: tuple[float, float] = (0.0, 0.0),
    variant: str = "consistent",
    rtol: float = 1e-10,
    atol: float = 1e-12,
    method: str = "rk4",
    rk4_wh: float = RK4_WH,
) -> SloshResponse:
    """Eq. 18 on the excitation's grid. rk4: fixed substeps with (stiffest w) x h <= `rk4_wh`
    (rtol/atol unused); dop853: adaptive, with max_step one sample so the kinks of the
    interpolated input are seen."""
    if variant not in VARIANTS:
        raise ValueError(f"variant = {variant!r}: must be one of {VARIANTS}")
    if method not in METHODS:
        raise ValueError(f"method = {method!r}: must be one of {METHODS}")
    if not (0.0 < rtol < 1.0):
        raise ValueError(f"rtol = {rtol}: must be in (0, 1)")
    if method == "rk4":
        if not (0.0 < rk4_wh <= 0.5):
            raise ValueError(f"rk4_wh = {rk4_wh}: must be in (0, 0.5]")
        phi, w = _rk4(p, exc, x0, variant, rk4_wh)
        if not (np.all(np.isfinite(phi)) and np.all(np.isfinite(w))):
            raise RuntimeError("RK4: eq. 18 diverged (non-finite state)")
        return SloshResponse(exc.t, phi, w, exc.eta)
    from scipy.integrate import solve_ivp  # only the DOP853 check needs it (0.3 s to import)

    sol = solve_ivp(
        _rhs(p, exc, variant),
        (float(exc.t[0]), float(exc.t[-1])),
        np.asarray(x0, dtype=float),
        method="DOP853",
        t_eval=exc.t,
        rtol=rtol,
        atol=atol,
        max_step=exc.dt,
    )
    if not sol.success:
        raise RuntimeError(f"DOP853 failed: {sol.message}")
    return SloshResponse(exc.t, sol.y[0], sol.y[1], exc.eta)
