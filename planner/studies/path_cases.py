"""Repeated runs over seeds and their summary: what Tables 1-2 and the replication check are made
of."""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from planner.path.lattice import LatticePath, lattice_optimum
from planner.path.layout import DEG, MM, PathCase, PlannerParams
from planner.path.optimum import DiskPath, shortest_around_cup
from planner.path.plan import PlanResult, plan
from planner.path.singular import SingularSet, case_predicate

DELTAS = (1.0, 0.8, 0.5, 0.2, 0.0)


@dataclass(frozen=True)
class Stats:
    """One (case, method, delta) over seeds; every list has one entry per seed."""

    case: str
    method: str
    delta: float
    seeds: tuple[int, ...]
    iterations: list[int]
    cpu: list[float]  # s, process CPU time of the swarm
    fitness: list[float]  # the swarm's best G (control polygon), steps
    path_cost: list[float]  # G of the output Path, steps
    length: list[float]  # output path length, m
    tilt_steps: list[float]

    def mean_sd(self, name: str) -> tuple[float, float]:
        v = np.asarray(getattr(self, name), dtype=float)
        return float(v.mean()), float(v.std(ddof=1)) if len(v) > 1 else 0.0


def run_seeds(
    case: PathCase,
    method: str,
    delta: float,
    seeds: tuple[int, ...],
    params: PlannerParams | None = None,
    mechanism: SingularSet | None = None,
) -> tuple[Stats, list[PlanResult]]:
    """Plan once per seed; return the summary and the runs (`mechanism`: the singular set of a
    case without a synthetic band)."""
    p = replace(params or PlannerParams(), delta=delta)
    runs = [plan(case, p, method, s, mechanism=mechanism) for s in seeds]
    st = Stats(
        case.name,
        method,
        delta,
        tuple(seeds),
        [r.swarm.iterations for r in runs],
        [r.cpu_time for r in runs],
        [r.swarm.best_cost for r in runs],
        [r.path.cost for r in runs],
        [r.path.length for r in runs],
        [r.path.tilt_steps for r in runs],
    )
    return st, runs


def delta1_optimum(case: PathCase) -> DiskPath:
    """The certified delta = 1 optimum (tangent-arc-tangent)."""
    return shortest_around_cup(case)


def lattice_for(case: PathCase, delta: float, mechanism: SingularSet | None = None) -> LatticePath:
    """The lattice optimum at the resolution we use for each case: 1 mm without a singular band
    (one tilt level is enough), 2.5 mm x 0.1 deg over 10 deg of tilt with the synthetic band
    (about 3e5 nodes)."""
    if case.band is None:
        return lattice_optimum(case, case_predicate(case, mechanism), delta, h=1 * MM, span=0.0)
    return lattice_optimum(case, case_predicate(case), delta, h=2.5 * MM, span=10 * DEG)
