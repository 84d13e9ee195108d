"""The paper's "search method" (sec. 6 (3)): per segment, the largest a_max whose slosh stays below
phi_max.

For each segment in turn, with the slosh state the previous one left: the largest peak acceleration
a in [a_lo, a_hi] for which max |phi| during the segment <= phi_max and the free-slosh amplitude
after it <= the residual limit (phi_max at a corner, phi_res after the last segment). Feasibility is
not monotone in a (a resonant duration can cancel the residual), so the search scans a geometric
grid downward from a_hi, takes the first feasible point and bisects the boundary above it to a
relative tolerance `rel_tol`. Works for any profile family: `make(length, a) -> SegmentProfile`.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from planner.slosh.params import SloshParams
from planner.slosh.path import SegmentRun, segment_response
from planner.trajectory import SegmentProfile

ProfileFactory = Callable[[float, float], SegmentProfile]


@dataclass(frozen=True)
class SegmentChoice:
    a_max: float  # m/s^2
    profile: SegmentProfile
    run: SegmentRun
    feasible: bool  # False if even a_lo breaks the limits (the carried slosh is already too big)
    evaluations: int


def _check(name: str, val: float, lo: float, hi: float) -> None:
    if not (lo < val <= hi):
        raise ValueError(f"{name} = {val}: must be in ({lo:g}, {hi:g}]")


def search_segment(
    p: SloshParams,
    make: ProfileFactory,
    length: float,
    theta_a: float,
    phi_max: float,
    residual_max: float,
    x0: tuple[float, float] = (0.0, 0.0),
    a_lo: float = 0.01,
    a_hi: float = 10.0,
    rel_tol: float = 1e-3,
    n_scan: int = 25,
    dt: float = 1e-3,
) -> SegmentChoice:
    """The largest feasible peak acceleration of one segment, to `rel_tol`."""
    _check("phi_max", phi_max, 0.0, 1.0)
    _check("residual_max", residual_max, 0.0, 1.0)
    _check("a_lo", a_lo, 0.0, a_hi)
    _check("rel_tol", rel_tol, 0.0, 0.5)
    count = 0

    def trial(a: float) -> tuple[bool, SegmentProfile, SegmentRun]:
        nonlocal count
        count += 1
        prof = make(length, a)
        run = segment_response(p, prof, theta_a, x0, dt)
        return run.peak <= phi_max and run.residual <= residual_max, prof, run

    grid = np.geomspace(a_hi, a_lo, n_scan)
    above = None
    for a in grid:
        ok, prof, run = trial(float(a))
        if ok:
            lo, best = float(a), (prof, run)
            break
        above = float(a)
    else:
        return SegmentChoice(float(a_lo), prof, run, False, count)
    if above is not None:
        hi = above
        while hi / lo - 1.0 > rel_tol:
            mid = float(np.sqrt(lo * hi))
            ok, prof, run = trial(mid)
            if ok:
                lo, best = mid, (prof, run)
            else:
                hi = mid
    return SegmentChoice(lo, best[0], best[1], True, count)


@dataclass(frozen=True)
class PathSearch:
    choices: list[SegmentChoice]

    @property
    def a_max(self) -> list[float]:
        return [c.a_max for c in self.choices]

    @property
    def profiles(self) -> list[SegmentProfile]:
        return [c.profile for c in self.choices]

    @property
    def duration(self) -> float:
        return float(sum(c.profile.duration for c in self.choices))

    @property
    def feasible(self) -> bool:
        return all(c.feasible for c in self.choices)


def search_path(
    p: SloshParams,
    make: ProfileFactory,
    lengths: Sequence[float],
    angles: Sequence[float],
    phi_max: float,
    phi_res: float | None = None,
    a_hi: float = 10.0,
    **kw: float,
) -> PathSearch:
    """Segment by segment, carrying the slosh state; residual <= phi_max at corners, <= phi_res
    at the end."""
    if len(lengths) != len(angles):
        raise ValueError(
            f"lengths ({len(lengths)}) and angles ({len(angles)}): must have the same length"
        )
    phi_res = phi_max if phi_res is None else phi_res
    state = (0.0, 0.0)
    out = []
    for i, (length, th) in enumerate(zip(lengths, angles, strict=True)):
        res = phi_res if i == len(lengths) - 1 else phi_max
        c = search_segment(p, make, float(length), float(th), phi_max, res, state, a_hi=a_hi, **kw)
        out.append(c)
        state = c.run.end_state
    return PathSearch(out)


@dataclass(frozen=True)
class CommonChoice:
    a_max: float
    profiles: list[SegmentProfile]
    feasible: bool
    evaluations: int


def search_common(
    p: SloshParams,
    make_path: Callable[[float], list[SegmentProfile]],
    angles: Sequence[float],
    phi_max: float,
    phi_res: float,
    a_lo: float = 0.01,
    a_hi: float = 10.0,
    rel_tol: float = 1e-3,
    n_scan: int = 25,
    dt: float = 1e-3,
) -> CommonChoice:
    """One acceleration for the whole path (a global plan, or one limit set for a controller):
    the largest for which the whole motion keeps max |phi| <= phi_max and the residual at arrival
    <= phi_res."""
    from planner.slosh.path import path_response  # local: keeps this module's import light

    _check("phi_max", phi_max, 0.0, 1.0)
    _check("phi_res", phi_res, 0.0, 1.0)
    count = 0

    def ok(a: float) -> tuple[bool, list[SegmentProfile]]:
        nonlocal count
        count += 1
        profs = make_path(a)
        run = path_response(p, profs, angles, dt=dt, tail=0.0)
        return run.peak_motion <= phi_max and run.residual <= phi_res, profs

    above = None
    for a in np.geomspace(a_hi, a_lo, n_scan):
        good, profs = ok(float(a))
        if good:
            lo, best = float(a), profs
            break
        above = float(a)
    else:
        return CommonChoice(float(a_lo), profs, False, count)
    if above is not None:
        hi = above
        while hi / lo - 1.0 > rel_tol:
            mid = float(np.sqrt(lo * hi))
            good, profs = ok(mid)
            if good:
                lo, best = mid, profs
            else:
                hi = mid
    return CommonChoice(lo, best, True, count)
