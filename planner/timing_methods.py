"""Timing methods by name: scenario [timing].method -> the container's `Trajectory` on the physics
grid.

A new method is one function here plus one line in METHODS; `scenarios.sections.timing` lists the
names.
"""

from __future__ import annotations

from collections.abc import Callable

from planner.slosh.params import SloshParams, container_params, paper_params
from planner.trajectory import Trajectory, polyline_trajectory


def slosh_params(sc) -> SloshParams:
    """The planner's pendulum: the paper's (l_f = 0.04 m, eq. 21 zeta) or the container's own
    first mode."""
    if sc.timing.slosh_params == "container":
        return container_params(sc.container.inner_radius, sc.container.fill_depth)
    return paper_params()


def _polyline(sc, profiles) -> Trajectory:
    total = sc.timing.start_delay + sum(p.duration for p in profiles)
    if total > sc.meta.duration:
        raise ValueError(
            f"the {sc.timing.method} timing needs {total:.3f} s: scenario.duration = "
            f"{sc.meta.duration:g} s must be at least that"
        )
    return polyline_trajectory(
        sc.path.start,
        sc.path.segment_angles,
        profiles,
        dt=sc.bench.physics_dt,
        duration=sc.meta.duration,
        start_delay=sc.timing.start_delay,
    )


def quintic(sc) -> Trajectory:
    from planner.profiles.quintic import QuinticRestToRest

    return _polyline(
        sc,
        [
            QuinticRestToRest.from_peak_acceleration(length, acc)
            for length, acc in zip(
                sc.path.segment_lengths, sc.timing.segment_peak_acceleration, strict=True
            )
        ],
    )


def _piecewise(sc, unit=None) -> list:
    """The paper's piecewise plan (eqs. 33-37) on the scenario's segments at its [timing] stage
    accelerations, with the paper's unit profile or `unit`."""
    from planner.paper.profiles import piecewise_profile

    return [
        piecewise_profile(float(length), float(a), unit)
        for length, a in zip(
            sc.path.segment_lengths, sc.timing.segment_peak_acceleration, strict=True
        )
    ]


def paper_piecewise(sc) -> Trajectory:
    """Eqs. 33-37 as printed, at the scenario's stage accelerations (overshoots each corner by
    1.2 %)."""
    return _polyline(sc, _piecewise(sc))


def paper_piecewise_corrected(sc) -> Trajectory:
    """The same intent without the overshoot (the monotone degree-8 unit profile), at the same
    accelerations."""
    from planner.paper.corrected import corrected_piecewise_unit

    return _polyline(sc, _piecewise(sc, corrected_piecewise_unit()))


def min_time(sc) -> Trajectory:
    from planner.min_time.polyline import (
        min_time_trajectory,
    )  # scipy.optimize (0.25 s to import): only this method

    t = sc.timing
    traj = min_time_trajectory(
        sc,
        phi_max=t.phi_max,
        phi_res=t.phi_res,
        a_max=t.a_max,
        j_max=t.j_max,
        params=slosh_params(sc),
    )
    if traj.duration > sc.meta.duration + 1e-9:
        raise ValueError(
            f"the min_time plan needs {traj.arrival:.3f} s: scenario.duration = "
            f"{sc.meta.duration:g} s must be at least that"
        )
    return traj


METHODS: dict[str, Callable[..., Trajectory]] = {
    "quintic": quintic,
    "paper_piecewise": paper_piecewise,
    "paper_piecewise_corrected": paper_piecewise_corrected,
    "min_time": min_time,
}


def plan_timing(sc) -> Trajectory:
    """The polyline's timing. A curved path ("min_time_path") is timed with the robot's axes, by
    `bench.rigs.tank.plan.container_motion`."""
    if sc.timing.method not in METHODS:
        raise ValueError(
            f"timing.method = {sc.timing.method!r}: times a curved path with the robot's axes "
            "(bench.rigs.tank.plan.container_motion), not the polyline"
        )
    return METHODS[sc.timing.method](sc)
