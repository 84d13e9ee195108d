"""The whole-path min-time planner (planner/min_time/path.py) and its bounds.

Facts checked: on one straight segment it solves the segment planner's problem, so both find the
same time; on a curved, tilting path its plan, rebuilt as the bench's Trajectory and re-simulated by
an independent integrator (DOP853 through `Excitation.from_trajectory`), meets the slosh,
acceleration and axis limits; nothing is faster than the kinematic bound, and the plan is within 3 %
of its local LP bound; the geometry's chain rule and the axis map's derivatives agree with finite
differences.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from planner.curves.geometry import AxisMap, PathGeometry, straight_geometry
from planner.min_time.kinematic_bound import kinematic_bound
from planner.min_time.path import plan_path_min_time
from planner.min_time.path_bound import local_bound
from planner.min_time.polyline import plan_min_time
from planner.min_time.segment import Limits
from planner.slosh.excitation import Excitation
from planner.slosh.metrics import residual_amplitude
from planner.slosh.nonlinear import simulate_nonlinear
from planner.slosh.params import paper_params
from tests.planner.test_path_timing import arc_path

LIM = Limits(a_max=1.39, j_max=52.3, phi_max=0.08, phi_res=0.08)


def tilted_arc() -> PathGeometry:
    """The 0.3 m-radius arc of the path-timing tests (0.2 m, tilt 20 -> 10 deg) as the ladle's
    tilt centre."""
    from bench.planning.scenario_path import tilted_geometry

    return tilted_geometry(arc_path(), 5, name="tilted arc")


def test_on_one_straight_segment_it_finds_the_segment_planner_s_time() -> None:
    p = paper_params()
    whole = plan_path_min_time(p, straight_geometry(0.103, 1.221), LIM)
    seg = plan_min_time(p, [0.103], [1.221], LIM)
    assert whole.duration == pytest.approx(seg.duration, rel=0.01)
    assert whole.truth.peak_phi <= LIM.phi_max and whole.truth.residual <= LIM.phi_res
    assert whole.truth.peak_acc <= LIM.a_max * (1 + 1e-6)


def test_kinematic_bound_of_a_straight_line_is_bang_bang() -> None:
    lim = Limits(a_max=2.0, j_max=1e4, phi_max=0.5, phi_res=0.5, v_max=0.3)
    b = kinematic_bound(straight_geometry(0.2, 0.3), lim)
    # accelerate to 0.3 m/s (0.0225 m), cruise, decelerate: 2 v / a + (L - v^2 / a) / v
    assert b.duration == pytest.approx(2 * 0.3 / 2.0 + (0.2 - 0.3**2 / 2.0) / 0.3, rel=1e-3)
    assert abs(b.duration - b.duration_coarse) < 1e-3 * b.duration


@pytest.fixture(scope="module")
def ladle_plan():
    from bench.rigs.upu.ladle_slosh import ladle_mode_params
    from robots.upu.robot import UpuRobot

    geom = tilted_arc()
    axes = AxisMap.of_robot(UpuRobot(), geom)
    p = ladle_mode_params(0.243, 0.37)
    lim = Limits(a_max=3.0, j_max=52.3, phi_max=0.05, phi_res=0.02)
    return p, geom, axes, lim, plan_path_min_time(p, geom, lim, axes)


def test_the_plan_meets_every_limit_in_an_independent_simulation(ladle_plan) -> None:
    p, geom, axes, lim, plan = ladle_plan
    traj = geom.trajectory(plan.profile, dt=2.5e-4, duration=plan.duration)
    r = simulate_nonlinear(
        p, Excitation.from_trajectory(traj), method="dop853", rtol=1e-10, atol=1e-12
    )
    assert np.max(np.abs(r.phi)) <= lim.phi_max
    assert residual_amplitude(p, r.phi[-1], r.phi_dot[-1]) <= lim.phi_res * (1 + 1e-3)
    assert np.max(np.linalg.norm(traj.acceleration, axis=1)) <= lim.a_max * (1 + 1e-5)
    # the axes by IK of the sampled trajectory, differentiated numerically: an independent chain
    # rule
    q = axes.spline(np.clip(plan.profile.evaluate(traj.t)[0], 0.0, geom.length))
    qd = np.gradient(q, traj.t, axis=0)
    assert np.max(np.abs(qd) / axes.qd_max) <= 1.0 + 1e-3
    # the slosh limit, not the kinematics, is what sets the time: well above the kinematic bound
    assert plan.duration > 1.2 * kinematic_bound(geom, lim, axes).duration


def test_the_plan_is_within_3_percent_of_its_local_bound(ladle_plan) -> None:
    p, geom, axes, lim, plan = ladle_plan
    kin = kinematic_bound(geom, lim, axes).duration
    loc = local_bound(p, geom, lim, plan, axes)
    assert kin <= loc.duration <= plan.duration * (1 + 1e-3)
    assert plan.duration <= 1.03 * loc.duration


def test_trajectory_is_the_chain_rule_of_the_geometry() -> None:
    from planner.profiles.quintic import QuinticRestToRest

    geom = tilted_arc()
    prof = QuinticRestToRest.from_peak_acceleration(
        geom.length, 0.5
    )  # any rest-to-rest s(t) will do
    traj = geom.trajectory(prof, dt=1e-4, duration=prof.duration)
    for x, dx in ((traj.position, traj.velocity), (traj.velocity, traj.acceleration)):
        num = np.gradient(x, traj.t, axis=0)
        assert np.max(np.abs(num[2:-2] - dx[2:-2])) < 1e-4 * np.max(np.abs(dx))
    num = np.gradient(traj.tilt, traj.t)
    assert np.max(np.abs(num[2:-2] - traj.tilt_rate[2:-2])) < 1e-4 * np.max(np.abs(traj.tilt_rate))
    assert traj.position[-1, [0, 2]] == pytest.approx(arc_path().xz[-1], abs=1e-6)
    assert math.degrees(traj.tilt[0]) == pytest.approx(20.0, abs=0.05)


def test_axis_map_derivatives_match_finite_differences_of_the_ik() -> None:
    from robots.upu.robot import UpuRobot

    geom = tilted_arc()
    robot = UpuRobot()
    axes = AxisMap.of_robot(robot, geom)
    s = np.linspace(0.02, geom.length - 0.02, 7)
    eps = 1e-5

    def ik(sv: np.ndarray) -> np.ndarray:
        x, _, _, g, _, _ = geom.at(sv)
        return robot.joint_stream(sv, geom.embed(x), g)

    num = (ik(s + eps) - ik(s - eps)) / (2 * eps)
    d1, _ = axes.derivatives(s)
    assert np.max(np.abs(d1 - num)) < 1e-5 * np.max(np.abs(num))


def test_pinned_corners_plan_the_segments_jointly_no_slower_than_one_after_another() -> None:
    """Two segments of the paper's polyline (0.014 m up-left, then 0.016 m nearly level): the
    greedy segment planner's plan, at rest at the corner, is one the joint LP may choose, so the
    joint plan with its share of time searched is no slower (to the grids' 0.5 %), and it meets
    the limits in eq. 18."""
    from planner.curves.plane import Polyline
    from planner.min_time.phases import plan_phased

    p, lengths, angles = paper_params(), [0.014, 0.016], [1.954, 0.139]
    greedy = plan_min_time(p, lengths, angles, LIM)
    geom = PathGeometry(Polyline.build(lengths, angles), np.zeros(3), name="two segments")
    shares = np.array([prof.duration for prof in greedy.profiles])
    joint = plan_phased(
        p, geom, LIM, geom.curve.features()[0], rest=True, ratios=shares, max_evals=20
    ).plan
    assert joint.duration <= greedy.duration * 1.005
    assert joint.truth.peak_phi <= LIM.phi_max and joint.truth.residual <= LIM.phi_res
    corner_t = joint.phases.ratios[0] * joint.duration
    s, v, a = joint.profile.evaluate(np.array([corner_t]))
    assert (
        s[0] == pytest.approx(0.014, abs=1e-9) and abs(v[0]) < 1e-9 and abs(a[0]) < 1e-6
    )  # at rest there


def test_a_tight_arc_is_met_on_its_own_steps_and_saves_the_stop() -> None:
    """The same two segments joined by a 1.49 mm-radius arc (2.7 mm long): with the arc's ends
    pinned the plan settles, passes the arc no faster than its centripetal limit sqrt(a_max r)
    allows, meets every limit in an independent simulation (DOP853 through the bench's
    Trajectory), and beats stopping at the sharp corner."""
    from planner.curves.plane import ArcPolyline
    from planner.min_time.phases import plan_curve

    p, lengths, angles = paper_params(), [0.014, 0.016], [1.954, 0.139]
    geom = PathGeometry(ArcPolyline.build(lengths, angles, 0.0027), np.zeros(3), name="one arc")
    plan = plan_curve(p, geom, LIM)
    assert plan.settled and plan.phases.count == 3
    traj = geom.trajectory(plan.profile, dt=2.5e-4, duration=plan.duration)
    r = simulate_nonlinear(
        p, Excitation.from_trajectory(traj), method="dop853", rtol=1e-10, atol=1e-12
    )
    assert np.max(np.abs(r.phi)) <= LIM.phi_max
    assert residual_amplitude(p, r.phi[-1], r.phi_dot[-1]) <= LIM.phi_res * (1 + 1e-3)
    assert np.max(np.linalg.norm(traj.acceleration, axis=1)) <= LIM.a_max * (1 + 1e-3)
    _, arc_start, arc_len, *_ = geom.curve.pieces[1]
    s, v, _ = plan.profile.evaluate(traj.t)
    in_arc = (s > arc_start) & (s < arc_start + arc_len)
    assert np.max(v[in_arc]) <= math.sqrt(LIM.a_max * geom.curve.radius) * (1 + 1e-3)
    assert plan.duration < 0.97 * plan_min_time(p, lengths, angles, LIM).duration
