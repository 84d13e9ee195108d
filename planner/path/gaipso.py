"""GA-IPSO (secs. 3.1-3.4): the improved PSO of eqs. 13-15 fused with a GA and random dimensionality
reduction.

One iteration (our order; the flow chart, Fig. 6, is missing): IPSO velocity and move; arithmetic
crossover (p_c per particle, with a random mate) and a smooth-bump mutation (p_m per particle) on
the moved positions; one evaluation (observers + cost); personal and global bests (eqs. 9-10); gains
Delta updated per control point from the sign of successive cosines toward x_ideal (eq. 15 for pb,
the second eq. 16 for gb); every `reduce_every` iterations one random block of control points n1..n2
deleted from every array (eq. 16) until n_min remain, so the swarm stays aligned (pb, gb, V, Delta,
x_ideal lose the same points).

`Variant` switches the parts off for the convergence study's ablation (planner.studies.convergence);
all off is standard PSO bit for bit. On the paper's case every improvement of the global best comes
from the reduction step.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from planner.path.layout import PlannerParams
from planner.path.swarm import Objective, Progress, SwarmResult, gbest_update, stalled


@dataclass(frozen=True)
class Variant:
    """Which parts of GA-IPSO run (the ablation of benchmarks/path_tables.md); the default is the
    full method.

    gains: eqs. 13-16 adaptive gains (off: Delta = 1, i.e. eq. 11); ga: crossover and mutation;
    reduce: random dimensionality reduction (eq. 16, n_initial -> n_min); zeta: (zeta+, zeta-)
    replacing the parameters', unchecked, so the printed (0.8, 0.2) can be run; clip: keep Delta in
    [gain_min, gain_max] (off: the paper's unbounded Delta); ideal: "points" (x_ideal = n points on
    the start-goal line, per control point) or "direction" (x_ideal = the start-goal vector itself,
    the other reading of sec. 3.1).
    """

    gains: bool = True
    ga: bool = True
    reduce: bool = True
    zeta: tuple[float, float] | None = None
    clip: bool = True
    ideal: str = "points"

    def __post_init__(self) -> None:
        if self.ideal not in ("points", "direction"):
            raise ValueError(f"Variant.ideal = {self.ideal!r}: must be 'points' or 'direction'")


FULL = Variant()


def cosine(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """cos<a, b> over the last axis; 0 where either vector is zero (the paper's "others" case)."""
    num = np.sum(a * b, axis=-1)
    den = np.sqrt(np.sum(a * a, axis=-1) * np.sum(b * b, axis=-1))
    return np.divide(num, den, out=np.zeros_like(num), where=den > 0)


def adapt_gain(
    gain: np.ndarray,
    prev_cos: np.ndarray,
    cos: np.ndarray,
    p: PlannerParams,
    variant: Variant = FULL,
) -> np.ndarray:
    """Eq. 15: zeta+ where successive cosines agree in sign, zeta- where they disagree, else
    unchanged."""
    zp, zm = (p.zeta_plus, p.zeta_minus) if variant.zeta is None else variant.zeta
    prod = prev_cos * cos
    g = np.where(prod > 0, zp * gain, np.where(prod < 0, zm * gain, gain))
    return np.clip(g, p.gain_min, p.gain_max) if variant.clip else g


def crossover(rng: np.random.Generator, Y: np.ndarray, p_c: float) -> np.ndarray:
    """Arithmetic crossover: with probability p_c a particle becomes a U(0,1) blend of itself and
    a random mate."""
    P = Y.shape[0]
    pick = rng.random(P) < p_c
    mate = (np.arange(P) + rng.integers(1, P, size=P)) % P
    alpha = rng.random(P)[:, None, None]
    return np.where(pick[:, None, None], alpha * Y + (1 - alpha) * Y[mate], Y)


def mutation(rng: np.random.Generator, Y: np.ndarray, p_m: float, sigma: float) -> np.ndarray:
    """With probability p_m a particle gets a smooth bump: N(0, sigma^2) displacement of a random
    point, tapering linearly to zero over a random half-width (a lone spike would only lengthen
    the path)."""
    P, n, g = Y.shape
    pick = rng.random(P) < p_m
    centre = rng.integers(0, n, size=P)
    half = rng.integers(1, max(2, n // 4) + 1, size=P)
    disp = rng.normal(0.0, sigma, size=(P, 1, g))
    w = np.clip(1.0 - np.abs(np.arange(n)[None, :] - centre[:, None]) / half[:, None], 0.0, None)
    return Y + pick[:, None, None] * w[:, :, None] * disp


def reduce_block(rng: np.random.Generator, n: int, n_min: int, max_block: int) -> np.ndarray:
    """Indices kept after deleting one random block n1..n2 (eq. 16), never below n_min points."""
    length = int(rng.integers(1, min(max_block, n - n_min) + 1))
    n1 = int(rng.integers(0, n - length + 1))
    return np.r_[0:n1, n1 + length : n]


def gaipso(
    objective: Objective,
    params: PlannerParams,
    seed: int,
    n: int | None = None,
    progress: Progress | None = None,
    variant: Variant = FULL,
) -> SwarmResult:
    """Minimise the objective; same seed, same result bit for bit."""
    p, vr = params, variant
    rng = np.random.default_rng(seed)
    n = p.n_initial if n is None else n
    X, f = objective.evaluate(objective.initial(rng, p.particles, n))
    xi = objective.ideal(n)
    if (
        vr.ideal == "direction"
    ):  # x_ideal = end - start (n + 1 spacings of the ideal points), for every point
        xi = np.broadcast_to((xi[1] - xi[0]) * (n + 1), xi.shape).copy()
    V = np.zeros_like(X)
    pb, pbf = X.copy(), f.copy()
    gb, gbf = gbest_update(pb, pbf, None, np.inf)
    g1 = np.full(X.shape[:2] + (1,), p.gain0)
    g2 = g1.copy()
    c1_prev, c2_prev = cosine(xi - pb, xi - X), cosine(xi - gb, xi - X)
    res = SwarmResult(gb, gbf, 0, evaluations=p.particles)
    for k in range(p.max_iter):
        r1, r2 = rng.random((2,) + X.shape)
        V = p.w * V + p.c1 * r1 * g1 * (pb - X) + p.c2 * r2 * g2 * (gb - X)  # eqs. 13-14
        Y = mutation(rng, crossover(rng, X + V, p.p_c), p.p_m, p.mutation_sigma) if vr.ga else X + V
        X, f = objective.evaluate(Y)
        better = f < pbf  # eq. 9
        pb[better], pbf[better] = X[better], f[better]
        gb, gbf = gbest_update(pb, pbf, gb, gbf)  # eq. 10
        c1_now, c2_now = cosine(xi - pb, xi - X), cosine(xi - gb, xi - X)
        if vr.gains:
            g1 = adapt_gain(g1, c1_prev[..., None], c1_now[..., None], p, vr)  # eq. 15
            g2 = adapt_gain(g2, c2_prev[..., None], c2_now[..., None], p, vr)  # eq. 16 (the gb one)
        c1_prev, c2_prev = c1_now, c2_now
        if (
            vr.reduce and (k + 1) % p.reduce_every == 0 and X.shape[1] > p.n_min
        ):  # eq. 16 (reduction)
            keep = reduce_block(rng, X.shape[1], p.n_min, p.reduce_max_block)
            X, V, pb, g1, g2, xi, gb = (
                a[..., keep, :] for a in (X, V, pb, g1, g2, xi[None], gb[None])
            )
            xi, gb = xi[0], gb[0]
            c1_prev, c2_prev = c1_prev[:, keep], c2_prev[:, keep]
            pb, pbf = objective.evaluate(pb)
            gbr, gbfr = objective.evaluate(gb[None])
            gb, gbf = gbest_update(pb, pbf, gbr[0], float(gbfr[0]))
            res.evaluations += p.particles + 1
        res.history.append(gbf)
        res.mean_history.append(float(np.mean(f)))
        res.n_history.append(X.shape[1])
        res.evaluations += p.particles
        res.iterations = k + 1
        if progress is not None:
            progress(k + 1, gbf)
        if stalled(res.history, p.stall_window, p.stall_tol):
            break
    res.best, res.best_cost = gb, gbf
    return res
