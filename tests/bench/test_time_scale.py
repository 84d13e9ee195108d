"""`[bench] speed_scale` / `--speed-scale`: the planned motion run slower on the same path
(planner.time_scale)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import scenarios
from bench.cli import main
from bench.rigs.arm.rig import ArmRig
from drivers.trajectory_check import check_setpoint_stream
from planner.profiles.quintic import QuinticRestToRest
from planner.time_scale import time_scaled
from planner.trajectory import polyline_trajectory

ANGLES = [1.221, 1.954, 0.139, 0.872]


def _profiles():
    return [
        QuinticRestToRest.from_peak_acceleration(length, acc)
        for length, acc in zip([0.103, 0.014, 0.016, 0.044], [1.39, 1.07, 0.24, 0.36], strict=True)
    ]


def _polyline(dt: float, duration: float = 3.0):
    return polyline_trajectory(
        [0.45, 0.2, 0.35], ANGLES, _profiles(), dt=dt, duration=duration, start_delay=0.2
    )


def test_scale_one_is_the_plan_itself() -> None:
    traj = _polyline(1e-3)
    assert time_scaled(traj, 1.0) is traj


@pytest.mark.parametrize("s", [0.5, 0.25])
def test_the_scaled_motion_is_the_same_path_at_s_of_the_speed(s: float) -> None:
    """Against the same profiles sampled exactly at the mapped times tau = t0 + s (t - t0):
    position to 1e-9 m (cubic Hermite between samples), velocity x s, acceleration x s^2; rest
    and settling keep their lengths."""
    dt = 1e-3
    traj = _polyline(dt)
    got = time_scaled(traj, s)
    truth = _polyline(
        dt * s, duration=traj.duration
    )  # the exact profiles on the grid of the mapped times
    t0, ta = traj.motion_start, traj.arrival
    assert got.motion_start == t0 and got.arrival == pytest.approx(t0 + (ta - t0) / s, abs=1e-12)
    assert got.duration - got.arrival == pytest.approx(traj.duration - ta, abs=dt)
    moving = (got.t >= t0) & (got.t <= got.arrival)
    k = np.rint((t0 + s * (got.t[moving] - t0)) / (dt * s)).astype(int)
    assert np.max(np.abs(got.position[moving] - truth.position[k])) < 1e-9
    assert np.max(np.abs(got.velocity[moving] - s * truth.velocity[k])) < 1e-6
    assert np.max(np.abs(got.acceleration[moving] - s**2 * truth.acceleration[k])) < 1e-3 * s**2
    assert np.abs(got.position[-1] - traj.position[-1]).max() < 1e-12
    vmax = np.linalg.norm(traj.velocity, axis=1).max()
    assert np.linalg.norm(got.velocity, axis=1).max() == pytest.approx(s * vmax, rel=1e-3)


@pytest.mark.parametrize("bad", [0.0, -0.5, 1.5, float("nan")])
def test_a_scale_outside_its_range_is_named(bad: float) -> None:
    with pytest.raises(ValueError, match=r"speed_scale = .*: must be in \[0.01, 1\]"):
        time_scaled(_polyline(1e-3), bad)


def test_the_joint_stream_is_checked_at_the_scaled_speed() -> None:
    """The whole-stream check sees the slower stream: joint velocity peaks x s, accelerations x
    s^2 (to the control grid's finite differences)."""
    s = 0.5
    base = ArmRig(scenarios.load("water_tank")).plan()
    slow = ArmRig(scenarios.load("water_tank", [f"bench.speed_scale={s}"])).plan()
    pb = check_setpoint_stream(base.control_t, base.q, _axes())
    ps = check_setpoint_stream(slow.control_t, slow.q, _axes())
    moving = pb["peak_velocity"] > 1e-3
    np.testing.assert_allclose(
        ps["peak_velocity"][moving] / pb["peak_velocity"][moving], s, rtol=0.02
    )
    np.testing.assert_allclose(
        ps["peak_acceleration"][moving] / pb["peak_acceleration"][moving], s**2, rtol=0.05
    )
    np.testing.assert_allclose(slow.q[-1], base.q[-1], atol=1e-12)


def _axes():
    from bench.rigs.arm.rig import arm_robot

    return arm_robot(scenarios.load("water_tank")).axes


def test_bench_run_at_half_speed_records_the_scale_and_sloshes_less(tmp_path: Path, capsys) -> None:
    def run(*extra: str) -> dict:
        # water_tank's gates (tracking, following error, spill margin, no fault) hold at either
        # speed: exit 0
        assert main(["run", "water_tank", "--quiet", "--out", str(tmp_path), *extra]) == 0, (
            capsys.readouterr().err
        )
        summary = json.loads((tmp_path / "water_tank" / "latest" / "summary.json").read_text())
        assert summary["verdict"]["passed"] is True and summary["faults"] == []
        return summary

    full, half = run(), run("--speed-scale", "0.5")
    assert full["speed_scale"] == 1.0 and half["speed_scale"] == 0.5
    assert half["overrides"] == ["bench.speed_scale=0.5"]
    assert half["planned_motion_s"] == pytest.approx(2 * full["planned_motion_s"], abs=2e-3)
    assert half["cycles"] > full["cycles"]
    # the plant's slosh: the same path at half the speed, a quarter of the acceleration
    assert half["peak_phi_true_rad"] < 0.6 * full["peak_phi_true_rad"], (
        half["peak_phi_true_rad"],
        full["peak_phi_true_rad"],
    )


def test_speed_scale_options_that_cannot_apply_exit_2(tmp_path: Path, capsys) -> None:
    out = ["--out", str(tmp_path)]
    assert main(["run", "water_tank", "--speed-scale", "2", *out]) == 2
    assert "bench.speed_scale" in capsys.readouterr().err
    assert (
        main(["run", "water_tank", "--speed-scale", "0.5", "--set", "bench.speed_scale=0.4", *out])
        == 2
    )
    assert "give one of them" in capsys.readouterr().err
    assert main(["drives", "--channel", "virtual", "--speed-scale", "0.5"]) == 2
    assert "need --scenario" in capsys.readouterr().err
    assert not (tmp_path / "water_tank").exists()
