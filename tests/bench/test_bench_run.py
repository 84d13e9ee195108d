"""`bench run water_tank` end to end: the run folder holds what the README promises, and its
numbers are physical facts (the container ends where the path ends, it tracks the plan, the
cycles match the clock)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from rerun.chunk import RrdReader

import scenarios
from planner.trajectory import xz_direction
from robots.arm.ur5e import UR5E
from tests.run_checks import assert_on_the_bench_clock, assert_run_folder, verify_rrd


@pytest.fixture(scope="module")
def run_dir(run_of) -> Path:
    return run_of("water_tank").folder  # `bench run water_tank`, exit 0


def test_run_folder_holds_recording_csv_plot_summary(run_dir: Path) -> None:
    assert_run_folder(
        run_dir,
        {"joint_trajectory.csv", "summary.json", "container_tracking.png", "water_tank.urdf"},
    )


def test_cycles_match_the_bench_clock(run_dir: Path) -> None:
    assert_on_the_bench_clock(run_dir, scenarios.load("water_tank"))


def test_container_ends_where_the_path_ends_and_tracks_the_plan(run_dir: Path) -> None:
    sc = scenarios.load("water_tank")
    data = np.loadtxt(run_dir / "joint_trajectory.csv", delimiter=",", skiprows=1)
    goal = np.asarray(sc.path.start) + sum(
        L * xz_direction(a)
        for L, a in zip(sc.path.segment_lengths, sc.path.segment_angles, strict=True)
    )
    assert np.linalg.norm(data[-1, 13:16] - goal) < 1e-5  # 10 um at rest after arrival
    s = json.loads((run_dir / "summary.json").read_text())
    assert s["peak_container_error_m"] < 1e-4  # 0.1 mm while moving at up to 0.24 m/s
    # commanded joints move only along the plan; actual joints follow within 0.1 deg
    assert np.max(np.abs(data[:, 1:7] - data[:, 7:13])) < np.radians(0.1)


def test_recording_animates_every_joint_from_the_urdf(run_dir: Path) -> None:
    rrd = next(run_dir.glob("*.rrd"))
    verify_rrd(rrd)
    reader = RrdReader(rrd)
    assert [e.application_id for e in reader.recordings()] == ["pourbench"]
    schema = str(reader.store().schema())
    for joint in UR5E.joint_names:
        assert f"/arm/joint_transforms/{joint}:Transform3D:quaternion" in schema
    assert "/world/container_actual:Points3D:positions" in schema
    assert "visual_geometries" in schema  # the URDF's geometry, logged by rerun's URDF loader


@pytest.fixture(scope="module")
def water_run(run_of):
    return run_of("water_tank").result.record


def test_the_liquid_sees_the_actual_motion_and_it_matches_the_plan(water_run) -> None:
    """PyBullet's container acceleration (one-cycle mean, 1.5 ms late) equals the planned one to
    0.1 m/s^2."""
    liq, traj = water_run.liquid, water_run.plan.trajectory
    planned = np.column_stack(
        [np.interp(liq.t - 0.0015, traj.t, traj.acceleration[:, k]) for k in range(3)]
    )
    assert np.max(np.abs(liq.accel_world - planned)) < 0.1
    assert (
        np.max(np.abs(liq.accel_world[:, [0, 2]])) > 0.5
    )  # it did move: the paper's 1.39 m/s^2 stage


def test_formula38_as_printed_reads_twice_the_two_point_slope(water_run) -> None:
    s = water_run.slosh
    big = np.abs(s.two_point) > 0.02
    ratio = np.tan(s.formula38[big]) / np.tan(s.two_point[big])
    assert np.allclose(ratio, 2.0, rtol=1e-9)
    # and the consistent two-point estimate follows the plant's mean surface tilt
    assert np.max(np.abs(s.two_point - s.true)) < 0.25 * np.max(np.abs(s.true))


def test_free_sloshing_after_arrival_is_the_containers_first_mode(water_run) -> None:
    from robots.tank.container import ContainerGeometry

    s, arrival = water_run.slosh, water_run.plan.trajectory.arrival
    after = s.t > arrival + 0.2
    t, y = s.t[after], s.true[after]
    up = np.where((y[:-1] < 0) & (y[1:] >= 0))[0]
    crossings = t[up] - y[up] * (t[up + 1] - t[up]) / (y[up + 1] - y[up])
    period = np.mean(np.diff(crossings))
    c = water_run.plan.container
    w1 = ContainerGeometry(
        c.inner_radius, c.inner_height, c.wall_thickness, c.fill_depth, c.sensor_spacing
    ).first_mode_omega(9.81)
    assert 2 * np.pi / period == pytest.approx(w1, rel=0.01)


def test_a_refused_plan_says_nothing_of_running(tmp_path, capsys) -> None:
    """A plan refused by its checks (here: an axis would travel too far) prints only that it
    planned."""
    from bench.cli import main

    argv = ["run", "water_tank", "--max-travel", "1deg", "--out", str(tmp_path)]
    assert main(argv) == 2
    out, err = capsys.readouterr()
    assert out.strip() == "water_tank: planning" and "running" not in out + err
    assert len(err.strip().splitlines()) == 1 and not any(tmp_path.iterdir())
