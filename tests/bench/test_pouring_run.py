"""`bench run pouring` end to end: the 4-UPU carries the ladle along the GA-IPSO path. The folder
holds what a run promises, and its numbers are physical facts: the platform is where the IK says,
the loops stay closed, the ladle ends on the goal, the liquid starts still at the 20 deg tilt and
then sloshes at its own first mode."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from rerun.chunk import RrdReader

import scenarios
from bench.rigs.upu.recording import UPU_PREFIX, WORLD_ENTITIES
from planner.slosh.params import cylinder_omega, paper_params
from robots.upu.urdf import LEG_JOINTS
from tests.run_checks import assert_on_the_bench_clock, assert_run_folder, verify_rrd


@pytest.fixture(scope="module")
def run_dir(run_of) -> Path:
    return run_of("pouring").folder  # `bench run pouring`, exit 0


@pytest.fixture(scope="module")
def csv(run_dir: Path) -> dict[str, np.ndarray]:
    path = run_dir / "actuator_trajectory.csv"
    names = path.read_text().splitlines()[0].split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    return {n: data[:, k] for k, n in enumerate(names)}


@pytest.fixture(scope="module")
def pour_run(run_of):
    return run_of("pouring").result.record


def test_run_folder_holds_recording_csv_plots_summary(run_dir: Path) -> None:
    assert_run_folder(
        run_dir,
        {
            "actuator_trajectory.csv",
            "summary.json",
            "path_xz.png",
            "slosh_phi.png",
            "tilt.png",
            "upu_ladle.urdf",
        },
    )


def test_cycles_match_the_bench_clock(run_dir: Path) -> None:
    sc = scenarios.load("pouring")
    s = assert_on_the_bench_clock(run_dir, sc)
    assert s["timing_method"] == sc.ladle.timing and s["arrival_s"] < sc.meta.duration - 2.0


def test_platform_tracks_the_ik_pose_and_the_loop_closes(csv: dict[str, np.ndarray]) -> None:
    err = np.sqrt(sum((csv[f"o{a}_m"] - csv[f"ik_o{a}_m"]) ** 2 for a in "xyz"))
    assert err.max() < 1e-3  # 1 mm
    assert np.max(np.abs(csv["gamma_rad"] - csv["ik_gamma_rad"])) < math.radians(0.1)
    assert csv["loop_closure_m"].max() < 0.5e-3  # 0.5 mm
    # it did move: the IK pose travels the whole path
    assert np.hypot(np.ptp(csv["ik_ox_m"]), np.ptp(csv["ik_oz_m"])) > 0.15


def test_ladle_ends_at_rest_on_the_planned_goal(csv: dict[str, np.ndarray]) -> None:
    sc = scenarios.load("pouring")
    goal = np.asarray(sc.path_plan.goal)
    assert np.hypot(csv["ox_m"][-1] - goal[0], csv["oz_m"][-1] - goal[1]) < 1e-4  # 0.1 mm
    assert csv["gamma_rad"][-1] == pytest.approx(sc.path_plan.gamma0, abs=math.radians(0.01))
    last = slice(-250, None)  # the last second
    assert np.ptp(csv["ox_m"][last]) < 1e-6 and np.ptp(csv["oz_m"][last]) < 1e-6


def test_recording_verifies_and_has_the_mechanism_and_the_scene(run_dir: Path) -> None:
    rrd = next(run_dir.glob("*.rrd"))
    verify_rrd(rrd)
    reader = RrdReader(rrd)
    assert [e.application_id for e in reader.recordings()] == ["pourbench"]
    schema = str(reader.store().schema())
    for i in range(1, 5):
        for j in LEG_JOINTS:
            assert f"/{UPU_PREFIX}/joint_transforms/leg{i}_{j}:Transform3D:quaternion" in schema
    assert "visual_geometries/ladle" in schema and "visual_geometries/melt" in schema
    for (
        entity
    ) in WORLD_ENTITIES:  # each placed in the URDF's root frame: the viewer finds a transform path
        assert f"/{entity}:CoordinateFrame:frame" in schema
    for series in (
        "slosh/model",
        "slosh/true",
        "acceleration/actual_x",
        "tilt/actual",
        "following_error_deg/leg4_r1",
        "following_error_mm/leg1_p",
        "position_mm/loop_closure",
        "position_mm/ik_pose",
        "spill/margin",
    ):
        assert f"/plots/{series}:Scalars:scalars" in schema


def test_the_liquid_starts_still_at_the_ladles_tilt(pour_run) -> None:
    """Started in the tilted equilibrium: nothing sloshes before the motion (a flat-in-the-ladle
    start would swing by the 0.35 rad tilt)."""
    s = pour_run.slosh
    before = s.t < pour_run.plan.trajectory.motion_start
    assert np.max(np.abs(s.true[before])) < 2e-3
    assert np.mean(pour_run.liquid.tilt[before]) == pytest.approx(math.radians(20.0), abs=1e-4)


def test_the_liquid_sees_the_ladles_actual_motion(pour_run) -> None:
    """The constant tilt makes the cylinder bottom's acceleration the tilt centre's. The plant
    reads PyBullet's as a velocity difference over one control cycle (4 ms): the planned velocity
    differenced the same way (1 ms later, the read after the step) matches it to 3 % of the peak
    |a| (3.5 m/s^2 under the min-time plan) in all three axes; y, planned 0, is the closed-loop
    mechanism's lateral ring (0.09 m/s^2)."""
    liq, traj = pour_run.liquid, pour_run.plan.trajectory
    assert np.ptp(traj.tilt) < 1e-12
    window, late = 0.004, 0.001
    planned = np.column_stack(
        [
            (
                np.interp(liq.t - late, traj.t, traj.velocity[:, k])
                - np.interp(liq.t - late - window, traj.t, traj.velocity[:, k])
            )
            / window
            for k in range(3)
        ]
    )
    peak = np.max(np.linalg.norm(planned, axis=1))
    assert peak > 2.0
    assert np.max(np.abs(liq.accel_world - planned)) < 0.03 * peak


