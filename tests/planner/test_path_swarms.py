"""PSO and GA-IPSO as minimisers, their operators, and reproducibility by seed."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest

from planner.path.gaipso import adapt_gain, cosine, crossover, gaipso, mutation, reduce_block
from planner.path.layout import PAPER_CASE, PlannerParams
from planner.path.problem import PathProblem
from planner.path.pso import pso
from planner.path.singular import never


@dataclass
class Sphere:
    """f(X) = sum (X - target)^2: convex, minimum 0 at target; initial positions uniform in [-5,
    5]."""

    target: np.ndarray

    def evaluate(self, X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return X, np.sum((X - self.target[: X.shape[1]]) ** 2, axis=(1, 2))

    def ideal(self, n: int) -> np.ndarray:
        return self.target[:n]

    def initial(self, rng: np.random.Generator, particles: int, n: int) -> np.ndarray:
        return rng.uniform(-5, 5, size=(particles, n, self.target.shape[1]))


SPHERE = Sphere(np.linspace(-1, 1, 16).reshape(8, 2))
FAST = PlannerParams(
    particles=30, n_initial=8, n_min=8, max_iter=300, stall_window=300, stall_tol=0.0
)


# Every control point has the same target, so deleting points (eq. 16) leaves a sub-problem of the
# same sphere and the minimum stays 0; GA-IPSO starts at 16 points and reduces to 8, so its
# reduction step runs.
FLAT = Sphere(np.tile([0.3, -0.2], (16, 1)))
REDUCING = PlannerParams(
    particles=30, n_initial=16, n_min=8, max_iter=300, stall_window=300, stall_tol=0.0
)


@pytest.mark.parametrize(
    ("method", "problem", "params"),
    [(pso, SPHERE, FAST), (gaipso, FLAT, REDUCING)],
    ids=["pso", "gaipso"],
)
def test_swarms_minimise_a_convex_function(method, problem, params):
    f0 = float(
        np.min(problem.evaluate(problem.initial(np.random.default_rng(0), 30, params.n_initial))[1])
    )
    res = method(problem, params, seed=0)
    n = params.n_min
    if method is gaipso:  # the reduction ran, down to n_min
        assert res.n_history[0] == params.n_initial > n == res.n_history[-1]
    assert res.best.shape[0] == n
    # The reported best is the best's true cost: after a reduction the best is re-evaluated on fewer
    # points
    assert res.best_cost == pytest.approx(
        float(problem.evaluate(res.best[None])[1][0]), rel=1e-12, abs=1e-15
    )
    assert res.best_cost < 1e-3 * f0 and res.best_cost < 1e-2
    assert np.all(np.diff(res.history) <= 0)  # eq. 10: the global best never worsens
    np.testing.assert_allclose(res.best, problem.ideal(n), atol=0.05)


@pytest.mark.parametrize("method", [pso, gaipso])
def test_same_seed_same_result_bit_for_bit(method):
    a, b, c = (
        method(SPHERE, FAST, seed=5),
        method(SPHERE, FAST, seed=5),
        method(SPHERE, FAST, seed=6),
    )
    assert np.array_equal(a.best, b.best) and a.history == b.history
    assert not np.array_equal(a.best, c.best)


def test_stop_rule_stops_when_the_best_stalls():
    p = PlannerParams(
        particles=10, n_initial=8, n_min=8, max_iter=1000, stall_window=5, stall_tol=1e9
    )
    assert pso(SPHERE, p, seed=0).iterations == 6  # stalls by definition after window + 1


def test_gain_adaptation_follows_eq15():
    p = PlannerParams()
    g = np.ones(4)
    out = adapt_gain(g, np.array([0.5, -0.5, 0.0, 0.3]), np.array([0.2, 0.2, 0.9, -0.1]), p)
    np.testing.assert_allclose(out, [p.zeta_plus, p.zeta_minus, 1.0, p.zeta_minus])
    assert adapt_gain(np.full(1, p.gain_max), np.ones(1), np.ones(1), p)[0] == p.gain_max
    assert cosine(np.zeros((1, 2)), np.ones((1, 2)))[0] == 0.0


def test_paper_zetas_violate_the_stated_inequality():
    with pytest.raises(ValueError, match="zeta_plus = 0.8: must be in \\(1, 10\\]"):
        PlannerParams(zeta_plus=0.8, zeta_minus=0.2)


def test_bad_parameters_name_themselves_and_their_range():
    with pytest.raises(ValueError, match=r"delta = 1.5: must be in \[0, 1\]"):
        PlannerParams(delta=1.5)
    with pytest.raises(ValueError, match="particles = 1"):
        PlannerParams(particles=1)
    with pytest.raises(ValueError, match="n_min = 200"):
        PlannerParams(n_min=200)


def test_operators_keep_the_ends_and_the_shape():
    """Start and goal are outside the decision vector: every operator's output, made a polygon,
    keeps them."""
    prob = PathProblem(PAPER_CASE, never, 0.5)
    rng = np.random.default_rng(1)
    X = prob.initial(rng, 12, 30)
    keep = reduce_block(rng, 30, 20, 10)
    assert 20 <= len(keep) < 30 and np.all(np.diff(keep) > 0)
    outs = [
        crossover(rng, X, 1.0),
        mutation(rng, X, 1.0, 3e-3),
        X[:, keep],
        prob.repair(X),
        prob.evaluate(X)[0],
    ]
    for Y in outs:
        poly = prob.polygon(Y)
        assert np.array_equal(poly[:, 0], np.broadcast_to(PAPER_CASE.start_xz, (12, 2)))
        assert np.array_equal(poly[:, -1], np.broadcast_to(PAPER_CASE.goal_xz, (12, 2)))


def test_crossover_blends_between_parents():
    rng = np.random.default_rng(2)
    X = rng.normal(size=(6, 5, 2))
    Y = crossover(rng, X, 1.0)
    lo, hi = X.min(axis=0), X.max(axis=0)
    assert np.all(Y >= lo - 1e-12) and np.all(Y <= hi + 1e-12) and not np.array_equal(X, Y)


def test_gaipso_reduces_to_n_min_and_stays_aligned():
    p = PlannerParams(
        particles=8,
        n_initial=40,
        n_min=12,
        max_iter=60,
        stall_window=60,
        stall_tol=0.0,
        reduce_every=2,
        reduce_max_block=5,
        delta=1.0,
    )
    res = gaipso(PathProblem(PAPER_CASE, never, 1.0), p, seed=3)
    assert (
        res.n_history[-1] == 12
        and np.all(np.diff(res.n_history) <= 0)
        and res.best.shape == (12, 2)
    )
