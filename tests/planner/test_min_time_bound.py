"""The slosh-aware lower bound: it is Ruckig's time where the slosh limit cannot bind, it never
exceeds a feasible plan, a looser limit never raises it, and a free corner state only lowers it."""

from __future__ import annotations

from planner.min_time.bound import segment_bound, slosh_lower_bound
from planner.min_time.polyline import plan_min_time
from planner.min_time.segment import Limits
from planner.profiles.ruckig import ruckig_profile
from planner.slosh.params import paper_params

P = paper_params()
LIM = Limits(a_max=1.39, j_max=52.3, phi_max=0.08, phi_res=0.08)


def test_bound_is_ruckig_time_on_a_vertical_segment_where_nothing_sloshes() -> None:
    rk = ruckig_profile(0.05, LIM.a_max, LIM.j_max, LIM.v_max).duration
    coarse, fine = (
        segment_bound(P, 0.05, 1.5707963267948966, LIM, 0.0, LIM.phi_res, n=n) for n in (32, 96)
    )
    # equal jerk intervals cannot place Ruckig's switch times exactly: the grid's share shrinks with
    # N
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


def test_the_paired_bound_lies_between_the_slosh_free_time_and_a_real_plan() -> None:
    """Two level segments, 0.05 m out and 0.03 m back (a 180 deg corner): level, eq. 18's
    stiffness is eq. 19's, so the joint plan (corner pinned at rest, share searched, checked in
    eq. 18) is a plan of the bound's own model; the pair bound (the corner exact, extrapolated
    over the jerk grid) may not exceed it, nor be below the slosh-free Ruckig times."""
    import math

    import numpy as np

    from planner.curves.geometry import PathGeometry
    from planner.curves.plane import Polyline
    from planner.min_time.pair_bound import pair_bound
    from planner.min_time.phases import plan_phased

    p, lim = paper_params(), Limits(1.39, 52.3, 0.08, 0.04)
    lengths, angles = [0.05, 0.03], [0.0, math.pi]
    geom = PathGeometry(Polyline.build(lengths, angles), np.zeros(3), name="out and back")
    plan = plan_phased(p, geom, lim, geom.curve.features()[0], rest=True, max_evals=20).plan
    bound = pair_bound(p, (0.05, 0.0), (0.03, math.pi), lim, 0.0, lim.phi_res, n=16)
    ruckig = sum(ruckig_profile(x, lim.a_max, lim.j_max).duration for x in lengths)
    assert ruckig <= bound.duration <= plan.duration * (1 + 1e-3)
