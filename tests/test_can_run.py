"""The same water_tank run through the CAN bus (CiA 402 drives behind python-can's virtual bus) and through the
simulator driver gives the same slosh figures: the proof that the bus path is faithful."""

from __future__ import annotations

import json
from pathlib import Path

import cantools
import numpy as np
import pytest

import scenarios
from bench.rigs.arm import run_arm_scenario
from bench.cli import main
from drivers.bus_log import read_log


@pytest.fixture(scope="module")
def runs(tmp_path_factory: pytest.TempPathFactory):
    sc = scenarios.load("water_tank")
    log_dir = tmp_path_factory.mktemp("bus")
    return run_arm_scenario(sc), run_arm_scenario(sc, driver="can", channel="virtual", log_dir=log_dir)


def test_can_and_sim_runs_give_the_same_slosh(runs) -> None:
    sim, can = runs
    assert can.driver == "can" and not can.log.faults
    ps, pc = sim.slosh.peaks(sim.plan.trajectory.arrival), can.slosh.peaks(can.plan.trajectory.arrival)
    for name in ("model", "formula38", "two_point", "true"):
        for what in ("peak", "residual"):
            assert pc[name][what] == pytest.approx(ps[name][what], rel=0.01), (name, what)
    # the master's own estimate, from the levels it decoded off the bus, agrees with the sensor-side one
    moving = can.log.t <= can.plan.trajectory.arrival
    assert np.max(np.abs(can.bus_formula38[moving])) == pytest.approx(ps["formula38"]["peak"], rel=0.01)
    # and the container ends in the same place (drive units: one count is far below this)
    assert np.linalg.norm(can.container_actual[-1, :3, 3] - sim.container_actual[-1, :3, 3]) < 1e-4


def test_can_run_folder_has_the_bus_log_its_dbc_and_a_clean_dry_run(tmp_path: Path) -> None:
    assert main(["run", "water_tank", "--driver", "can", "--channel", "virtual", "--out", str(tmp_path)]) == 0
    run = tmp_path / "water_tank"
    s = json.loads((run / "summary.json").read_text())
    assert s["driver"] == "can" and s["bus_log"] == "bus.log"
    dry = s["dry_run"]
    assert dry["timestamps"]["monotone"] and dry["incomplete_cycles"] == 0
    assert all(a["speed_ok"] for a in dry["axes"].values())
    db = cantools.database.load_file(str(run / "bus.dbc"))
    frames = [m for m in read_log(run / "bus.log") if m.arbitration_id in {f.frame_id for f in db.messages}]
    assert frames, "the DBC must describe frames that are in the log"
    decoded = db.decode_message(frames[-1].arbitration_id, bytes(frames[-1].data))
    assert decoded, "cantools decodes a logged frame with the exported DBC"


def test_a_channel_that_may_reach_motors_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["run", "water_tank", "--driver", "can", "--channel", "can0", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "--channel can0: not a vcan* or virtual channel" in err and "--hardware" in err
    assert not any(tmp_path.iterdir())
