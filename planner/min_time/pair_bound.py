"""A tighter slosh-aware lower bound for corner-stopping plans: consecutive segments in pairs, their
shared corner exact.

Why: `min_time_bound` relaxes every corner (each segment starts from the best slosh state in the
corner disk), and no plan can choose all of them at once; the joint plan (`min_time_phases`) stays 8
% above it. Here segments (1, 2) and (3, 4) are planned as pairs: the slosh state is carried exactly
across their inner corner, and only the corners between pairs stay relaxed. Eq. 19, as the
per-segment bound.

For a pair (A, B) let F be the durations (T_A, T_B) some plan meets. F is upward closed: in T_B by
waiting at rest after B (the free slosh decays inside its end disk), in T_A by waiting at rest
before A (from rest: exact; from a disk start: the state evolved backwards grows by at most e^{zeta
w_n d} over a wait d, so phi's limit and the start disk are inflated by that factor over the
searched range, a further relaxation). So T_B*(T_A), the least T_B at a given T_A, does not increase
with T_A, and on a grid T_A,0 < T_A,1 < ... of the searched range
  min (T_A + T_B*(T_A)) >= min_k (T_A,k + T_B*(T_A,k+1))   (and >= T_A,max + T_B,min past the grid),
a bound whatever the grid. T_B*(T_A) is found by bisection on the pair's LP (A must reach L_A, B as
far as it can), at N jerk intervals per segment and at 2N, extrapolated as the per-segment bound is
(the one part that is not a relaxation: the jerk grid approaches the continuous optimum from above).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.optimize import linprog

from planner.min_time.bound import feasible_bracket, segment_bound, segment_responses
from planner.min_time.segment import Limits, octagon_rows
from planner.profiles.ruckig import ruckig_profile
from planner.slosh.params import SloshParams

SUB = 3
GRID = 12  # T_A values per pair
SPAN = 1.6  # the searched T_A range: [T_A,min, SPAN T_A,min]


def pair_reach(
    p: SloshParams,
    seg_a: tuple[float, float],
    seg_b: tuple[float, float],
    t_a: float,
    t_b: float,
    n: int,
    lim: Limits,
    start_radius: float,
    end_radius: float,
    phi_max: float,
) -> float:
    """How far B gets in t_b when A first covers its whole length in t_a (nan if A cannot): the
    pair's LP.

    Variables: A's jerks, A's start state (free in its disk, or rest), B's jerks; B starts where
    A ends."""
    (len_a, th_a), (_, th_b) = seg_a, seg_b
    ra, rb = (segment_responses(p, math.cos(th), t, n, SUB) for th, t in ((th_a, t_a), (th_b, t_b)))
    ga, sa, gb, sb = ra[:, :, :n], ra[:, :, n:], rb[:, :, :n], rb[:, :, n:]
    nv = 2 * n + 2  # [uA (n), x0A (2), uB (n)]
    end_a = np.concatenate([ga[-1], sa[-1]], axis=1)  # (5, n + 2): A's end state
    ga_full = np.zeros((ga.shape[0], 5, nv))
    ga_full[:, :, :n], ga_full[:, :, n : n + 2] = ga, sa
    gb_full = np.zeros((gb.shape[0], 5, nv))
    gb_full[:, :, n + 2 :] = gb
    gb_full[:, 3:, : n + 2] += np.einsum(
        "kij,jc->kic", sb[:, 3:], end_a[3:]
    )  # B's slosh from A's end state
    rows = octagon_rows(p)
    a_ub, b_ub = [], []
    for g in (ga_full, gb_full):
        knots = g[::SUB]
        for r, b in ((g[1:, 3], phi_max), (knots[1:, 2], lim.a_max), (knots[1:, 1], lim.v_max)):
            a_ub += [r, -r]
            b_ub += [np.full(r.shape[0], b)] * 2
    end_b = gb_full[-1, 3:]
    a_ub += [rows @ end_b, -(rows @ end_b)]
    b_ub += [np.full(4, end_radius)] * 2
    bounds = [(-lim.j_max, lim.j_max)] * n + [(None, None)] * 2 + [(-lim.j_max, lim.j_max)] * n
    if start_radius > 0.0:
        start = np.zeros((8, nv))
        start[:4, n : n + 2], start[4:, n : n + 2] = rows, -rows
        a_ub.append(start)
        b_ub.append(np.full(8, start_radius))
    else:
        bounds[n : n + 2] = [(0.0, 0.0), (0.0, 0.0)]
    a_eq = np.vstack([ga_full[-1, 0], ga_full[-1, 1:3], gb_full[-1, 1:3]])
    b_eq = np.array([len_a, 0.0, 0.0, 0.0, 0.0])
    res = linprog(
        -gb_full[-1, 0],
        A_ub=np.vstack(a_ub),
        b_ub=np.concatenate(b_ub),
        A_eq=a_eq,
        b_eq=b_eq,
        bounds=bounds,
        method="highs",
    )
    return float(-res.fun) if res.status == 0 else math.nan


def _least_tb(
    p, seg_a, seg_b, t_a, n, lim, start_radius, end_radius, phi_max, t_lo, rel_tol=1e-3
) -> float:
    """The least T_B (bisection, to rel_tol, rounded down: a bound) at which B reaches its length
    after A."""

    def ok(t: float) -> bool:
        d = pair_reach(p, seg_a, seg_b, t_a, t, n, lim, start_radius, end_radius, phi_max)
        return not math.isnan(d) and d >= seg_b[0]

    bracket = feasible_bracket(ok, t_lo * (1.0 - 1e-9), rel_tol)
    return (
        math.inf if bracket is None else bracket[0]
    )  # inf: A at this t_a leaves nothing B can finish


@dataclass(frozen=True)
class PairBound:
    duration: float  # s: the pair's bound (extrapolated over N, 2N)
    coarse: float  # s at N
    fine: float  # s at 2N
    single: float  # s: A's per-segment bound + B's Ruckig time (the floor of the search)


def pair_bound(
    p: SloshParams,
    seg_a: tuple[float, float],
    seg_b: tuple[float, float],
    lim: Limits,
    start_radius: float,
    end_radius: float,
    n: int = 32,
    grid: int = GRID,
) -> PairBound:
    ta_min = segment_bound(p, seg_a[0], seg_a[1], lim, start_radius, lim.phi_max, n)
    # B starts wherever A leaves the liquid (not necessarily inside the corner disk): only Ruckig's
    # slosh-free rest-to-rest time bounds it alone
    tb_min = ruckig_profile(seg_b[0], lim.a_max, lim.j_max, lim.v_max).duration
    t_grid = np.linspace(ta_min, SPAN * ta_min, grid)
    # a disk start: phi's limit and the disk inflated by what waiting up to the grid's span can grow
    # a state
    inflate = math.exp(p.zeta * p.omega_n * (t_grid[-1] - t_grid[0])) if start_radius > 0.0 else 1.0
    out = []
    for k in (n, 2 * n):
        tb = [
            _least_tb(
                p,
                seg_a,
                seg_b,
                float(t),
                k,
                lim,
                start_radius * inflate,
                end_radius,
                lim.phi_max * inflate,
                tb_min,
            )
            for t in t_grid
        ]
        cand = [t_grid[i] + tb[i + 1] for i in range(grid - 1)] + [t_grid[-1] + tb_min]
        out.append(min(cand))
    return PairBound(min(2.0 * out[1] - out[0], out[1]), out[0], out[1], ta_min + tb_min)


def paired_slosh_bound(
    p: SloshParams, lengths: Sequence[float], angles: Sequence[float], lim: Limits, n: int = 32
) -> tuple[float, list[PairBound]]:
    """Segments (1, 2), (3, 4), ... as pairs (an odd last one alone, by `segment_bound`): the sum
    is the bound."""
    segs = list(zip((float(x) for x in lengths), (float(a) for a in angles), strict=True))
    total, pairs = 0.0, []
    for i in range(0, len(segs) - 1, 2):
        start = 0.0 if i == 0 else lim.phi_max
        end = lim.phi_res if i + 2 == len(segs) else lim.phi_max
        pb = pair_bound(p, segs[i], segs[i + 1], lim, start, end, n)
        pairs.append(pb)
        total += pb.duration
    if len(segs) % 2:
        length, th = segs[-1]
        total += segment_bound(
            p, length, th, lim, lim.phi_max if len(segs) > 1 else 0.0, lim.phi_res, n
        )
    return total, pairs
