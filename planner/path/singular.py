"""Singularity predicates for the planner: `(ox, oz, gamma) -> bool array "is singular"`, SI,
broadcasting.

The planner only ever sees such a callable. Two sources: a synthetic plane band (known shape, for
tests and the crossing case) and a mechanism's own singular set, handed in by the caller as a
`SingularSet` (the 4-UPU's: `robots.upu.singularity.UpuSingularSet`), so the planner imports no
robot.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Protocol

import numpy as np

from planner.path.layout import PathCase, PlaneBand

Predicate = Callable[[np.ndarray, np.ndarray, np.ndarray], np.ndarray]


def plane_band(band: PlaneBand) -> Predicate:
    """Singular where |gamma - (a ox + b oz + c)| < half_width."""

    def predicate(ox: np.ndarray, oz: np.ndarray, gamma: np.ndarray) -> np.ndarray:
        return (
            np.abs(np.asarray(gamma) - (band.a * np.asarray(ox) + band.b * np.asarray(oz) + band.c))
            < band.half_width
        )

    return predicate


def never(ox: np.ndarray, oz: np.ndarray, gamma: np.ndarray) -> np.ndarray:
    """No singular set (for tests of the distance part alone)."""
    return np.zeros(np.broadcast_shapes(np.shape(ox), np.shape(oz), np.shape(gamma)), dtype=bool)


class SingularSet(Protocol):
    """A mechanism's singular set: which poses are singular, and a margin to it (0 on the set)."""

    def predicate(self, ox: np.ndarray, oz: np.ndarray, gamma: np.ndarray) -> np.ndarray: ...

    def margin(self, ox: np.ndarray, oz: np.ndarray, gamma: np.ndarray) -> np.ndarray: ...


def _mechanism(case: PathCase, mechanism: SingularSet | None) -> SingularSet:
    if mechanism is None:
        raise ValueError(
            f"path case {case.name!r} has no synthetic band: give the mechanism's singular set"
        )
    return mechanism


def case_predicate(case: PathCase, mechanism: SingularSet | None = None) -> Predicate:
    """The case's singular set: its synthetic band if it has one, else the mechanism's."""
    return plane_band(case.band) if case.band is not None else _mechanism(case, mechanism).predicate


def case_margin(case: PathCase, mechanism: SingularSet | None = None) -> Predicate:
    """A margin in the case's own units: rad to the band edge (synthetic) or the mechanism's
    margin."""
    if case.band is None:
        return _mechanism(case, mechanism).margin
    b = case.band

    def margin(ox: np.ndarray, oz: np.ndarray, gamma: np.ndarray) -> np.ndarray:
        return (
            np.abs(np.asarray(gamma) - (b.a * np.asarray(ox) + b.b * np.asarray(oz) + b.c))
            - b.half_width
        )

    return margin
