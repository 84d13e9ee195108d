"""Deterministic optimum of eq. 17 on a fine (ox, oz, gamma) lattice: Dijkstra
(scipy.sparse.csgraph).

Nodes: whole multiples of `h` from the start in a box around start and goal, times tilt levels
gamma0 - l * dg (l = 0 .. L-1). Moves: 32 spatial neighbours (steps up to (3, 2)) at constant tilt
(cost delta * length / 1 mm), and one tilt level in place (cost (1 - delta) * dg / 0.1 deg). A node
is usable if it is >= r from the cup and not singular; a spatial move also needs its midpoint
usable. The tilt is free here (a relaxation of the observer's greedy rule), so the lattice path is
feasible and its cost bounds the continuous optimum from above; the 32-neighbour metric
overestimates a straight run by at most sqrt(1 + (sqrt(10) - 3)^2) - 1 = 1.31 %.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra

from planner.path.cup import clearance
from planner.path.layout import LENGTH_STEP, TILT_STEP, PathCase
from planner.path.singular import Predicate

MOVES = np.array(
    [
        (1, 0),
        (0, 1),
        (1, 1),
        (1, -1),
        (2, 1),
        (1, 2),
        (2, -1),
        (1, -2),
        (3, 1),
        (1, 3),
        (3, -1),
        (1, -3),
        (3, 2),
        (2, 3),
        (3, -2),
        (2, -3),
    ]
)
MOVES = np.vstack([MOVES, -MOVES])
EPS = 1e-9  # csgraph drops explicit zeros: a zero-cost move (delta = 0 or 1) costs this instead


@dataclass(frozen=True)
class LatticePath:
    cost: float  # eq. 17, steps
    length: float  # m
    tilt_steps: float
    xz: np.ndarray  # (m, 2)
    tilt: np.ndarray  # (m,)
    nodes: int


def lattice_optimum(
    case: PathCase,
    predicate: Predicate,
    delta: float,
    h: float = 1e-3,
    margin: float = 20e-3,
    span: float = 0.0,
    dg: float = TILT_STEP,
) -> LatticePath:
    """The cheapest lattice path from (start, gamma0) to the goal at any tilt."""
    if not 0.0 <= delta <= 1.0:
        raise ValueError(f"delta = {delta}: must be in [0, 1]")
    if not h > 0 or not dg > 0 or not span >= 0:
        raise ValueError(f"h = {h}, dg = {dg}, span = {span}: h and dg must be > 0, span >= 0")
    a, b = case.start_xz, case.goal_xz
    steps = (b - a) / h
    if np.max(np.abs(steps - np.round(steps))) > 1e-6:
        raise ValueError(f"h = {h} m: the goal must lie on the lattice (goal - start = {b - a} m)")
    lo = np.maximum(np.minimum(a, b) - margin, case.lo)
    hi = np.minimum(np.maximum(a, b) + margin, case.hi)
    i_lo, i_hi = np.ceil((lo - a) / h - 1e-9).astype(int), np.floor((hi - a) / h + 1e-9).astype(int)
    ii, kk = np.arange(i_lo[0], i_hi[0] + 1), np.arange(i_lo[1], i_hi[1] + 1)
    nl = int(math.floor(min(span, case.gamma0 - case.gamma_min) / dg + 1e-9)) + 1
    levels = case.gamma0 - dg * np.arange(nl)
    X, Z = a[0] + ii[:, None] * h, a[1] + kk[None, :] * h  # (nx, 1), (1, nz)
    nx, nz = len(ii), len(kk)

    def usable(x: np.ndarray, z: np.ndarray) -> np.ndarray:  # (..., nx', nz') -> (..., nl)
        pts = np.stack(np.broadcast_arrays(x, z), axis=-1)
        clear = clearance(pts, case.cup) >= case.r
        sing = np.asarray(predicate(x[..., None], z[..., None], levels), dtype=bool)
        return clear[..., None] & ~sing

    ok = usable(X, Z)  # (nx, nz, nl)
    ids = np.arange(nx * nz * nl).reshape(nx, nz, nl)
    src, dst, wts = [], [], []
    for di, dk in MOVES:
        s_i = slice(max(0, -di), nx - max(0, di))
        s_k = slice(max(0, -dk), nz - max(0, dk))
        t_i = slice(max(0, di), nx - max(0, -di))
        t_k = slice(max(0, dk), nz - max(0, -dk))
        mid = usable(X[s_i] + 0.5 * di * h, Z[:, s_k] + 0.5 * dk * h)
        good = ok[s_i, s_k] & ok[t_i, t_k] & mid
        src.append(ids[s_i, s_k][good])
        dst.append(ids[t_i, t_k][good])
        wts.append(np.full(int(good.sum()), delta * math.hypot(di, dk) * h / LENGTH_STEP + EPS))
    for dl in (1, -1):
        s_l, t_l = (slice(0, nl - 1), slice(1, nl)) if dl == 1 else (slice(1, nl), slice(0, nl - 1))
        good = ok[:, :, s_l] & ok[:, :, t_l]
        src.append(ids[:, :, s_l][good])
        dst.append(ids[:, :, t_l][good])
        wts.append(np.full(int(good.sum()), (1 - delta) * dg / TILT_STEP + EPS))
    n = nx * nz * nl
    graph = csr_matrix(
        (np.concatenate(wts), (np.concatenate(src), np.concatenate(dst))), shape=(n, n)
    )
    i0, k0 = -ii[0], -kk[0]
    ig, kg = int(round(steps[0])) - ii[0], int(round(steps[1])) - kk[0]
    if not ok[i0, k0, 0]:
        raise ValueError("start is not usable at gamma0 (singular or within r of the cup)")
    dist, pred = dijkstra(
        graph, directed=True, indices=int(ids[i0, k0, 0]), return_predecessors=True
    )
    goal_ids = ids[ig, kg]
    best = int(goal_ids[np.argmin(dist[goal_ids])])
    if not np.isfinite(dist[best]):
        raise ValueError("the lattice has no feasible path from start to goal")
    chain = [best]
    while pred[chain[-1]] >= 0:
        chain.append(int(pred[chain[-1]]))
    chain = np.array(chain[::-1])
    ci, ck, cl = np.unravel_index(chain, (nx, nz, nl))
    xz = np.column_stack([X[ci, 0], Z[0, ck]])
    tilt = levels[cl]
    d = np.diff(xz, axis=0)
    length = float(np.sum(np.hypot(d[:, 0], d[:, 1])))
    tsteps = float(np.sum(np.abs(np.diff(tilt)))) / TILT_STEP
    return LatticePath(
        delta * length / LENGTH_STEP + (1 - delta) * tsteps, length, tsteps, xz, tilt, n
    )
