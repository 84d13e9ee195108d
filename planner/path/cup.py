"""Distance from the ladle's tilt centre to the cup edge: nearest point of a convex polygon,
vectorised."""

from __future__ import annotations

import numpy as np

from planner.path.layout import Cup


def nearest_edge_point(points: np.ndarray, cup: Cup) -> tuple[np.ndarray, np.ndarray]:
    """(nearest boundary point (..., 2), distance (...,)) from each point to the polygon's
    boundary."""
    q, d, _ = nearest_edge(points, cup)
    return q, d


def outward_normals(cup: Cup) -> np.ndarray:
    """Unit outward normal of each edge i (vertex i to i+1) of the counter-clockwise polygon, (k,
    2)."""
    e = np.roll(cup.vertices, -1, axis=0) - cup.vertices
    return np.column_stack([e[:, 1], -e[:, 0]]) / np.hypot(e[:, 0], e[:, 1])[:, None]


def nearest_edge(points: np.ndarray, cup: Cup) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(nearest boundary point (..., 2), distance (...,)) from each point to the polygon's boundary.

    Points inside the polygon get their distance to the boundary too (the observer then pushes them
    out through the nearest edge, which is the shortest way out of a convex set). One pass per edge
    keeps the arrays flat (a polygon has few edges, a swarm many points).
    """
    p = np.asarray(points, dtype=float)
    px, pz = p[..., 0], p[..., 1]
    best = np.full(px.shape, np.inf)
    qx, qz = np.zeros(px.shape), np.zeros(px.shape)
    edge = np.zeros(px.shape, dtype=np.int64)
    a = cup.vertices
    for i in range(len(a)):
        ax, az = a[i]
        ex, ez = a[(i + 1) % len(a)] - a[i]
        t = np.clip(((px - ax) * ex + (pz - az) * ez) / (ex * ex + ez * ez), 0.0, 1.0)
        cx, cz = ax + t * ex, az + t * ez
        d2 = (px - cx) ** 2 + (pz - cz) ** 2
        take = d2 < best
        best = np.where(take, d2, best)
        qx, qz = np.where(take, cx, qx), np.where(take, cz, qz)
        edge = np.where(take, i, edge)
    return np.stack([qx, qz], axis=-1), np.sqrt(best), edge


def inside(points: np.ndarray, cup: Cup) -> np.ndarray:
    """True strictly inside the (convex, counter-clockwise) polygon."""
    p = np.asarray(points, dtype=float)[..., None, :]
    a = cup.vertices
    e = np.roll(a, -1, axis=0) - a
    cross = e[:, 0] * (p[..., 1] - a[:, 1]) - e[:, 1] * (p[..., 0] - a[:, 0])
    return np.all(cross > 0, axis=-1)


def clearance(points: np.ndarray, cup: Cup) -> np.ndarray:
    """Signed distance to the cup edge (m): negative inside the cup."""
    _, d = nearest_edge_point(points, cup)
    return np.where(inside(points, cup), -d, d)
