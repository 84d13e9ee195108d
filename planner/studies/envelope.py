"""The Cartesian speed / acceleration envelope a robot allows along a fixed path (the carried frame
translating, its orientation fixed; the robot's kinematics are the caller's).

Why: the min-time plans were limited to the paper's own peak (1.39 m/s^2, 52.3 m/s^3), a choice, not
a robot limit. With the orientation fixed the flange only translates, so along segment direction u
  q' = g(s) v,   q'' = g(s) a + g'(s) v^2,   g(s) = J(q(s))^-1 (u; 0)  (rad/m), g' = dg/ds,
and a joint speed limit qd_max and acceleration limit qdd_max give, at every path point and joint,
  v <= qd_max / |g_i|   and   |g_i| a + |g'_i| v^2 <= qdd_max.
The envelope is the largest constant (v_max, a_max) inside both everywhere: v_max the speed bound's
minimum. For a_max, a rest-to-rest segment of length L under |a| <= a_max has v^2 <= 2 a_max min(s,
L - s) at every s, so
  a_max = min over s, joints of qdd_max / (|g_i| + |g'_i| 2 min(s, L - s))   (and v^2 <= v_max^2
  where smaller).
Rigorous for any plan that stops at the corners, and not padded for speeds the short segments never
reach. No joint jerk limit exists (UR publishes none; the bench's axes have none), so the robot
gives no j_max.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from planner.trajectory import xz_direction


@dataclass(frozen=True)
class Envelope:
    v_max: float  # m/s
    a_max: float  # m/s^2, v^2 term included (see the module doc)
    a_max_at_rest: float  # m/s^2: the bound without the v^2 term
    joint_gain_max: float  # rad/m: max |g_i| over the path
    limiting_joint: int  # 0-based joint index that sets a_max
    limiting_segment: int


def path_points(start, lengths, angles, per_segment: int = 200) -> list[np.ndarray]:
    """Container positions (n, 3) along each straight segment, ends included."""
    out, p = [], np.asarray(start, dtype=float)
    for length, th in zip(lengths, angles, strict=True):
        s = np.linspace(0.0, float(length), per_segment + 1)
        out.append(p + s[:, None] * xz_direction(float(th)))
        p = out[-1][-1]
    return out


def joint_gains(
    kin, geom, seed: np.ndarray, points: list[np.ndarray], angles
) -> list[tuple[np.ndarray, np.ndarray]]:
    """(g, g') per segment: joint rate per path speed (n, 6) rad/m and its derivative along s (n,
    6) rad/m^2."""
    out, q_seed = [], np.asarray(seed, dtype=float)
    for pts, th in zip(points, angles, strict=True):
        T = np.tile(np.eye(4), (pts.shape[0], 1, 1))
        T[:, :3, 3] = pts
        q = kin.joint_path(kin.flange_pose_for_container(T, geom), q_seed)
        q_seed = q[-1]
        twist = np.concatenate([xz_direction(float(th)), np.zeros(3)])
        g = np.linalg.solve(kin.jacobian(q), np.broadcast_to(twist, (q.shape[0], 6))[..., None])[
            ..., 0
        ]
        ds = np.linalg.norm(pts[1] - pts[0])
        out.append((g, np.gradient(g, ds, axis=0)))
    return out


def envelope(
    gains: list[tuple[np.ndarray, np.ndarray]], lengths, qd_max: np.ndarray, qdd_max: float
) -> Envelope:
    """The largest constant v_max, then a_max, that every joint allows at every path point
    (rest-to-rest)."""
    qd = np.asarray(qd_max, dtype=float)
    v_max = min(float(np.min(qd / np.maximum(np.abs(g), 1e-12))) for g, _ in gains)
    best, rest = (np.inf, -1, -1), np.inf
    for k, ((g, dg), length) in enumerate(zip(gains, lengths, strict=True)):
        s = np.linspace(0.0, float(length), g.shape[0])
        ag = np.maximum(np.abs(g), 1e-12)
        rest = min(rest, float(np.min(qdd_max / ag)))
        reach = 2.0 * np.minimum(s, float(length) - s)[:, None]  # v^2 <= a * reach
        bound = np.minimum(
            qdd_max / (ag + np.abs(dg) * reach),
            (qdd_max - np.abs(dg) * v_max**2) / ag + np.where(reach * rest > v_max**2, 0.0, np.inf),
        )
        i = np.unravel_index(np.argmin(bound), bound.shape)
        if bound[i] < best[0]:
            best = (float(bound[i]), int(i[1]), k)
    if not best[0] > 0.0:
        raise ValueError(
            f"the joints cannot accelerate at v_max = {v_max:.3f} m/s: lower the speed bound"
        )
    return Envelope(
        v_max, best[0], rest, max(float(np.max(np.abs(g))) for g, _ in gains), best[1], best[2]
    )
