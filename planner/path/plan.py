"""One planning run: a case, parameters, a method and a seed in; the output `Path` and the
swarm's record out."""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from planner.path.curve import Path, fit_path
from planner.path.gaipso import gaipso
from planner.path.layout import TILT_STEP, PathCase, PlannerParams
from planner.path.problem import PathProblem
from planner.path.pso import pso
from planner.path.singular import Predicate, SingularSet, case_margin, case_predicate
from planner.path.swarm import Progress, SwarmResult

METHODS = {"gaipso": gaipso, "pso": pso}


@dataclass(frozen=True)
class PlanResult:
    path: Path
    swarm: SwarmResult
    cpu_time: float  # s of process CPU time for the swarm alone (the paper's "cputime")
    method: str
    seed: int


def plan(
    case: PathCase,
    params: PlannerParams,
    method: str = "gaipso",
    seed: int = 0,
    predicate: Predicate | None = None,
    progress: Progress | None = None,
    mechanism: SingularSet | None = None,
) -> PlanResult:
    """Run `method` ("gaipso" or "pso") on the case; the predicate defaults to the case's
    singular set (its synthetic band, else `mechanism`'s)."""
    if method not in METHODS:
        raise ValueError(f"method = {method!r}: must be one of {', '.join(METHODS)}")
    pred = case_predicate(case, mechanism) if predicate is None else predicate
    problem = PathProblem.from_params(case, pred, params)
    t0 = time.process_time()
    res = METHODS[method](problem, params, seed, progress=progress)
    cpu = time.process_time() - t0
    polygon = problem.polygon(res.best[None])[0]
    path = fit_path(
        case,
        pred,
        case_margin(case, mechanism) if predicate is None else _no_margin(pred),
        problem.levels,
        polygon,
        params.delta,
        TILT_STEP,
    )
    return PlanResult(path, res, cpu, method, seed)


def _no_margin(pred: Predicate) -> Predicate:
    """With an injected predicate there is no margin function: record 1 clear / 0 singular."""

    def margin(ox: np.ndarray, oz: np.ndarray, gamma: np.ndarray) -> np.ndarray:
        return (~np.asarray(pred(ox, oz, gamma), dtype=bool)).astype(float)

    return margin
