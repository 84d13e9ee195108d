"""`bench run --drives remote` against `bench drives --scenario` on the same bus: the plant lives
behind the bus, the master records only what crosses it, and both sides write recordings that
share one recording id."""

from __future__ import annotations

import json
import threading
import time
from pathlib import Path

import numpy as np
import pytest
from rerun.chunk import RrdReader

from bench.cli import main


def test_master_and_plant_in_separate_roles_agree(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    channel = f"virtual:remote-{time.monotonic_ns()}"
    plant_out, master_out = tmp_path / "plant", tmp_path / "master"
    codes: list[int] = []
    drives = threading.Thread(
        target=lambda: codes.append(
            main(
                [
                    "drives",
                    "--channel",
                    channel,
                    "--scenario",
                    "water_tank",
                    "--exit-on-stop",
                    "--duration",
                    "120",
                    "--out",
                    str(plant_out),
                    "--recording-id",
                    "shared-1",
                ]
            )
        ),
        daemon=True,
    )
    drives.start()
    seen = ""
    deadline = time.monotonic() + 60
    while "ready on" not in seen:  # the plant host builds PyBullet and the liquid rig, then answers
        assert time.monotonic() < deadline and drives.is_alive(), (
            f"bench drives did not come up: {seen}"
        )
        time.sleep(0.1)
        seen += capsys.readouterr().out
    assert (
        main(
            [
                "run",
                "water_tank",
                "--driver",
                "can",
                "--drives",
                "remote",
                "--channel",
                channel,
                "--out",
                str(master_out),
                "--recording-id",
                "shared-1",
            ]
        )
        == 0
    )
    drives.join(60)
    assert codes == [0]
    s = json.loads((master_out / "water_tank" / "latest" / "summary.json").read_text())
    assert s["drives"] == "remote" and s["faults"] == [] and s["cycles"] == 1250
    assert s["final_carried_frame_error_m"] < 1e-4  # FK of the positions the drives reported
    # formula 38 from the levels that came off the bus: the slosh the plant made, twice its slope
    # (0.24 rad)
    assert 0.2 < s["slosh_from_bus_rad"]["formula38_peak"] < 0.3
    assert s["dry_run"]["incomplete_cycles"] == 0
    # two senders stamp their own frames (drives' thread, master): arrival order may differ by less
    # than a cycle
    assert s["dry_run"]["timestamps"]["max_backward_s"] < 0.004
    plant_rrd = list((plant_out / "water_tank").glob("plant-*/*-plant.rrd"))
    master_rrd = list((master_out / "water_tank" / "latest").glob("*-master.rrd"))
    assert len(plant_rrd) == 1 and len(master_rrd) == 1
    ids = {e.recording_id for p in (plant_rrd[0], master_rrd[0]) for e in RrdReader(p).recordings()}
    assert ids == {"shared-1"}
    data = np.loadtxt(
        master_out / "water_tank" / "latest" / "joint_trajectory.csv", delimiter=",", skiprows=1
    )
    assert np.all(
        np.abs(data[:, 19:21] - 0.1) < 0.02
    )  # both levels near the 0.1 m fill, as decoded


def test_the_pouring_mechanism_runs_against_its_plant_in_the_drives_role(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The 4-UPU's plant behind the bus (`bench drives --scenario pouring`: four drives, no level
    sensor, the ladle's liquid in the plant's own recording); the master ends where the plan
    ends, by FK of the bus."""
    channel = f"virtual:remote-upu-{time.monotonic_ns()}"
    short = [
        "--set",
        "bench.physics_rate=500",
        "--set",
        "scenario.duration=3.0",
    ]  # both sides; it ends at 2.5 s
    plant_out, master_out = tmp_path / "plant", tmp_path / "master"
    codes: list[int] = []
    drives = threading.Thread(
        target=lambda: codes.append(
            main(
                [
                    "drives",
                    "--channel",
                    channel,
                    "--scenario",
                    "pouring",
                    "--exit-on-stop",
                    "--duration",
                    "120",
                    "--out",
                    str(plant_out),
                    "--recording-id",
                    "shared-upu",
                    *short,
                ]
            )
        ),
        daemon=True,
    )
    drives.start()
    seen = ""
    deadline = time.monotonic() + 90
    while "ready on" not in seen:
        assert time.monotonic() < deadline and drives.is_alive(), (
            f"bench drives did not come up: {seen}"
        )
        time.sleep(0.1)
        seen += capsys.readouterr().out
    assert "nodes [1, 2, 3, 4] ready" in seen and "sensor" not in seen
    assert (
        main(
            [
                "run",
                "pouring",
                "--driver",
                "can",
                "--drives",
                "remote",
                "--channel",
                channel,
                "--out",
                str(master_out),
                "--recording-id",
                "shared-upu",
                "--no-plots",
                *short,
            ]
        )
        == 0
    )
    drives.join(60)
    assert codes == [0]
    s = json.loads((master_out / "pouring" / "latest" / "summary.json").read_text())
    assert s["drives"] == "remote" and s["faults"] == [] and s["cycles"] == 750
    assert s["final_carried_frame_error_m"] < 2e-4 and s["slosh_from_bus_rad"] is None
    assert len(s["dry_run"]["axes"]) == 4 and s["dry_run"]["incomplete_cycles"] == 0
    assert len(list((plant_out / "pouring").glob("plant-*/*-plant.rrd"))) == 1
