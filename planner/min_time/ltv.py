"""The pendulum with the effective-gravity term kept: linear time-varying in phi, and the eq.-18
check of a plan.

Why: eq. 19 drops (a_z / l) phi. On a fixed path a_z(t) = a(t) sin(theta_a) is known once the timing
is, so the linearised eq. 18 (consistent signs, z up, no tilt) is linear in phi with a time-varying
stiffness:
  phi'' = -2 zeta w phi' - w^2(t) phi - (cos theta_a / l) a(t),   w^2(t) = (g + a(t) sin theta_a) /
  l.
An upward acceleration stiffens the pendulum. With theta_a = 0 this is eq. 19 exactly. Here: w^2(t)
on a grid (`stiffness`), the LTV model integrated exactly per step with w^2 frozen on each step
(`simulate_ltv`), and the full nonlinear eq. 18 along a path of segments
(`nonlinear_path_response`).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from planner.slosh.excitation import Excitation
from planner.slosh.metrics import residual_amplitude
from planner.slosh.nonlinear import simulate_nonlinear
from planner.slosh.params import SloshParams
from planner.slosh.path import PathRun, segment_grid
from planner.trajectory import SegmentProfile

StiffnessSchedule = Callable[
    [float, int], np.ndarray
]  # (duration T, steps M) -> w^2 on each step, (M,)


def stiffness(p: SloshParams, a: np.ndarray, sin_th: float) -> np.ndarray:
    """w^2 = (g + a sin theta_a) / l: the effective gravity along the pendulum, per sample
    (1/s^2)."""
    return (p.g + sin_th * np.asarray(a, dtype=float)) / p.length


def schedule_from(
    p: SloshParams, prof: SegmentProfile | None, sin_th: float, a_max: float
) -> StiffnessSchedule:
    """w^2 on M equal steps of a duration T, from a previous timing of the segment in unit time.

    Its acceleration is rescaled by (T_prev / T)^2 (the same shape run faster or slower), clipped to
    a_max: at the fixed point T = T_prev and the schedule is the plan's own. None: the constant
    w_n^2 (eq. 19).
    """

    def w2(duration: float, m: int) -> np.ndarray:
        if prof is None or sin_th == 0.0:
            return np.full(m, p.omega_n**2)
        tau = (np.arange(m) + 0.5) / m
        a = prof.evaluate(tau * prof.duration)[2] * (prof.duration / duration) ** 2
        return stiffness(p, np.clip(a, -a_max, a_max), sin_th)

    return w2


def jerk_steps(
    p: SloshParams, cos_th: float, h: float | np.ndarray, w2: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Exact zero-order-hold steps (Ad (M, 5, 5), Bd (M, 5)) of x = (s, v, a, phi, phi') with jerk
    input, one per w^2 value, in closed form (a batched expm of the 6x6 system costs ~1 ms a step
    here; this ~1 us).

    Over a step a = a0 + j t is linear, so x_p = (phi, phi') gets e^{Ah} x_p + G1 b a0 + G2 b j with
    G1 = int_0^h e^{As} ds = A^-1 (e^{Ah} - I), G2 = int_0^h e^{As} (h - s) ds = A^-1 (G1 - h I), b
    = (0, -cos/l).
    """
    w2 = np.asarray(w2, dtype=float)
    m, c = w2.size, p.damping_per_mass
    sig = 0.5 * c
    wd = np.sqrt(w2 - sig**2)
    dec, co, si = np.exp(-sig * h), np.cos(wd * h), np.sin(wd * h) / wd
    e = np.empty(
        (m, 2, 2)
    )  # e^{Ah} = e^{-sig h} [cos I + sin/wd (A + sig I)], A = [[0, 1], [-w2, -c]]
    e[:, 0, 0], e[:, 0, 1] = dec * (co + sig * si), dec * si
    e[:, 1, 0], e[:, 1, 1] = -dec * w2 * si, dec * (co - sig * si)
    inv = np.empty((m, 2, 2))  # A^-1 = [[-c, -1], [w2, 0]] / w2
    inv[:, 0, 0], inv[:, 0, 1], inv[:, 1, 0], inv[:, 1, 1] = -c / w2, -1.0 / w2, 1.0, 0.0
    eye = np.eye(2)
    g1 = inv @ (e - eye)
    g2 = inv @ (
        g1 - np.broadcast_to(np.asarray(h, dtype=float), (m,))[:, None, None] * eye
    )  # h: one or per step
    b = np.array([0.0, -cos_th / p.length])
    ad = np.zeros((m, 5, 5))
    ad[:, 0, 0] = ad[:, 1, 1] = ad[:, 2, 2] = 1.0
    ad[:, 0, 1] = ad[:, 1, 2] = h
    ad[:, 0, 2] = h * h / 2.0
    ad[:, 3:, 3:] = e
    ad[:, 3:, 2] = g1 @ b
    bd = np.zeros((m, 5))
    bd[:, 0], bd[:, 1], bd[:, 2] = h**3 / 6.0, h * h / 2.0, h
    bd[:, 3:] = g2 @ b
    return ad, bd


