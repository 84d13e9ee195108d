"""The drive survey before enable (drivers.can.master.survey): what each node says it is and how
it is set, against the robot's axes and the expected dictionary; read only; `bench drives
--survey` and `bench run --hardware`."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np
import pytest

import scenarios
from bench.cli import main
from bench.rigs.base import rig_for
from drivers.can.bus.channel import open_bus
from drivers.can.devices.rack import run_drive_rack
from drivers.can.files.eds import SHIPPED_EDS
from drivers.can.master.survey import survey_channel
from drivers.can.setup import open_local_pair
from drivers.sim.servo_plant import ServoPlant
from tests.drivers.can.conftest import Capture, fresh_channel

pytestmark = pytest.mark.filterwarnings("ignore::UserWarning")
AXES = rig_for(scenarios.load("water_tank")).robot.axes


def mismatched_eds(tmp_path: Path) -> Path:
    """The shipped EDS with half the encoder increments per revolution and a quick stop that
    coasts (0)."""
    text = SHIPPED_EDS.read_text()

    def set_default(section: str, value: str) -> None:
        nonlocal text
        pattern = re.compile(rf"(\[{section}\][^\[]*?DefaultValue=)[^\r\n]*", re.S)
        assert pattern.search(text), section
        text = pattern.sub(lambda m: m.group(1) + value, text, count=1)

    set_default("608Fsub1", "0x00080000")
    set_default("605A", "0")
    path = tmp_path / "mismatched.eds"
    path.write_text(text)
    return path


def _rack(channel: str, eds: Path | None):
    bus = open_bus(channel)
    rack = run_drive_rack(bus, list(range(1, 7)), ServoPlant(6, 1e-3), None, eds=eds)
    return rack, bus


def test_drives_from_the_shipped_eds_are_named_for_their_open_limits() -> None:
    """Factory defaults: limits at +-2^31 counts, 0x607F and 0x6065 at 0xFFFFFFFF: the drive on
    its own would follow any target at any speed; every node says so, and nothing is written (the
    frames are SDO uploads)."""
    channel = fresh_channel()
    rack, bus = _rack(channel, None)
    cap = Capture(channel)
    try:
        survey = survey_channel(channel, list(range(1, 7)), AXES)
    finally:
        frames = cap.drain()
        cap.close()
        rack.close()
        bus.shutdown()
    kinds = {(m.node, m.kind) for m in survey.mismatches}
    assert kinds == {
        (n, k) for n in range(1, 7) for k in ("software_limits", "max_velocity", "following_window")
    }
    requests = [f for f in frames if 0x601 <= f.arbitration_id <= 0x67F]
    assert requests and all(f.data[0] >> 5 == 2 for f in requests), (
        "a survey sends SDO upload requests only"
    )
    assert not [f for f in frames if f.arbitration_id == 0x000], "no NMT command"
    n1 = survey.nodes[0].read
    assert n1["device_type"] & 0xFFFF == 402 and n1["supported_modes"] & 0x80
    assert n1["counts_per_unit"] == pytest.approx(2**20 / (2 * math.pi), rel=1e-12)


def test_a_deliberately_mismatched_eds_is_named_by_kind_node_and_values(tmp_path: Path) -> None:
    channel = fresh_channel()
    rack, bus = _rack(channel, mismatched_eds(tmp_path))
    try:
        survey = survey_channel(channel, list(range(1, 7)), AXES)  # expected: the shipped EDS
    finally:
        rack.close()
        bus.shutdown()
    by_kind = {
        k: [m for m in survey.mismatches if m.kind == k] for k in ("encoder_scale", "quick_stop")
    }
    assert [m.node for m in by_kind["encoder_scale"]] == list(range(1, 7))
    assert by_kind["encoder_scale"][0].text == (
        f"{2**19 / (2 * math.pi):.9g} counts/rad read, {2**20 / (2 * math.pi):.9g} expected"
    )
    assert [m.text for m in by_kind["quick_stop"]] == ["0x605A = 0"] * 6


def test_drives_the_bench_configured_match_their_robot() -> None:
    """The bench's own bring-up writes the robot's limits (0x607D, 0x607F, 0x6065) and a ramp
    quick stop: a survey of those drives finds nothing to name (the survey and the bring-up agree
    on what 'matches' means)."""
    channel = fresh_channel()
    q0 = np.zeros(6)
    plant = ServoPlant(6, 1e-3, initial=q0)
    driver = open_local_pair(plant, AXES, 0.004, channel=channel)
    try:
        survey = survey_channel(channel, list(range(1, 7)), AXES)
    finally:
        driver.close()
    assert survey.mismatches == [], survey.mismatches


def test_bench_drives_survey_prints_the_table_writes_json_and_exits_1_on_a_mismatch(
    tmp_path: Path, capsys
) -> None:
    channel = fresh_channel()
    rack, bus = _rack(channel, mismatched_eds(tmp_path))
    out = tmp_path / "survey.json"
    try:
        code = main(
            [
                "drives",
                "--survey",
                "--channel",
                channel,
                "--nodes",
                "1-6",
                "--scenario",
                "water_tank",
                "--json",
                str(out),
            ]
        )
    finally:
        rack.close()
        bus.shutdown()
    text = capsys.readouterr().out
    assert code == 1
    assert re.search(rf"\| 1 \| {AXES[0].name} \| 0x0/0x402/0x10000 \| csp \| 83443", text), text
    assert "encoder_scale" in text and "quick_stop" in text
    doc = json.loads(out.read_text())
    assert len(doc["nodes"]) == 6 and "encoder_scale" in doc["kinds"]
    assert main(["drives", "--survey", "--channel", channel]) == 2  # no --scenario
    assert "needs --scenario" in capsys.readouterr().err


def test_bench_run_on_hardware_refuses_unsurveyed_mismatches_and_runs_once_accepted(
    tmp_path: Path, capsys
) -> None:
    base = [
        "run",
        "water_tank",
        "--driver",
        "can",
        "--channel",
        "virtual",
        "--hardware",
        "--out",
        str(tmp_path),
    ]
    assert main(base) == 2
    err = capsys.readouterr().err
    assert "drive survey: 18 mismatch(es), not enabling" in err and "--accept-survey" in err
    assert len(err.strip().splitlines()) == 1 and not (tmp_path / "water_tank").exists()
    assert main([*base, "--accept-survey", "nonsense"]) == 2
    assert "unknown kind" in capsys.readouterr().err
    code = main(
        [*base, "--quiet", "--accept-survey", "software_limits,max_velocity,following_window"]
    )
    # the accepted mismatches are the shipped drives' factory defaults, not faults: the run passes
    # every gate
    assert code == 0, capsys.readouterr().err
    s = json.loads((tmp_path / "water_tank" / "latest" / "summary.json").read_text())
    assert s["options"]["hold_s"] == 1.0 and s["faults"] == [] and s["verdict"]["passed"] is True
    assert {m["kind"] for n in s["survey"]["nodes"] for m in n["mismatches"]} == {
        "software_limits",
        "max_velocity",
        "following_window",
    }
    assert (
        main(["run", "water_tank", "--accept-survey", "all", "--out", str(tmp_path)]) == 2
    )  # sim driver


@pytest.mark.vcan
def test_survey_over_vcan0_of_drives_in_another_process(tmp_path: Path) -> None:
    """Real SocketCAN: `bench drives` in a second process (the shipped EDS), surveyed from this
    one by `bench drives --survey`: the factory-default kinds on both nodes, exit 1, and the
    drives still running."""
    from tests.bench_process import BenchProcess

    drives = BenchProcess(
        ["drives", "--channel", "vcan0", "--nodes", "1-6", "--sensor-id", "0", "--duration", "120"],
        tmp_path / "drives.out",
    )
    try:
        seen = drives.wait_for("ready", 150)
        assert "ready" in seen, seen[-500:]
        out = tmp_path / "survey.json"
        code = main(
            [
                "drives",
                "--survey",
                "--channel",
                "vcan0",
                "--nodes",
                "1-6",
                "--scenario",
                "water_tank",
                "--json",
                str(out),
            ]
        )
        assert code == 1
        doc = json.loads(out.read_text())
        kinds = {(n["node"], m["kind"]) for n in doc["nodes"] for m in n["mismatches"]}
        assert kinds == {
            (n, k)
            for n in range(1, 7)
            for k in ("software_limits", "max_velocity", "following_window")
        }
        assert drives.poll() is None, "a survey stops nothing"
    finally:
        drives.terminate()