def test_free_slosh_after_arrival_is_the_equivalent_cylinders_first_mode(pour_run) -> None:
    sc, s = pour_run.scenario, pour_run.slosh
    after = s.t > pour_run.plan.trajectory.arrival + 0.2
    t, y = s.t[after], s.true[after]
    up = np.where((y[:-1] < 0) & (y[1:] >= 0))[0]
    assert len(up) >= 4
    crossings = t[up] - y[up] * (t[up + 1] - t[up]) / (y[up + 1] - y[up])
    omega = 2 * np.pi / np.mean(np.diff(crossings))
    g_eff = 9.81 * math.cos(float(pour_run.liquid.tilt[-1]))  # the ladle rests tilted 20 deg
    w1 = cylinder_omega(sc.ladle.inner_radius_equivalent, sc.ladle.fill_depth, g_eff)
    assert omega == pytest.approx(w1, rel=0.01)
    # ... and not the upright cylinder's (3 % higher), nor the paper's pendulum (l_f = 0.04 m: 15.66
    # rad/s)
    assert (
        abs(omega / cylinder_omega(sc.ladle.inner_radius_equivalent, sc.ladle.fill_depth, 9.81) - 1)
        > 0.02
    )
    assert omega < 0.6 * paper_params().omega_n


def test_replication_flags_the_papers_l_f_against_the_ladle() -> None:
    from bench.replication.checks.ladle import entries

    e = {x.id: x for x in entries()}["sec5.2.1.l_f_vs_ladle_mode"]
    assert (
        e.paper_value == 0.04
        and e.computed_value == pytest.approx(0.133, abs=1e-3)
        and e.agrees is False
    )
