"""`bench drives` answers a master and exits on NMT stop; `bench replay` prints the per-axis
difference."""

from __future__ import annotations

import numpy as np
import pytest

from bench.cli import main
from bench.cli.cmd_drives import parse_nodes
from drivers.can.master.driver import CanDriver
from tests.drivers.can.conftest import AXES, CYCLE, drives_command_in_thread, fresh_channel


def test_parse_nodes() -> None:
    assert parse_nodes("1-6") == [1, 2, 3, 4, 5, 6] and parse_nodes("1-3,7") == [1, 2, 3, 7]


@pytest.mark.parametrize("bad", ["0-3", "1,1", "x", "120-130"])
def test_bad_nodes_are_one_line_and_exit_2(bad: str, capsys) -> None:
    assert main(["drives", "--channel", fresh_channel(), "--nodes", bad]) == 2
    assert "--nodes" in capsys.readouterr().err


def test_drives_command_serves_a_master_then_exits_on_nmt_stop(tmp_path, capsys) -> None:
    channel = fresh_channel()
    t, result = drives_command_in_thread(channel, capsys)
    log = tmp_path / "bus.log"
    driver = CanDriver(
        AXES, CYCLE, channel=channel, node_ids=[1, 2], sensor_id=0x20, heartbeat_ms=20, log_path=log
    )
    driver.configure()
    start = driver.enable().position
    for k in range(1, 26):
        driver.write(start + 1e-3 * k * np.array([1.0, 0.5]))
        driver.sync()
    assert driver.read().levels == (0.0, 0.0)
    driver.close()
    t.join(5.0)
    assert not t.is_alive() and result == [0]
    assert f"{driver.sync_count} SYNCs handled" in capsys.readouterr().out
    assert main(["replay", str(log)]) == 0
    out = capsys.readouterr().out
    assert "rot" in out and "lin" in out and "cycles replayed" in out


def test_replay_of_a_missing_log_is_one_line(capsys) -> None:
    assert main(["replay", "no/such.log"]) == 2
    assert capsys.readouterr().err.strip() == "bench replay: no/such.log: no such log"
