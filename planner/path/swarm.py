"""What both swarms share: the objective they minimise, the run record, and the stop rule of sec.
4c."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np


class Objective(Protocol):
    """Positions are (P, n, g): n points of g coordinates each (g = 2 for (ox, oz) control
    points)."""

    def evaluate(self, X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(repaired positions, cost (P,)); the repaired positions replace the particles' (paper
        step (4))."""
        ...

    def ideal(self, n: int) -> np.ndarray:
        """x_ideal (n, g) of eqs. 15-16."""
        ...

    def initial(self, rng: np.random.Generator, particles: int, n: int) -> np.ndarray:
        """Initial positions (P, n, g)."""
        ...


Progress = Callable[[int, float], None]


@dataclass
class SwarmResult:
    best: np.ndarray  # (n, g) repaired positions of the global best
    best_cost: float
    iterations: int
    history: list[float] = field(default_factory=list)  # global best cost after each iteration
    n_history: list[int] = field(default_factory=list)  # number of points after each iteration
    mean_history: list[float] = field(
        default_factory=list
    )  # the swarm's mean current cost after each iteration
    evaluations: int = 0


def stalled(history: list[float], window: int, tol: float) -> bool:
    """Sec. 4c stop rule: the best cost improved by less than tol over the last `window`
    iterations."""
    return len(history) > window and history[-1 - window] - history[-1] < tol


def gbest_update(
    pb: np.ndarray, pbf: np.ndarray, gb: np.ndarray | None, gbf: float
) -> tuple[np.ndarray, float]:
    """Eq. 10: the best of all personal bests and the previous global best."""
    i = int(np.argmin(pbf))
    if gb is None or pbf[i] < gbf:
        return pb[i].copy(), float(pbf[i])
    return gb, gbf
