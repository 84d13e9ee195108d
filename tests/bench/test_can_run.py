"""Each robot's scenario through the CAN bus (CiA 402 drives behind python-can's virtual bus) and
through the simulator driver gives the same motion and slosh figures: the proof that the bus path is
faithful, for the arm
(water_tank) and for the 4-UPU pouring mechanism (pouring), through the one run pipeline."""

from __future__ import annotations

import json
from pathlib import Path

import cantools
import numpy as np
import pytest

from bench.cli import main
from drivers.can.files.bus_log import read_log


@pytest.fixture(scope="module")
def water_runs(run_of):
    can = run_of("water_tank", "can").result
    return run_of("water_tank", "sim").result.record, can.record, can


@pytest.fixture(scope="module")
def pouring_runs(run_of):
    can = run_of("pouring", "can").result
    return run_of("pouring", "sim").result.record, can.record, can


def test_can_and_sim_runs_give_the_same_slosh(water_runs) -> None:
    sim, can, _ = water_runs
    assert can.levels_over_bus and not sim.levels_over_bus and not can.log.faults
    ps, pc = (
        sim.slosh.peaks(sim.plan.trajectory.arrival),
        can.slosh.peaks(can.plan.trajectory.arrival),
    )
    for name in ("model", "formula38", "two_point", "true"):
        for what in ("peak", "residual"):
            assert pc[name][what] == pytest.approx(ps[name][what], rel=0.01), (name, what)
    # the master's own estimate, from the levels it decoded off the bus, agrees with the sensor-side
    # one
    moving = can.log.t <= can.plan.trajectory.arrival
    assert np.max(np.abs(can.bus_formula38[moving])) == pytest.approx(
        ps["formula38"]["peak"], rel=0.01
    )
    # and the container ends in the same place (drive units: one count is far below this)
    assert np.linalg.norm(can.container_actual[-1, :3, 3] - sim.container_actual[-1, :3, 3]) < 1e-4


def test_the_pouring_run_over_can_tracks_and_sloshes_as_over_the_simulator(pouring_runs) -> None:
    """Tolerances: slosh peaks and residuals within 1 %; platform tracking within 0.02 mm of the
    simulator's (the drives' 1-count rounding is 1e-8 m, the rest is PyBullet's loop-closure
    solver on a 3-cycle-shifted clock); the final pose within 0.05 mm / 1e-4 rad."""
    sim, can, whole = pouring_runs
    assert whole.diagnostics.bus_log is not None and not can.log.faults  # it ran over the bus
    assert (
        len(whole.diagnostics.transitions) >= 4 * 3
    )  # every drive walked the CiA 402 state machine
    ps, pc = (
        sim.slosh.peaks(sim.plan.trajectory.arrival),
        can.slosh.peaks(can.plan.trajectory.arrival),
    )
    for name in ("model", "ladle_mode", "true"):
        for what in ("peak", "residual"):
            if name != "true" and what == "peak":
                # below: a pendulum still rising at arrival peaks "while moving" on the last sample
                continue
            assert pc[name][what] == pytest.approx(ps[name][what], rel=0.01, abs=1e-5), (name, what)
    # the pendulum series are functions of the plan alone, sampled on each run's sensor clock (4 ms
    # apart): their peak over the whole record is a true maximum, the same on both within the
    # sampling's 0.3 %
    for name in ("model", "ladle_mode"):
        s_pk, c_pk = (float(np.max(np.abs(r.slosh.series()[name]))) for r in (sim, can))
        assert c_pk == pytest.approx(s_pk, rel=0.01), name
    # the slope at the centre carries the higher modes, which the loop-closure solver's step-to-step
    # jitter excites differently on the two clocks: the same order, not the same value
    assert pc["centre"]["peak"] == pytest.approx(ps["centre"]["peak"], rel=0.2)
    assert abs(can.position_error.max() - sim.position_error.max()) < 2e-5
    assert can.position_error.max() < 2e-4 and can.tilt_error.max() < 1e-3
    assert np.linalg.norm(can.pose_actual[-1, :3] - sim.pose_actual[-1, :3]) < 5e-5
    assert abs(can.pose_actual[-1, 3] - sim.pose_actual[-1, 3]) < 1e-4


@pytest.mark.parametrize(("scenario", "nodes"), [("water_tank", 6), ("pouring", 4)])
def test_can_run_folder_has_the_bus_log_its_dbc_and_a_clean_dry_run(
    run_of, scenario: str, nodes: int
) -> None:
    run = run_of(
        scenario, "can"
    ).folder  # `bench run SCENARIO --driver can --channel virtual`, exit 0
    s = json.loads((run / "summary.json").read_text())
    assert s["driver"] == "can" and s["bus_log"] == "bus.log" and s["drives"] == "local"
    dry = s["dry_run"]
    assert dry["timestamps"]["monotone"] and dry["incomplete_cycles"] == 0
    assert len(dry["axes"]) == nodes and sorted(a["node"] for a in dry["axes"].values()) == list(
        range(1, nodes + 1)
    )
    assert all(a["speed_ok"] for a in dry["axes"].values())
    db = cantools.database.load_file(str(run / "bus.dbc"))
    pdo_ids = {f.frame_id for f in db.messages if 0x180 <= f.frame_id < 0x580}
    frames = [
        m for m in read_log(run / "bus.log") if 0x180 <= m.arbitration_id < 0x580
    ]  # TPDOs, RPDOs
    assert frames and {m.arbitration_id for m in frames} <= pdo_ids, (
        "every PDO on the bus is in the DBC"
    )
    for m in frames:  # cantools decodes every PDO frame of the log with the exported DBC
        assert db.decode_message(m.arbitration_id, bytes(m.data))
    assert main(["replay", str(run / "bus.log")]) == 0


def test_a_dropped_frame_quick_stops_all_four_drives_of_the_pouring_mechanism(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code = main(
        [
            "run",
            "pouring",
            "--driver",
            "can",
            "--channel",
            "virtual",
            "--inject",
            "drop:0.1",
            "--out",
            str(tmp_path),
        ]
    )
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 1
    assert len(err) == 1 and "injected drop:0.1" in err[0] and "drives quick-stopped" in err[0]
    s = json.loads((tmp_path / "pouring" / "latest" / "summary.json").read_text())
    after = s["fault"]["after_detection"]["rpdo_controlwords_by_node"]
    assert sorted(after) == ["1", "2", "3", "4"]
    assert all("0x0002" in cws for cws in after.values()), after  # quick stop to every drive
    assert s["fault_codes"] and s["fault_codes"][0] == "tpdo_lost"


def test_a_channel_that_may_reach_motors_is_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert (
        main(["run", "water_tank", "--driver", "can", "--channel", "can0", "--out", str(tmp_path)])
        == 2
    )
    err = capsys.readouterr().err
    assert "--channel can0: not a vcan* or virtual channel" in err and "--hardware" in err
    assert not [p for p in tmp_path.iterdir() if not p.name.startswith(".")] and not list(
        tmp_path.glob("*/*")
    )
