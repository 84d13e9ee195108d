"""Slosh along a path of straight segments: each segment's profile drives eq. 19, the state carried
across corners.

Each segment is sampled on its own uniform grid with step <= dt that ends exactly at the segment's
end, so the state handed to the next segment is the exact state at the corner (first-order hold on
the sampled acceleration).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from planner.slosh.excitation import Excitation
from planner.slosh.linear import simulate_linear
from planner.slosh.metrics import residual_amplitude
from planner.slosh.nonlinear import simulate_nonlinear
from planner.slosh.params import SloshParams
from planner.trajectory import SegmentProfile, Trajectory


@dataclass(frozen=True)
class SegmentRun:
    t: np.ndarray  # (N,) s from the segment's start
    phi: np.ndarray  # rad
    phi_dot: np.ndarray  # rad/s
    peak: float  # max |phi| during the segment, rad
    residual: float  # amplitude of the free slosh left at the segment's end, rad

    @property
    def end_state(self) -> tuple[float, float]:
        return float(self.phi[-1]), float(self.phi_dot[-1])


def segment_grid(duration: float, dt: float) -> np.ndarray:
    """Uniform grid on [0, duration] with step <= dt that hits both ends."""
    if not duration > 0.0:
        raise ValueError(f"duration = {duration} s: must be > 0")
    if not dt > 0.0:
        raise ValueError(f"dt = {dt} s: must be > 0")
    n = max(2, math.ceil(duration / dt - 1e-9))
    return np.linspace(0.0, duration, n + 1)


def segment_response(
    p: SloshParams,
    profile: SegmentProfile,
    theta_a: float,
    x0: tuple[float, float] = (0.0, 0.0),
    dt: float = 1e-3,
    variant: str = "consistent",
) -> SegmentRun:
    """Eq. 19 through one segment of direction theta_a (a_x = a cos theta_a), from slosh state
    x0."""
    t = segment_grid(profile.duration, dt)
    _, _, a = profile.evaluate(t)
    r = simulate_linear(p, Excitation.along_path(t, a, theta_a), x0, variant=variant)
    return SegmentRun(
        t,
        r.phi,
        r.phi_dot,
        float(np.max(np.abs(r.phi))),
        float(residual_amplitude(p, r.phi[-1], r.phi_dot[-1])),
    )


@dataclass(frozen=True)
class PathRun:
    t: np.ndarray  # (N,) s, from the motion's start (not uniform across segment boundaries)
    phi: np.ndarray
    phi_dot: np.ndarray
    segment: np.ndarray  # (N,) int, -1 after arrival
    arrival: float  # s
    peak_motion: float  # max |phi| while moving
    peak_after: float  # max |phi| after arrival, over the tail
    residual: float  # free-slosh amplitude at arrival


def path_response(
    p: SloshParams,
    profiles: Sequence[SegmentProfile],
    angles: Sequence[float],
    dt: float = 1e-3,
    tail: float = 2.0,
    x0: tuple[float, float] = (0.0, 0.0),
    variant: str = "consistent",
) -> PathRun:
    """The segments one after the other, then `tail` seconds at rest (free decay, integrated
    exactly)."""
    if len(profiles) != len(angles):
        raise ValueError(
            f"profiles ({len(profiles)}) and angles ({len(angles)}): must have the same length"
        )
    ts, phis, dphis, segs = [], [], [], []
    t0, state = 0.0, x0
    for i, (prof, th) in enumerate(zip(profiles, angles, strict=True)):
        run = segment_response(p, prof, float(th), state, dt, variant)
        sl = slice(0 if i == 0 else 1, None)
        ts.append(t0 + run.t[sl])
        phis.append(run.phi[sl])
        dphis.append(run.phi_dot[sl])
        segs.append(np.full(run.t[sl].size, i))
        t0 += prof.duration
        state = run.end_state
    peak_motion = float(max(np.max(np.abs(x)) for x in phis))
    residual = float(residual_amplitude(p, *state))
    if tail > 0.0:
        tt = segment_grid(tail, dt)
        free = simulate_linear(
            p, Excitation.translation(tt, np.zeros_like(tt)), state, variant=variant
        )
        ts.append(t0 + tt[1:])
        phis.append(free.phi[1:])
        dphis.append(free.phi_dot[1:])
        segs.append(np.full(tt.size - 1, -1))
    phi = np.concatenate(phis)
    seg = np.concatenate(segs)
    after = phi[seg < 0]
    return PathRun(
        np.concatenate(ts),
        phi,
        np.concatenate(dphis),
        seg,
        t0,
        peak_motion,
        float(np.max(np.abs(after))) if after.size else 0.0,
        residual,
    )


def trajectory_response(
    p: SloshParams, traj: Trajectory, model: str = "linear", variant: str = "consistent"
):
    """The bench's sampled trajectory through eq. 19 (linear) or eq. 18 (nonlinear, sees a_z and
    tilt fully)."""
    exc = Excitation.from_trajectory(traj)
    if model == "linear":
        return simulate_linear(p, exc, variant=variant)
    if model == "nonlinear":
        return simulate_nonlinear(p, exc, variant=variant, rtol=1e-9, atol=1e-11)
    raise ValueError(f"model = {model!r}: must be 'linear' or 'nonlinear'")
