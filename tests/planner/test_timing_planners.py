"""Baselines (Ruckig, ZV/ZVD shapers) and the slosh-constrained min-time planner, on the pendulum
model."""

from __future__ import annotations

import math

import numpy as np
import pytest

from planner.min_time.polyline import lower_bound, plan_min_time, verify
from planner.min_time.segment import Limits
from planner.paper.search import search_segment
from planner.profiles.jerk import PiecewiseJerkProfile
from planner.profiles.ruckig import ruckig_limits_factory, ruckig_profile
from planner.profiles.shapers import ShapedProfile, shaped_factory, shaper
from planner.slosh.params import SloshParams, paper_params
from planner.slosh.path import segment_response

P = paper_params()
LENGTHS = (0.103, 0.014, 0.016, 0.044)
ANGLES = (1.221, 1.954, 0.139, 0.872)
LIM = Limits(a_max=1.39, j_max=52.3, phi_max=0.08, phi_res=0.08)


def test_jerk_profile_integrates_exactly() -> None:
    prof = PiecewiseJerkProfile(np.array([0.1, 0.2, 0.1]), np.array([10.0, 0.0, -10.0]))
    t = np.linspace(0.0, prof.duration, 4001)
    s, v, a = prof.evaluate(t)
    assert np.allclose(np.gradient(s, t), v, atol=1e-5) and np.allclose(
        np.gradient(v, t), a, atol=1e-3
    )
    assert prof.end_state[2] == pytest.approx(
        0.0, abs=1e-12
    )  # jerks cancel: back to zero acceleration


def test_ruckig_is_time_optimal_within_limits() -> None:
    prof = ruckig_profile(0.103, 1.39, 52.3)
    t = np.linspace(0.0, prof.duration, 20001)
    s, v, a = prof.evaluate(t)
    assert s[-1] == pytest.approx(0.103, abs=1e-12) and abs(v[-1]) < 1e-12
    assert np.max(np.abs(a)) <= 1.39 + 1e-9 and prof.peak_jerk <= 52.3 + 1e-9
    bang, tj = 2.0 * math.sqrt(0.103 / 1.39), 1.39 / 52.3  # infinite-jerk time, jerk ramp time
    assert prof.duration == pytest.approx(
        tj + math.sqrt(tj**2 + bang**2), rel=1e-9
    )  # 7-phase closed form


def test_zv_and_zvd_cancel_the_residual_and_zvd_is_robust() -> None:
    base = ruckig_profile(0.05, 1.39, 52.3)
    raw = segment_response(P, base, 0.0).residual
    for kind, bound in (("zv", 1e-3), ("zvd", 1e-3)):
        sh = shaper(kind, P.omega_n, P.zeta)
        assert sum(sh.amplitudes) == pytest.approx(1.0)
        assert segment_response(P, ShapedProfile(base, sh), 0.0).residual < bound * raw
    off = SloshParams(
        omega_n=1.1 * P.omega_n, zeta=P.zeta
    )  # the real mode is 10 % stiffer than assumed
    zv = segment_response(off, ShapedProfile(base, shaper("zv", P.omega_n, P.zeta)), 0.0).residual
    zvd = segment_response(off, ShapedProfile(base, shaper("zvd", P.omega_n, P.zeta)), 0.0).residual
    assert zvd < 0.2 * zv


def test_shaping_does_not_raise_the_peak_acceleration() -> None:
    base = ruckig_profile(0.05, 1.39, 52.3)
    prof = ShapedProfile(base, shaper("zvd", P.omega_n, P.zeta))
    t = np.linspace(0.0, prof.duration, 20001)
    s, _, a = prof.evaluate(t)
    assert np.max(np.abs(a)) <= 1.39 + 1e-9 and s[-1] == pytest.approx(0.05)
    assert prof.duration == pytest.approx(base.duration + P.period)


def test_min_time_plan_is_safe_in_eq18_and_bounded() -> None:
    """Safe where it matters: eq. 18 with the vertical acceleration (consistent signs), on a grid
    2x finer and a tolerance 10x tighter than the planner's own check, with no slack on the
    limits."""
    plan = plan_min_time(P, LENGTHS, ANGLES, LIM)
    run = verify(P, plan, dt=2.5e-4, tail=0.5)
    assert (
        run.peak_motion <= LIM.phi_max
        and run.residual <= LIM.phi_res
        and run.peak_after <= LIM.phi_res
    )
    assert (
        run.peak_motion > 0.97 * LIM.phi_max
    )  # and it uses the slosh budget: time-optimal means at the limit
    assert plan.duration >= plan.lower_bound == pytest.approx(lower_bound(LENGTHS, LIM))
    for prof in plan.profiles:
        assert prof.peak_acceleration <= LIM.a_max * (1 + 1e-6) and prof.peak_jerk <= LIM.j_max * (
            1 + 1e-9
        )
        s, v, a = prof.evaluate(np.array([0.0, prof.duration]))
        assert s[-1] == pytest.approx(prof.length, abs=1e-7) and np.all(np.abs(v) < 1e-7)
        assert prof.evaluate(np.linspace(0, prof.duration, 2001))[1].min() > -1e-6  # never backs up


def test_min_time_beats_shaped_ruckig_on_one_segment() -> None:
    """Ruckig + ZV at the full limits is one feasible motion of the same problem; the optimum is
    not slower."""
    make = shaped_factory(ruckig_limits_factory(LIM.a_max, LIM.j_max), "zv", P.omega_n, P.zeta)
    best = search_segment(P, make, 0.044, ANGLES[3], LIM.phi_max, LIM.phi_res, a_hi=LIM.a_max)
    assert best.feasible and best.run.peak <= LIM.phi_max  # the fastest feasible Ruckig + ZV
    plan = plan_min_time(P, LENGTHS[3:], ANGLES[3:], LIM)
    assert plan.duration < best.profile.duration


def test_bad_limits_name_themselves() -> None:
    with pytest.raises(ValueError, match="phi_max"):
        Limits(a_max=1.0, j_max=10.0, phi_max=0.0, phi_res=0.1)
    with pytest.raises(ValueError, match="corner_residual"):
        plan_min_time(P, LENGTHS, ANGLES, LIM, corner_residual=0.5)


def test_a_scenarios_min_time_plan_is_remembered_only_for_the_same_inputs() -> None:
    """Campaign points that share a plan's inputs share the plan; a point whose pendulum differs
    (the container's own mode at another fill depth) gets its own."""
    import scenarios
    from planner.min_time.polyline import _scenario_plan
    from planner.timing_methods import plan_timing

    base = ["timing.method=min_time", "timing.slosh_params=container"]
    a = plan_timing(scenarios.load("water_tank", [*base, "container.fill_depth=0.1"]))
    hits = _scenario_plan.cache_info().hits
    b = plan_timing(
        scenarios.load(
            "water_tank", [*base, "container.fill_depth=0.1", "liquid.damping=boundary_layer"]
        )
    )
    assert _scenario_plan.cache_info().hits == hits + 1 and np.array_equal(a.position, b.position)
    c = plan_timing(scenarios.load("water_tank", [*base, "container.fill_depth=0.06"]))
    assert _scenario_plan.cache_info().hits == hits + 1 and c.arrival != a.arrival
