"""The figures of a whole-path min-time plan that a run's summary.json carries, the same for both
robots."""

from __future__ import annotations

from typing import TYPE_CHECKING

if (
    TYPE_CHECKING
):  # the planner (scipy's HiGHS) is imported by the runs that use it, not by every summary
    from planner.min_time.path import PathPlan


def min_time_summary(plan: PathPlan | None) -> dict | None:
    """The plan's own figures (eq. 18 on the planned motion, in the model it was planned in);
    None when the run was timed otherwise (a unit profile, the segment planner)."""
    if plan is None:
        return None
    tr, lim = plan.truth, plan.limits
    return {
        "duration_s": plan.duration,
        "model": "eq. 18 (consistent) on the planned motion, the planner's pendulum",
        "peak_phi_rad": tr.peak_phi,
        "residual_phi_rad": tr.residual,
        "peak_acceleration_m_s2": tr.peak_acc,
        "axis_speed_use": tr.axis_speed,
        "axis_acceleration_use": tr.axis_acc,
        "limits": {
            "phi_max_rad": lim.phi_max,
            "phi_res_rad": lim.phi_res,
            "a_max_m_s2": lim.a_max,
            "j_max_m_s3": lim.j_max,
        },
        "phases": 1 if plan.phases is None else plan.phases.count,
        "lp_solves": plan.lp_solves,
        "schedule_updates": plan.fixed_point_iterations,
        "settled": plan.settled,
    }
