"""Split a sampled planar path into straight segments at its corners (the paper's sec. 5.2.1: a
0.005 m arc is treated as a corner of a polyline, each straight piece then planned rest to rest).

Method: Douglas-Peucker simplification with a deviation tolerance `tol` (a chord replaces every run
of samples that stays within tol of it), then consecutive chords whose directions differ by less
than `angle_threshold` are merged (they are one straight segment). A chord shorter than `min_length`
is an arc, not a segment (the paper's 0.005 m): its neighbours are extended to meet, which is the
paper's "straight-line processing". What remains turns by >= angle_threshold at each vertex: a
corner. Points are (x, z) in the vertical plane; angles are atan2(dz, dx), the paper's theta_a.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

DEFAULT_TOL = 5e-4  # m
DEFAULT_ANGLE = math.radians(10.0)  # rad
DEFAULT_MIN_LENGTH = 5e-3  # m: the paper's arc length


@dataclass(frozen=True)
class Segment:
    start: np.ndarray  # (2,) m
    end: np.ndarray  # (2,) m
    first: int  # index of the first sample
    last: int  # index of the last sample

    @property
    def length(self) -> float:
        return float(np.hypot(*(self.end - self.start)))

    @property
    def angle(self) -> float:
        d = self.end - self.start
        return float(math.atan2(d[1], d[0]))


def _douglas_peucker(pts: np.ndarray, tol: float) -> list[int]:
    keep = {0, len(pts) - 1}
    stack = [(0, len(pts) - 1)]
    while stack:
        i, j = stack.pop()
        if j <= i + 1:
            continue
        chord = pts[j] - pts[i]
        norm = float(np.hypot(*chord))
        rel = pts[i + 1 : j] - pts[i]
        dist = (
            np.abs(chord[0] * rel[:, 1] - chord[1] * rel[:, 0]) / norm
            if norm > 0
            else np.hypot(*rel.T)
        )
        k = int(np.argmax(dist))
        if dist[k] > tol:
            keep.add(i + 1 + k)
            stack += [(i, i + 1 + k), (i + 1 + k, j)]
    return sorted(keep)


def _wrap(x: float) -> float:
    return (x + math.pi) % (2.0 * math.pi) - math.pi


def _intersect(p0: np.ndarray, p1: np.ndarray, q0: np.ndarray, q1: np.ndarray) -> np.ndarray | None:
    """Where the line p0-p1 meets the line q0-q1 (None if parallel)."""
    d, e = p1 - p0, q1 - q0
    den = d[0] * e[1] - d[1] * e[0]
    if abs(den) < 1e-12 * (np.hypot(*d) * np.hypot(*e) + 1e-300):
        return None
    t = ((q0 - p0)[0] * e[1] - (q0 - p0)[1] * e[0]) / den
    return p0 + t * d


def _absorb_arcs(verts: list[np.ndarray], idx: list[int], min_length: float) -> None:
    """Replace every interior chord shorter than min_length by the meeting point of its
    neighbours (in place)."""
    while len(verts) > 3:
        lens = [float(np.hypot(*(b - a))) for a, b in zip(verts[:-1], verts[1:], strict=True)]
        inner = [k for k in range(1, len(lens) - 1) if lens[k] < min_length]
        if not inner:
            return
        k = min(inner, key=lambda m: lens[m])
        x = _intersect(verts[k - 1], verts[k], verts[k + 1], verts[k + 2])
        verts[k : k + 2] = [0.5 * (verts[k] + verts[k + 1]) if x is None else x]
        idx[k : k + 2] = [(idx[k] + idx[k + 1]) // 2]


def split_at_corners(
    points: np.ndarray,
    tol: float = DEFAULT_TOL,
    angle_threshold: float = DEFAULT_ANGLE,
    min_length: float = DEFAULT_MIN_LENGTH,
) -> list[Segment]:
    """Straight segments of a sampled (N, 2) path, cut where it turns by >= angle_threshold."""
    pts = np.asarray(points, dtype=float)
    if pts.ndim != 2 or pts.shape[1] != 2 or pts.shape[0] < 2:
        raise ValueError(f"points has shape {pts.shape}: must be (N >= 2, 2)")
    if not tol > 0.0:
        raise ValueError(f"tol = {tol} m: must be > 0")
    if not (0.0 < angle_threshold < math.pi):
        raise ValueError(f"angle_threshold = {angle_threshold} rad: must be in (0, pi)")
    idx = _douglas_peucker(pts, tol)
    merged = [idx[0]]
    for k in idx[1:-1]:
        a_in = math.atan2(*(pts[k] - pts[merged[-1]])[::-1])
        nxt = idx[idx.index(k) + 1]
        a_out = math.atan2(*(pts[nxt] - pts[k])[::-1])
        if abs(_wrap(a_out - a_in)) >= angle_threshold:
            merged.append(k)
    merged.append(idx[-1])
    if not min_length >= 0.0:
        raise ValueError(f"min_length = {min_length} m: must be >= 0")
    verts = [pts[i] for i in merged]
    _absorb_arcs(verts, merged, min_length)
    verts = _refit(pts, merged, verts)
    return [
        Segment(verts[k], verts[k + 1], merged[k], merged[k + 1]) for k in range(len(verts) - 1)
    ]


def _refit(pts: np.ndarray, idx: list[int], verts: list[np.ndarray]) -> list[np.ndarray]:
    """Each segment's line fitted (total least squares) to the middle 60 % of its samples, clear
    of the arcs; corners where neighbouring lines meet, ends projected onto their line. Chord
    vertices sit on the arcs and tilt a short segment's direction; the fitted lines do not."""
    lines = []
    for i, j in zip(idx[:-1], idx[1:], strict=True):
        lo, hi = i + (j - i) // 5, j - (j - i) // 5
        sub = pts[lo : hi + 1] if hi - lo >= 2 else pts[i : j + 1]
        c = sub.mean(axis=0)
        d = np.linalg.svd(sub - c)[2][0]
        lines.append((c, d if d @ (pts[j] - pts[i]) >= 0 else -d))
    out = [lines[0][0] + ((pts[idx[0]] - lines[0][0]) @ lines[0][1]) * lines[0][1]]
    for (c0, d0), (c1, d1), v in zip(lines[:-1], lines[1:], verts[1:-1], strict=True):
        x = _intersect(c0, c0 + d0, c1, c1 + d1)
        out.append(v if x is None else x)
    c, d = lines[-1]
    out.append(c + ((pts[idx[-1]] - c) @ d) * d)
    return out
