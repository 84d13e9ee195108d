"""Standard PSO, eqs. 9-12: rand1, rand2 uniform on [0, 1] per particle and dimension (the paper
says "normal distribution functions between [0, 1]"; a normal law has no such range, uniform is
the standard PSO)."""

from __future__ import annotations

import numpy as np

from planner.path.layout import PlannerParams
from planner.path.swarm import Objective, Progress, SwarmResult, gbest_update, stalled


def pso(
    objective: Objective,
    params: PlannerParams,
    seed: int,
    n: int | None = None,
    progress: Progress | None = None,
) -> SwarmResult:
    """Minimise the objective over (particles, n, g) positions; same seed, same result bit for
    bit."""
    rng = np.random.default_rng(seed)
    n = params.n_initial if n is None else n
    X, f = objective.evaluate(objective.initial(rng, params.particles, n))
    V = np.zeros_like(X)
    pb, pbf = X.copy(), f.copy()
    gb, gbf = gbest_update(pb, pbf, None, np.inf)
    res = SwarmResult(gb, gbf, 0, evaluations=params.particles)
    for k in range(params.max_iter):
        r1, r2 = rng.random((2,) + X.shape)
        V = params.w * V + params.c1 * r1 * (pb - X) + params.c2 * r2 * (gb - X)  # eq. 11
        X, f = objective.evaluate(X + V)  # eq. 12 + observers
        better = f < pbf  # eq. 9
        pb[better], pbf[better] = X[better], f[better]
        gb, gbf = gbest_update(pb, pbf, gb, gbf)  # eq. 10
        res.history.append(gbf)
        res.mean_history.append(float(np.mean(f)))
        res.n_history.append(X.shape[1])
        res.evaluations += params.particles
        res.iterations = k + 1
        if progress is not None:
            progress(k + 1, gbf)
        if stalled(res.history, params.stall_window, params.stall_tol):
            break
    res.best, res.best_cost = gb, gbf
    return res
