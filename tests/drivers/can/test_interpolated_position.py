"""Interpolated position mode (CiA 402 mode 7) beside CSP: the simulated drive follows the data
record 0x60C1:1 only while the controlword's enable-ip bit 4 is set (statusword bit 12 says so)
and holds otherwise; a drive file offering IP alone runs end to end in it, its bus log, DBC,
replay and review following; a drive without the mode asked is refused by name."""

from __future__ import annotations

import json
from pathlib import Path

import cantools
import numpy as np
import pytest

from bench.cli import main
from drivers.base import DriverError
from drivers.can import cia402 as c
from drivers.can.files.bus_log import read_log
from drivers.can.pdo.layout import BusLayout
from tests.drivers.can.conftest import servo_pair
from tests.drivers.can.test_eds_input import SHIPPED, with_key

pytestmark = pytest.mark.filterwarnings("ignore::UserWarning")


def ip_only_eds(tmp_path: Path) -> Path:
    """A drive shaped like public IP-only files: 0x6502 = 0x60 (homing and interpolated
    position), 0x607A and 0x6061 not PDO-mappable."""
    text = with_key(SHIPPED, "6502", "DefaultValue", "0x00000060")
    text = with_key(text, "607A", "PDOMapping", "0")
    text = with_key(text, "6061", "PDOMapping", "0")
    p = tmp_path / "ip_only.eds"
    p.write_text(text)
    return p


pair = servo_pair


def test_without_the_enable_ip_bit_the_drive_holds_and_clears_bit_12() -> None:
    driver, rack = pair(position_mode="ip")
    try:
        q = driver.enable().position
        drive = rack.drives[0]
        for k in range(1, 11):
            driver.write(q + 1e-4 * k)
            driver.sync()
        moved = driver._fb.position.copy()
        assert moved[0] == pytest.approx(q[0] + 1e-3, abs=2e-5)
        assert drive.statusword() & c.SW_FOLLOWS_COMMAND
        # the master's wire word without bit 4: the drive holds where it is
        driver.mode = c.PositionMode("ip", 7, c.SUPPORTED_IP_BIT, (0x60C1, 1), 0, "ip, bit 4 off")
        for k in range(11, 21):
            driver.write(q + 1e-4 * k)
            fb = driver.sync()
        assert not drive.statusword() & c.SW_FOLLOWS_COMMAND
        assert c.decode_statusword(drive.statusword()) is c.DriveState.OPERATION_ENABLED
        np.testing.assert_allclose(fb.position, moved, atol=2e-5)  # held, not at q + 2e-3
    finally:
        driver.close()


def test_a_drive_without_the_mode_asked_is_refused_at_bring_up_by_name(tmp_path: Path) -> None:
    with pytest.raises(DriverError, match=r"lacks cyclic synchronous position \(bit 7\), asked by"):
        pair(eds=ip_only_eds(tmp_path), position_mode="csp")
    argv = ["run", "water_tank", "--driver", "can", "--eds", str(ip_only_eds(tmp_path))]
    assert main([*argv, "--position-mode", "csp", "--out", str(tmp_path / "runs")]) == 2
    assert not (tmp_path / "runs").exists()


def test_the_survey_names_a_drive_without_the_mode(tmp_path: Path, capsys) -> None:
    eds = ip_only_eds(tmp_path)
    argv = ["drives", "--survey", "--channel", "virtual", "--scenario", "water_tank"]
    assert main([*argv, "--eds", str(eds), "--position-mode", "csp"]) == 1
    out = capsys.readouterr().out
    assert out.count("position_mode: 0x6502 supported drive modes = 0x00000060 lacks cyclic") == 6
    main([*argv, "--eds", str(eds)])
    out = capsys.readouterr().out
    assert out.count(" | ip | ") == 6 and "position_mode" not in out


def test_an_ip_only_drive_runs_end_to_end_and_matches_csp(tmp_path: Path, capsys) -> None:
    """water_tank at 4 ms over virtual: the IP-only file streams in IP (auto), its log decodes
    with its DBC, replays, and the run's tracking and slosh peaks match the reference drive's
    CSP run (the twin moves alike in both modes: linear over each period)."""
    out = tmp_path / "runs"
    base = ["run", "water_tank", "--driver", "can", "--channel", "virtual", "--no-plots"]
    assert main([*base, "--eds", str(ip_only_eds(tmp_path)), "--quiet", "--out", str(out)]) == 0
    ip_run = next(out.glob("water_tank/*/"))
    assert main([*base, "--position-mode", "csp", "--quiet", "--out", str(tmp_path / "csp")]) == 0
    csp_run = next((tmp_path / "csp").glob("water_tank/*/"))
    ip, csp = (json.loads((r / "summary.json").read_text()) for r in (ip_run, csp_run))
    assert ip["dry_run"]["position_mode"]["mode"] == "ip"
    assert ip["dry_run"]["position_mode"]["cycles_without_follow_bits"] == 0
    assert csp["dry_run"]["position_mode"]["mode"] == "csp"
    assert ip["peak_container_error_m"] == pytest.approx(csp["peak_container_error_m"], rel=0.01)
    for estimate in ("formula38", "two_point", "true"):
        assert ip["slosh_rad"][estimate]["peak"] == pytest.approx(
            csp["slosh_rad"][estimate]["peak"], rel=0.01
        )
    assert BusLayout.load(ip_run / "bus.layout.json").mode == "ip"
    db = cantools.database.load_file(ip_run / "bus.dbc")
    frames = [f for f in read_log(ip_run / "bus.log") if f.arbitration_id == 0x201]
    words = [db.decode_message(0x201, bytes(f.data)) for f in frames]
    streaming = [w for w in words if w["Controlword_1"] == 0x1F]
    assert len(streaming) > 1000  # enable operation with the enable-ip bit, every cycle
    cpu = BusLayout.load(ip_run / "bus.layout.json").axes[0].counts_per_unit
    # the first IP point is the CSP run's first target (the same plan), within one count
    assert abs(streaming[0]["InterpolationData_1"] - csp_first(csp_run)) < 1.5 / cpu
    from drivers.can.files.dbc_import import layout_from_dbc

    assert layout_from_dbc(ip_run / "bus.dbc") == BusLayout.load(ip_run / "bus.layout.json")
    assert main(["replay", str(ip_run)]) == 0
    assert main(["replay", str(ip_run / "bus.log"), "--dbc", str(ip_run / "bus.dbc")]) == 0
    capsys.readouterr()
    assert (
        main(["review", str(ip_run), "--scenario", "water_tank", "--out", str(tmp_path / "r")]) == 0
    )


def csp_first(run: Path) -> float:
    db = cantools.database.load_file(run / "bus.dbc")
    for f in read_log(run / "bus.log"):
        if f.arbitration_id == 0x201:
            w = db.decode_message(0x201, bytes(f.data))
            if w["Controlword_1"] == 0x0F:
                return w["TargetPosition_1"]
    raise AssertionError("no enable-operation RPDO")
