"""Limits at the edge: the start-position check, the hold before motion and --max-travel
(drivers.start_check); the per-driver behaviour is in the driver contract
(tests/drivers/contract.py)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from bench.cli import main
from bench.run.options import max_travel_caps
from drivers.start_check import StartCheck, StartCheckError, check_start, check_travel
from drivers.trajectory_check import TrajectoryLimitError
from robots.axes import AxisLimits

ARM = [AxisLimits(f"j{k}", "rad", -6.0, 6.0, 3.0, 10.0, 0.05) for k in range(1, 4)]
LEGS = [AxisLimits(f"leg{k}", "m", 0.5, 0.9, 0.3, 2.0, 0.002) for k in range(1, 3)]


def test_the_start_check_names_the_axis_its_offset_and_tolerance() -> None:
    tol = np.array([0.05, 0.05, 0.05])
    check_start(ARM, np.zeros(3), np.array([0.049, -0.049, 0.0]), tol, "at enable")
    with pytest.raises(
        StartCheckError,
        match=r"axis j2: at enable the actual position 0.06 rad is 0.06 rad from "
        r"the stream's start 0 rad \(tolerance 0.05 rad\)",
    ):
        check_start(ARM, np.zeros(3), np.array([0.0, 0.06, 0.07]), tol, "at enable")
    with pytest.raises(StartCheckError, match="axis j1"):
        check_start(ARM, np.zeros(3), np.array([np.nan, 0.0, 0.0]), tol, "at enable")


def test_tolerance_defaults_to_each_axis_following_window() -> None:
    assert StartCheck().tolerances(LEGS).tolist() == [0.002, 0.002]
    assert StartCheck(tolerance=(0.1, 0.2)).tolerances(LEGS).tolist() == [0.1, 0.2]
    with pytest.raises(ValueError, match="hold = -1 s: must be in"):
        StartCheck(hold_s=-1)
    assert StartCheck(hold_s=1.0).hold_cycles(0.004) == 250


def test_max_travel_caps_axes_by_name_or_by_unit() -> None:
    caps = max_travel_caps(["10deg"], ARM)
    assert caps == pytest.approx([math.radians(10)] * 3)
    caps = max_travel_caps(["10deg", "j2=0.05"], ARM)
    assert caps == pytest.approx([math.radians(10), 0.05, math.radians(10)])
    assert max_travel_caps(["leg1=20mm"], LEGS).tolist() == pytest.approx([0.02, np.inf])
    for bad, why in (
        ("20mm", "no axis in mm"),
        ("j9=1deg", "unknown axis 'j9'"),
        ("leg1=5deg", "is in m, not deg"),
        ("-1deg", "must be > 0"),
        ("0deg", "must be > 0"),
        ("ten", "must be VALUE"),
    ):
        axes = LEGS if bad.startswith("leg") else ARM
        with pytest.raises(ValueError, match=why):
            max_travel_caps([bad], axes)


def test_a_plan_beyond_its_travel_cap_is_refused_with_time_and_amount() -> None:
    t = np.linspace(0.0, 1.0, 11)
    q = np.zeros((11, 3))
    q[:, 1] = np.linspace(0.0, 0.3, 11)
    check_travel(t, q, ARM, np.array([np.inf, 0.31, np.inf]))
    with pytest.raises(
        TrajectoryLimitError,
        match=r"axis j2: the plan moves 0.3 rad from its start \(first beyond "
        r"the cap at t = 0.700 s\), more than --max-travel 0.2 rad",
    ):
        check_travel(t, q, ARM, np.array([np.inf, 0.2, np.inf]))


def test_bench_run_refuses_a_plan_beyond_max_travel_and_writes_nothing(
    tmp_path: Path, capsys
) -> None:
    assert main(["run", "water_tank", "--max-travel", "1deg", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "more than --max-travel 0.01745 rad" in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "water_tank").exists()


def test_bench_run_holds_then_moves_as_without_the_hold(tmp_path: Path, capsys) -> None:
    def run(*extra: str) -> dict:
        # the plan stays within 90 deg of its start, the start check passes at enable, every gate
        # holds: exit 0
        code = main(
            [
                "run",
                "water_tank",
                "--quiet",
                "--out",
                str(tmp_path),
                "--max-travel",
                "90deg",
                *extra,
            ]
        )
        assert code == 0, capsys.readouterr().err
        summary = json.loads((tmp_path / "water_tank" / "latest" / "summary.json").read_text())
        assert summary["verdict"]["passed"] is True and summary["faults"] == []
        return summary

    plain, held = run(), run("--hold", "0.5")
    assert plain["options"]["hold_s"] == 0.0 and held["options"]["hold_s"] == 0.5
    assert held["options"]["max_travel"] == ["90deg"] and held["cycles"] == plain["cycles"]
    # standing still for 0.5 s first changes nothing the plan's clock shows: same tracking, same
    # slosh
    assert held["peak_container_error_m"] == pytest.approx(
        plain["peak_container_error_m"], rel=0.05, abs=2e-5
    )
    assert held["peak_phi_true_rad"] == pytest.approx(plain["peak_phi_true_rad"], rel=0.02)


def test_bad_hold_is_exit_2(tmp_path: Path, capsys) -> None:
    assert main(["run", "water_tank", "--hold", "90", "--out", str(tmp_path)]) == 2
    assert "hold = 90" in capsys.readouterr().err


def test_a_real_channel_is_always_paced_and_never_hosts_simulated_drives(
    tmp_path: Path, capsys
) -> None:
    from bench.run.options import RunOptions

    assert RunOptions(driver="can", channel="can0", hardware=True, drives="remote").realtime is True
    assert RunOptions(driver="can", channel="vcan0", hardware=True).realtime is False
    assert RunOptions(driver="can", channel="can0", hardware=True).hold_s == 1.0
    assert (
        main(
            [
                "run",
                "water_tank",
                "--driver",
                "can",
                "--channel",
                "can0",
                "--hardware",
                "--out",
                str(tmp_path),
            ]
        )
        == 2
    )
    assert "with --drives local: the simulated drives would answer" in capsys.readouterr().err