def simulate_ltv(
    p: SloshParams,
    t: np.ndarray,
    a: np.ndarray,
    theta_a: float,
    x0: tuple[float, float] = (0.0, 0.0),
) -> tuple[np.ndarray, np.ndarray]:
    """The LTV pendulum along direction theta_a on a uniform grid: a linear between samples, w^2
    frozen per step at its mid-step value. Returns (phi, phi')."""
    t, a = np.asarray(t, dtype=float), np.asarray(a, dtype=float)
    h = float(t[1] - t[0])
    w2 = stiffness(p, 0.5 * (a[1:] + a[:-1]), float(np.sin(theta_a)))
    ad, bd = jerk_steps(
        p, float(np.cos(theta_a)), h, w2
    )  # a linear on the step: its slope is the "jerk"
    phi_m, g1 = ad[:, 3:, 3:], bd[:, 3:] / h
    g0 = ad[:, 3:, 2] - g1
    x = np.empty((t.size, 2))
    x[0] = x0
    for k in range(t.size - 1):
        x[k + 1] = phi_m[k] @ x[k] + g0[k] * a[k] + g1[k] * a[k + 1]
    return x[:, 0], x[:, 1]


def ltv_segment_end(
    p: SloshParams, prof: SegmentProfile, theta_a: float, x0: tuple[float, float], dt: float
) -> tuple[float, float, float]:
    """(peak |phi|, end phi, end phi') of one segment through the LTV model, its own a(t) setting
    w^2."""
    t = segment_grid(prof.duration, dt)
    phi, dphi = simulate_ltv(p, t, prof.evaluate(t)[2], theta_a, x0)
    return float(np.max(np.abs(phi))), float(phi[-1]), float(dphi[-1])


def nonlinear_path_response(
    p: SloshParams,
    profiles: Sequence[SegmentProfile],
    angles: Sequence[float],
    dt: float = 5e-4,
    tail: float = 2.0,
    rtol: float = 1e-10,
) -> PathRun:
    """Eq. 18 (consistent signs, a_x and a_z, no tilt) segment by segment on grids that hit each
    corner, then `tail` s of free (nonlinear) slosh. The same fields as the linear
    `path_response`."""
    if len(profiles) != len(angles):
        raise ValueError(
            f"profiles ({len(profiles)}) and angles ({len(angles)}): must have the same length"
        )
    ts, phis, dphis, segs = [], [], [], []
    t0, state = 0.0, (0.0, 0.0)
    pieces = [(prof, float(th)) for prof, th in zip(profiles, angles, strict=True)]
    if tail > 0.0:
        pieces.append((None, 0.0))
    for i, (prof, th) in enumerate(pieces):
        t = segment_grid(prof.duration if prof is not None else tail, dt)
        acc = prof.evaluate(t)[2] if prof is not None else np.zeros_like(t)
        r = simulate_nonlinear(
            p, Excitation.along_path(t, acc, th), state, rtol=rtol, atol=rtol * 1e-2
        )
        sl = slice(0 if i == 0 else 1, None)
        ts.append(t0 + t[sl])
        phis.append(r.phi[sl])
        dphis.append(r.phi_dot[sl])
        segs.append(np.full(t[sl].size, i if prof is not None else -1))
        if prof is not None:
            t0 += prof.duration
            state = (float(r.phi[-1]), float(r.phi_dot[-1]))
            arrival_state = state
    phi, seg = np.concatenate(phis), np.concatenate(segs)
    after = phi[seg < 0]
    return PathRun(
        np.concatenate(ts),
        phi,
        np.concatenate(dphis),
        seg,
        t0,
        float(np.max(np.abs(phi[seg >= 0]))),
        float(np.max(np.abs(after))) if after.size else 0.0,
        float(residual_amplitude(p, *arrival_state)),
    )


def nonlinear_check(
    p: SloshParams, profiles: Sequence[SegmentProfile], angles: Sequence[float], dt: float = 5e-4
) -> tuple[float, float]:
    """(peak |phi| while moving, residual amplitude at arrival) in eq. 18 on the same per-segment
    grids as `nonlinear_path_response` (tail 0), by `simulate_nonlinear`'s fixed-step RK4: its
    error (~(w h)^4, ~1e-9 rad) is far below the planner's SAFETY room."""
    if len(profiles) != len(angles):
        raise ValueError(
            f"profiles ({len(profiles)}) and angles ({len(angles)}): must have the same length"
        )
    peak, state = 0.0, (0.0, 0.0)
    for prof, th in zip(profiles, angles, strict=True):
        t = segment_grid(prof.duration, dt)
        r = simulate_nonlinear(p, Excitation.along_path(t, prof.evaluate(t)[2], th), state)
        peak = max(peak, float(np.max(np.abs(r.phi))))
        state = (float(r.phi[-1]), float(r.phi_dot[-1]))
    return peak, float(residual_amplitude(p, *state))
