"""Does GA-IPSO converge faster than standard PSO, measured: the GA-IPSO ablation, stop-rule
readings and common targets.

Every run goes to max_iter (stall_tol = 0 never stops: the best never worsens), and the stop rules
are applied afterwards to its record. That is exact: a stop rule only reads the history, so the run
it would have stopped is the same run cut short (same seed, same random draws up to that iteration).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace

import numpy as np

from planner.path.gaipso import Variant, gaipso
from planner.path.layout import PathCase, PlannerParams
from planner.path.problem import PathProblem
from planner.path.pso import pso
from planner.path.singular import SingularSet, case_predicate
from planner.path.swarm import SwarmResult

# The ablation, in the order components are added; "pso" is planner.path.pso itself (eqs. 9-12).
ABLATION: dict[str, Variant | None] = {
    "PSO (eqs. 9-12)": None,
    "IPSO (eqs. 13-16 gains)": Variant(gains=True, ga=False, reduce=False),
    "IPSO + GA": Variant(gains=True, ga=True, reduce=False),
    "IPSO + GA + reduction = GA-IPSO": Variant(),
    "PSO + GA": Variant(gains=False, ga=True, reduce=False),
    "PSO + reduction": Variant(gains=False, ga=False, reduce=True),
}
# Readings of sec. 3.1 / 4c that are not ours, each as GA-IPSO with one thing changed.
READINGS: dict[str, Variant] = {
    "printed zeta (0.8, 0.2), Delta clipped to [0.25, 1.6]": Variant(zeta=(0.8, 0.2)),
    "printed zeta (0.8, 0.2), Delta unbounded": Variant(zeta=(0.8, 0.2), clip=False),
    "zeta (1.25, 0.8), Delta unbounded": Variant(clip=False),
    "x_ideal = start-goal vector (not points)": Variant(ideal="direction"),
}
WINDOWS = (2, 5, 10, 20, 50)


def full_run(
    case: PathCase,
    variant: Variant | None,
    seed: int,
    params: PlannerParams | None = None,
    n: int | None = None,
    mechanism: SingularSet | None = None,
) -> SwarmResult:
    """One run to max_iter of PSO (variant None) or a GA-IPSO variant on the case (delta from
    params; `mechanism`: the singular set of a case without a synthetic band)."""
    p = replace(params or PlannerParams(), stall_tol=0.0)
    problem = PathProblem.from_params(case, case_predicate(case, mechanism), p)
    if variant is None:
        return pso(problem, p, seed, n=n)
    return gaipso(problem, p, seed, n=n, variant=variant)


def stop_window(history: Sequence[float], window: int, tol: float = 1.0) -> int:
    """Our rule (planner.path.swarm.stalled): the first iteration k at which the best improved by
    < tol over the last `window` iterations; len(history) if it never does."""
    h = np.asarray(history)
    k = np.arange(window + 1, len(h) + 1)
    hit = np.flatnonzero(h[k - 1 - window] - h[k - 1] < tol)
    return int(k[hit[0]]) if hit.size else len(h)


def stop_each(history: Sequence[float], count: int, tol: float = 1.0) -> int:
    """The paper's stop rule read per step: the best improved by < tol in each of `count`
    successive iterations."""
    small = -np.diff(np.asarray(history)) < tol  # small[i]: step from iteration i+1 to i+2
    run = 0
    for i, s in enumerate(small):
        run = run + 1 if s else 0
        if run >= count:
            return i + 2
    return len(history)


def stop_mean(mean_history: Sequence[float], window: int, tol: float = 1.0) -> int:
    """The rule on the swarm's mean fitness: |change| < tol over the last `window` iterations."""
    m = np.asarray(mean_history)
    k = np.arange(window + 1, len(m) + 1)
    hit = np.flatnonzero(np.abs(m[k - 1 - window] - m[k - 1]) < tol)
    return int(k[hit[0]]) if hit.size else len(m)


def first_reach(history: Sequence[float], target: float) -> int | None:
    """The first iteration whose best is <= target; None if never."""
    hit = np.flatnonzero(np.asarray(history) <= target)
    return int(hit[0]) + 1 if hit.size else None


StopRule = Callable[[SwarmResult], int]


def stop_rules() -> dict[str, StopRule]:
    """Every stop-rule reading we report, by name (the same rule for both methods)."""
    rules: dict[str, StopRule] = {}
    for w in WINDOWS:
        rules[f"best G, improvement < 1 over a window of W = {w}"] = lambda r, w=w: stop_window(
            r.history, w
        )
    for c in (2, 5, 10):
        rules[f"best G, improvement < 1 in each of {c} successive iterations"] = lambda r, c=c: (
            stop_each(r.history, c)
        )
    for w in (2, 10, 50):
        rules[f"swarm mean G, change < 1 over W = {w}"] = lambda r, w=w: stop_mean(
            r.mean_history, w
        )
    return rules


@dataclass(frozen=True)
class Stopped:
    iterations: list[int]
    fitness: list[float]

    def mean(self) -> tuple[float, float]:
        return float(np.mean(self.iterations)), float(np.mean(self.fitness))


def apply_rule(runs: Sequence[SwarmResult], rule: StopRule) -> Stopped:
    """Iterations and best fitness at the stop, per run."""
    its = [rule(r) for r in runs]
    return Stopped(its, [float(r.history[k - 1]) for r, k in zip(runs, its, strict=True)])


def improvements(run: SwarmResult) -> tuple[int, int]:
    """(iterations at which the global best improved, how many of them were not a reduction step,
    i.e. came from the swarm's moves and not from deleting control points of the best)."""
    h, n = np.asarray(run.history), np.asarray(run.n_history)
    imp = np.flatnonzero(np.diff(h) < 0) + 1
    return len(imp), int(np.sum(n[imp] == n[imp - 1]))


@dataclass(frozen=True)
class Job:
    """One row of a convergence table: PSO (variant None) or a GA-IPSO variant, with optional
    parameters and n."""

    variant: Variant | None
    params: PlannerParams | None = None
    n: int | None = None


def _one(args: tuple[PathCase, Job, int, SingularSet | None]) -> SwarmResult:
    case, job, seed, mechanism = args
    return full_run(case, job.variant, seed, job.params, job.n, mechanism)


def run_jobs(
    case: PathCase,
    jobs: dict[str, Job],
    seeds: Sequence[int],
    workers: int = 1,
    mechanism: SingularSet | None = None,
) -> dict[str, list[SwarmResult]]:
    """Full runs of every job over the seeds (in worker processes if workers > 1; same results
    either way)."""
    todo = [(case, job, s, mechanism) for job in jobs.values() for s in seeds]
    if workers > 1:
        from concurrent.futures import ProcessPoolExecutor

        with ProcessPoolExecutor(workers) as ex:
            done = list(ex.map(_one, todo, chunksize=1))
    else:
        done = [_one(t) for t in todo]
    k = len(seeds)
    return {name: done[i * k : (i + 1) * k] for i, name in enumerate(jobs)}
