"""The paper's two observers (secs. 3.2, 3.3), vectorised over particles.

Distance observer: a point nearer than r to the cup edge moves out in 1 mm steps along the ray from
its nearest cup-edge point (the paper's step (b), read with ox0 - pcx in the slope, is that ray; as
printed the line misses the point unless pcx = 0). Angle observer: walking the path from the start
with the tilt carried along, a point that is singular at the current tilt takes the nearest
non-singular tilt on the 0.1 deg grid, searching up and down at once (up first on a tie, as the
paper's (a) before (b)), never above gamma0 nor below gamma_min.
"""

from __future__ import annotations

import math

import numpy as np

from planner.path.cup import inside, nearest_edge, nearest_edge_point, outward_normals
from planner.path.layout import Cup
from planner.path.singular import Predicate


def distance_observer(
    points: np.ndarray, cup: Cup, r: float, step: float | None, grid: float | None
) -> np.ndarray:
    """Points (..., 2) with every one at >= r from the cup edge; others returned unchanged (bit for
    bit).

    step: the push increment (paper 1 mm); None pushes to r exactly (plus 1 nm). grid: round the
    pushed point to this grid, taking one more step where rounding would fall back inside r
    (rounding moves < step).
    """
    p = np.array(points, dtype=float)
    centre = cup.vertices.mean(axis=0)
    reach = float(np.max(np.hypot(*(cup.vertices - centre).T)))
    near = (
        np.hypot(p[..., 0] - centre[0], p[..., 1] - centre[1]) < r + reach
    )  # cheap bound: others are clear
    if not np.any(near):
        return p
    q, d, edge = nearest_edge(p[near], cup)
    ins = inside(p[near], cup)
    sel = (d < r) | ins
    if not np.any(sel):
        return p
    bad = np.zeros(p.shape[:-1], dtype=bool)
    bad[near] = sel
    pb, qb, db, ib, eb = p[bad], q[sel], d[sel], ins[sel], edge[sel]
    u = np.where(db[:, None] > 0, (pb - qb) / np.maximum(db, 1e-300)[:, None], 0.0)
    u = np.where(ib[:, None], -u, u)  # inside: leave through the nearest edge
    deg = db < 1e-12  # on the edge (to 1 pm): the direction to
    if np.any(deg):  # q is noise, use the edge's outward normal
        u[deg] = outward_normals(cup)[eb[deg]]
        db[deg] = 0.0
    start = np.where(ib & ~deg, -db, db)  # signed distance along u from q
    if step is None:
        out = qb + (r + 1e-9) * u
    else:
        k = np.ceil((r - start) / step - 1e-12)
        out = qb + (start + k * step)[:, None] * u
        if grid is not None:
            out_r = np.round(out / grid) * grid
            fall = nearest_edge_point(out_r, cup)[1] < r
            again = qb + (start + (k + 1) * step)[:, None] * u
            out = np.where(fall[:, None], np.round(again / grid) * grid, out_r)
    p[bad] = out
    return p


def tilt_levels(gamma0: float, gamma_min: float, tilt_step: float) -> np.ndarray:
    """The tilts the observer can take: gamma0 - k * tilt_step, k = 0 .. K-1, all >= gamma_min."""
    if not tilt_step > 0:
        raise ValueError(f"tilt_step = {tilt_step}: must be > 0 rad")
    if not gamma_min <= gamma0:
        raise ValueError(f"gamma_min = {gamma_min}: must be <= gamma0 = {gamma0} rad")
    k = int(math.floor((gamma0 - gamma_min) / tilt_step + 1e-9)) + 1
    return gamma0 - tilt_step * np.arange(k)


def _nearest_feasible(feasible: np.ndarray, current: np.ndarray) -> np.ndarray:
    """Index of the nearest True in each row of feasible (s, K) to current (s,), smaller index (=
    higher tilt, the paper's up search) first on a tie; -1 where a row has none."""
    k = np.arange(feasible.shape[1])
    dist = 2 * np.abs(k[None, :] - current[:, None]) + (k[None, :] > current[:, None])
    dist = np.where(feasible, dist, np.iinfo(np.int64).max)
    best = np.argmin(dist, axis=1)
    return np.where(feasible[np.arange(len(best)), best], best, -1)


