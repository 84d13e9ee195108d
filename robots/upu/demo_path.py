"""A smooth rest-to-rest test path through the workspace that moves all four DOF (minimum-jerk
segments).

Used by the PyBullet tracking test and the rerun recording; the real paths come from the planner.
"""

from __future__ import annotations

import numpy as np

from robots.upu.geometry import DEG, MM

# (ox, oy, oz, gamma) waypoints in mm and degrees (converted once below): the paper's start and goal
# (-140, -690) -> (-65, -545) with a tilt and a lateral excursion between them.
_WAYPOINTS_MM_DEG = np.array(
    [
        [-140.0, 0.0, -690.0, 20.0],
        [-120.0, 30.0, -760.0, -10.0],
        [-90.0, -40.0, -600.0, 45.0],
        [-65.0, 0.0, -545.0, 20.0],
    ]
)
WAYPOINTS = _WAYPOINTS_MM_DEG * np.array([MM, MM, MM, DEG])


def _min_jerk(s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Position, velocity and acceleration of 10 s^3 - 15 s^4 + 6 s^5 per unit of s."""
    p = s**3 * (10 - 15 * s + 6 * s**2)
    v = 30 * s**2 * (1 - s) ** 2
    a = 60 * s * (1 - s) * (1 - 2 * s)
    return p, v, a


def demo_path(
    t: np.ndarray, duration: float = 10.0, waypoints: np.ndarray = WAYPOINTS
) -> tuple[np.ndarray, np.ndarray]:
    """Pose and pose rate at times t (s), shape (len(t), 4) each; rest at both ends and at every
    waypoint."""
    t = np.clip(np.asarray(t, dtype=float), 0.0, duration)
    nseg = len(waypoints) - 1
    seg_t = duration / nseg
    k = np.minimum((t // seg_t).astype(int), nseg - 1)
    s = (t - k * seg_t) / seg_t
    p, v, _ = _min_jerk(s)
    delta = waypoints[k + 1] - waypoints[k]
    return waypoints[k] + p[:, None] * delta, v[:, None] * delta / seg_t
