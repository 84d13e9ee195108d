"""The slosh-aware lower bound: it is Ruckig's time where the slosh limit cannot bind, it never exceeds a
feasible plan, a looser limit never raises it, and a free corner state only lowers it."""

from __future__ import annotations

from planner.min_time import plan_min_time
from planner.min_time_bound import segment_bound, slosh_lower_bound
from planner.min_time_segment import Limits
from planner.ruckig_baseline import ruckig_profile
from planner.slosh import paper_params

P = paper_params()
LIM = Limits(a_max=1.39, j_max=52.3, phi_max=0.08, phi_res=0.08)


def test_bound_is_ruckig_time_on_a_vertical_segment_where_nothing_sloshes() -> None:
    rk = ruckig_profile(0.05, LIM.a_max, LIM.j_max, LIM.v_max).duration
    coarse, fine = (segment_bound(P, 0.05, 1.5707963267948966, LIM, 0.0, LIM.phi_res, n=n) for n in (32, 96))
    # equal jerk intervals cannot place Ruckig's switch times exactly: the grid's share shrinks with N
    assert rk <= fine <= coarse < rk * (1 + 3e-3) and fine < rk * (1 + 1e-3)


def test_bound_rises_above_ruckig_when_the_slosh_limit_binds_and_falls_as_it_loosens() -> None:
    rk = ruckig_profile(0.016, LIM.a_max, LIM.j_max, LIM.v_max).duration
    tight = segment_bound(P, 0.016, 0.139, LIM, 0.0, 0.08, n=32)
    loose = segment_bound(P, 0.016, 0.139, Limits(1.39, 52.3, 0.16, 0.16), 0.0, 0.16, n=32)
    assert tight > 1.2 * rk and rk <= loose < tight


def test_a_free_corner_state_never_makes_a_segment_slower() -> None:
    at_rest = segment_bound(P, 0.044, 0.872, LIM, 0.0, 0.08, n=32)
    free = segment_bound(P, 0.044, 0.872, LIM, 0.08, 0.08, n=32)
    assert free <= at_rest * (1 + 1e-3)


def test_no_feasible_plan_beats_the_bound_segment_by_segment() -> None:
    lengths, angles = (0.103, 0.016), (1.221, 0.139)
    plan = plan_min_time(P, lengths, angles, LIM, model="linear")
    bound = slosh_lower_bound(P, lengths, angles, LIM, n=48)
    for prof, seg in zip(plan.profiles, bound.segments, strict=True):
        assert prof.duration >= seg.extrapolated and seg.duration >= seg.duration_check * (1 - 1e-3)
    assert plan.duration >= bound.duration >= plan.lower_bound