def _search(
    predicate: Predicate, x: np.ndarray, z: np.ndarray, cur: np.ndarray, levels: np.ndarray
) -> np.ndarray:
    """Nearest clear level to cur for each point over all levels; -1 where none."""
    full = ~np.asarray(predicate(x[:, None], z[:, None], levels[None, :]), dtype=bool)
    return _nearest_feasible(full, cur)


# levels tried around the current tilt in one predicate call per point (a face moves little per
# point)
WINDOW = 8


def angle_observer(
    points: np.ndarray, predicate: Predicate, levels: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """(level index (P, m) int, unrepaired (P, m) bool) for paths points (P, m, 2) that start at
    levels[0].

    Point 0 is taken at levels[0] (gamma0) as it is; a point with no non-singular level is flagged
    and keeps the tilt it arrived with. Each point tries the levels within +-WINDOW of the current
    one in preference order (stay, up 1, down 1, up 2, ...: up first on a tie) in one call; only a
    miss searches all levels.
    """
    p = np.asarray(points, dtype=float)
    P, m = p.shape[:2]
    K = len(levels)
    lvl = np.zeros((P, m), dtype=np.int64)
    bad = np.zeros((P, m), dtype=bool)
    sing0 = np.asarray(
        predicate(p[:, 1:, 0], p[:, 1:, 1], np.full((P, m - 1), levels[0])), dtype=bool
    )
    rows = np.flatnonzero(sing0.any(axis=1))
    if rows.size == 0:
        return lvl, bad
    j0 = 1 + int(np.argmax(sing0[rows], axis=1).min())
    order = WINDOW + np.array([0] + [o for k in range(1, WINDOW + 1) for o in (-k, k)])
    lev = np.concatenate(
        [np.full(WINDOW, levels[0]), levels, np.full(WINDOW, levels[-1])]
    )  # padded by WINDOW
    valid = np.concatenate([np.zeros(WINDOW, bool), np.ones(K, bool), np.zeros(WINDOW, bool)])
    px, pz = p[rows, :, 0], p[rows, :, 1]
    cur = np.zeros(rows.size, dtype=np.int64)
    ar = np.arange(rows.size)
    for j in range(j0, m):
        cand = cur[:, None] + order[None, :]  # padded indices
        feas = valid[cand] & ~np.asarray(
            predicate(px[:, j, None], pz[:, j, None], lev[cand]), dtype=bool
        )
        first = np.argmax(feas, axis=1)
        hit = feas[ar, first]
        cur = np.where(hit, cand[ar, first] - WINDOW, cur)
        if not hit.all():
            miss = np.flatnonzero(~hit)
            new = _search(predicate, px[miss, j], pz[miss, j], cur[miss], levels)
            bad[rows[miss[new < 0]], j] = True
            cur[miss[new >= 0]] = new[new >= 0]
        lvl[rows, j] = cur
    return lvl, bad


def crossings(
    points: np.ndarray, level: np.ndarray, predicate: Predicate, levels: np.ndarray
) -> np.ndarray:
    """Per step j-1 -> j of one path (m, 2), True where the in-place tilt change at p_j passes a
    singular level.

    The observer's jumps are discrete: such a step rotates the ladle through the singular set
    between two output points that are both clear of it.
    """
    out = np.zeros(len(level), dtype=bool)
    for j in np.flatnonzero(np.diff(level) != 0) + 1:
        lo, hi = sorted((int(level[j - 1]), int(level[j])))
        between = levels[lo + 1 : hi]
        if between.size:
            out[j] = bool(
                np.any(
                    predicate(
                        np.full(between.size, points[j, 0]),
                        np.full(between.size, points[j, 1]),
                        between,
                    )
                )
            )
    return out
