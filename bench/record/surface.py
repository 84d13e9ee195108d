"""The liquid's free surface in a recording: a triangle mesh over the plant's polar snapshot
grid, riding on the vessel's actual pose, coloured by elevation (blue below the still level, red
above) — shared by both robots."""

from __future__ import annotations

import numpy as np

from bench.plant.liquid_rig import SURFACE_RINGS, SURFACE_SPOKES
from bench.record.recorder import RerunRecorder

STILL, HIGH, LOW = np.array([90, 170, 255]), np.array([255, 60, 40]), np.array([20, 40, 160])


def grid_triangles(rings: int = SURFACE_RINGS, spokes: int = SURFACE_SPOKES) -> np.ndarray:
    """(T, 3) vertex indices of `bench.plant.liquid_rig.surface_grid`: a fan around the centre
    (vertex 0), then two triangles per cell between consecutive rings (ring i's spoke j is vertex
    1 + (i-1) * spokes + j)."""
    tris = [(0, 1 + j, 1 + (j + 1) % spokes) for j in range(spokes)]
    for i in range(1, rings):
        a, b = 1 + (i - 1) * spokes, 1 + i * spokes
        for j in range(spokes):
            k = (j + 1) % spokes
            tris += [(a + j, b + j, b + k), (a + j, b + k, a + k)]
    return np.array(tris, dtype=np.uint32)


def height_colors(height: np.ndarray, full_scale: float) -> np.ndarray:
    """RGB (..., 3) uint8 of elevations: still-level blue, red at +full_scale, dark blue at
    -full_scale."""
    u = np.clip(height / full_scale, -1.0, 1.0)[..., None]
    rgb = np.where(u > 0, (1 - u) * STILL + u * HIGH, (1 + u) * STILL - u * LOW)
    return rgb.astype(np.uint8)


def log_surface_mesh(
    rec: RerunRecorder,
    entity: str,
    t: np.ndarray,
    points: np.ndarray,
    height: np.ndarray,
    still_depth: float,
    frames: np.ndarray,
    offset: np.ndarray | None = None,
    full_scale: float = 0.01,
) -> None:
    """points (P, 2) vessel frame, height (S, P) above the still level, frames (S, 4, 4) the
    vessel link's world pose at the snapshot times t (S,); `offset`: the plant's origin in that
    link's frame."""
    s, p = height.shape
    local = np.concatenate(
        [np.broadcast_to(points, (s, p, 2)), (still_depth + height)[..., None]], axis=2
    )
    if offset is not None:
        local = local + offset
    world = np.einsum("sij,spj->spi", frames[:, :3, :3], local) + frames[:, None, :3, 3]
    rec.log_mesh_over_time(entity, t, world, grid_triangles(), height_colors(height, full_scale))
