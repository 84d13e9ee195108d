"""The convergence finding (benchmarks/path_tables.md, "Convergence"): on the paper's case (delta =
0.5, same seeds) GA-IPSO does NOT stop in fewer iterations than standard PSO under the sec. 4c stop
rule, on any window; it reaches PSO's final fitness sooner and ends no worse; and every improvement
of its global best comes from the random dimensionality reduction, not from the IPSO/GA moves (IPSO
alone ends worse than PSO).

If a change to the planner makes one of these fail, the finding changed: re-run
benchmarks/path_tables.py and update docs/path_planning.md and bench/replication/checks/path.py
with it."""

from __future__ import annotations

import numpy as np
import pytest

from planner.path.gaipso import Variant
from planner.path.layout import PAPER_CASE, PlannerParams
from planner.studies.convergence import WINDOWS, full_run, improvements, stop_each, stop_window
from planner.studies.path_cases import run_seeds
from robots.upu.singularity import UpuSingularSet

UPU = UpuSingularSet()

SEEDS = (0, 1, 2)


@pytest.fixture(scope="module")
def runs():
    _, pso = run_seeds(PAPER_CASE, "pso", 0.5, SEEDS, mechanism=UPU)
    _, gai = run_seeds(PAPER_CASE, "gaipso", 0.5, SEEDS, mechanism=UPU)
    return pso, gai


def test_gaipso_reaches_pso_quality_sooner_and_ends_no_worse(runs) -> None:
    for p, g in zip(*runs, strict=True):
        assert g.swarm.best_cost <= p.swarm.best_cost + 1e-9
        reach = next(k for k, c in enumerate(g.swarm.history, 1) if c <= p.swarm.best_cost)
        assert reach < p.swarm.iterations, (reach, p.swarm.iterations)


def test_gaipso_does_not_stop_sooner_than_pso_on_any_window(runs) -> None:
    """GA-IPSO never stops in fewer iterations than PSO (the paper's claim). Windows <= 50 are
    read off the W = 50 runs: the best never worsens, so a shorter window (or 'each of c steps'
    with c <= 50) fires at or before the W = 50 stop."""
    pso, gai = runs
    assert PlannerParams().stall_window == 50
    for p, g in zip(pso, gai, strict=True):
        assert g.swarm.iterations > p.swarm.iterations  # W = 50: later on every seed
    rules = [lambda h, w=w: stop_window(h, w) for w in WINDOWS] + [
        lambda h, c=c: stop_each(h, c) for c in (2, 5, 10)
    ]
    for rule in rules:
        ip = np.mean([rule(r.swarm.history) for r in pso])
        ig = np.mean([rule(r.swarm.history) for r in gai])
        assert ig >= ip, (ig, ip)


def test_every_gaipso_best_improvement_is_a_reduction_step(runs) -> None:
    for g in runs[1]:
        total, by_moves = improvements(g.swarm)
        assert total > 0 and by_moves == 0, (total, by_moves)


def test_ipso_gains_alone_end_worse_than_standard_pso(runs) -> None:
    """IPSO's adaptive gains without the GA and the reduction, stopped by the same rule as
    standard PSO (the best improves < 1 over 50 iterations), end at a worse best G on every seed:
    both run to their own stop."""
    ipso = Variant(gains=True, ga=False, reduce=False)
    p = PlannerParams(max_iter=400)
    for seed, ps in zip(SEEDS, runs[0], strict=True):
        assert (
            stop_window(ps.swarm.history, p.stall_window, p.stall_tol) == ps.swarm.iterations
        )  # PSO: the rule
        r = full_run(PAPER_CASE, ipso, seed, p, mechanism=UPU)
        k = stop_window(r.history, p.stall_window, p.stall_tol)
        assert k < len(r.history), (seed, k)  # IPSO stopped by the rule, not by max_iter
        assert r.history[k - 1] > ps.swarm.best_cost, (
            seed,
            k,
            r.history[k - 1],
            ps.swarm.best_cost,
        )


def test_ablation_without_components_is_standard_pso_bit_for_bit() -> None:
    p = PlannerParams(max_iter=30)
    a = full_run(PAPER_CASE, None, 4, p, mechanism=UPU)
    b = full_run(PAPER_CASE, Variant(gains=False, ga=False, reduce=False), 4, p, mechanism=UPU)
    assert (
        a.history == b.history
        and a.mean_history == b.mean_history
        and np.array_equal(a.best, b.best)
    )
