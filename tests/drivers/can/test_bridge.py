"""The bus across processes on a host without CAN in its kernel: `bench drives --channel
ws://127.0.0.1:0` serves the simulated robot over python-can-remote's WebSocket bridge, and a master
in another process (`bench run --drives remote`, or plain canopen) drives it. The bridge listens
on loopback only and leaves no listener behind; `virtual` across processes is named at once."""

from __future__ import annotations

import json
import re
import subprocess
import sys
import time
from pathlib import Path

import can
import numpy as np
import pytest

from bench.cli import main
from drivers.can.bus.bridge import Bridge, BridgeError, far_end, parse_bridge
from drivers.can.files.bus_log import read_log
from drivers.can.files.dbc_import import layout_from_dbc
from drivers.can.files.eds import SHIPPED_EDS
from drivers.can.files.log_decode import decode_cycles
from drivers.can.pdo.layout import BusLayout
from drivers.can.tools.replay import replay_log

pytestmark = pytest.mark.filterwarnings("ignore::UserWarning")


def listeners(port: int) -> list[str]:
    """The local addresses of TCP sockets listening on `port` (hex, from /proc/net/tcp*)."""
    out = []
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        for line in Path(table).read_text().splitlines()[1:]:
            local, state = line.split()[1], line.split()[3]
            if state == "0A" and int(local.rsplit(":", 1)[1], 16) == port:
                out.append(local.rsplit(":", 1)[0])
    return out


def serve(tmp_path: Path, *extra: str) -> tuple[subprocess.Popen, str]:
    """`bench drives --channel ws://127.0.0.1:0` in its own process; its bridge's URL."""
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "bench",
            "drives",
            "--channel",
            "ws://127.0.0.1:0",
            *extra,
            "--exit-on-stop",
            "--duration",
            "120",
            "--out",
            str(tmp_path / "plant"),
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        line = proc.stdout.readline()
        m = re.search(r"ready on (ws://127\.0\.0\.1:\d+/)", line)
        if m:
            return proc, m[1]
        if proc.poll() is not None:
            break
    proc.kill()
    _, err = proc.communicate(timeout=10)
    raise AssertionError(f"bench drives did not serve: {err}")


BUS_UPU = str(Path(__file__).parents[3] / "scenarios" / "bus" / "upu.yml")


@pytest.mark.parametrize(
    "scenario, bus", [("water_tank", ()), ("pouring", ("--bus", BUS_UPU))]
)  # pouring: both ends from its bus.yml, TPDO 2 on numbered COB-IDs across the bridge
def test_a_run_in_another_process_drives_the_served_robot(
    scenario: str, bus: tuple, tmp_path: Path, capsys
) -> None:
    """water_tank: a third process (`bench review --live`) listens on the bridge meanwhile."""
    proc, url = serve(tmp_path, "--scenario", scenario, *bus)
    port = int(url.rsplit(":", 1)[1].strip("/"))
    review = live_review(url, tmp_path / "live") if not bus else None
    try:
        assert listeners(port) == ["0100007F"]  # 127.0.0.1, nothing else
        out = tmp_path / "runs"
        argv = ["run", scenario, "--driver", "can", "--drives", "remote", "--channel", url]
        code = main([*argv, *bus, "--no-plots", "--quiet", "--out", str(out)])
        err = capsys.readouterr().err
        assert code == 0 and "Traceback" not in err, err
        assert proc.wait(60) == 0
        if review is not None:
            r_out, r_err = review.communicate(timeout=60)
            assert review.returncode == 0 and "Traceback" not in r_err, r_err
            assert "(ended by nmt stop)" in r_out
    finally:
        stop(proc)
        if review is not None:
            review.kill()
    assert listeners(port) == []  # no listener left after exit
    run = next(out.glob(f"{scenario}/*/"))
    s = json.loads((run / "summary.json").read_text())
    assert s["drives"] == "remote" and not s["faults"]
    frames = list(read_log(run / "bus.log"))
    assert sum(f.arbitration_id == 0x80 for f in frames) > 1000  # every SYNC crossed the bridge
    assert s["dry_run"]["incomplete_cycles"] == 0  # every cycle's PDOs crossed, both ways
    assert replay_log(run / "bus.log").cycles > 1000
    assert_stream_crossed_whole(run)
    if review is not None:
        assert_live_review_matches_the_plan(tmp_path / "live")
    if bus:  # upu.yml: TPDO 2 on 0x3A0 + node, in the log, the layout and the DBC
        layout = BusLayout.load(run / "bus.layout.json")
        assert set(layout.cob_ids) == {("tx", 2, k, 0x3A0 + k) for k in range(1, 5)}
        ids = {f.arbitration_id for f in frames}
        assert {0x3A1, 0x3A2, 0x3A3, 0x3A4} <= ids and not ids & {0x281, 0x282, 0x283, 0x284}
        assert layout_from_dbc(run / "bus.dbc") == layout
        assert main(["replay", str(run), "--dbc", str(run / "bus.dbc")]) == 0


def assert_stream_crossed_whole(run: Path) -> None:
    """Every setpoint the master commanded (joint_trajectory.csv) is in the bus log as it crossed
    the bridge, in order, within one count of the drives' scaling: nothing lost, reordered or
    changed on the way."""
    layout = BusLayout.load(run / "bus.layout.json")
    cpu = np.array([a.counts_per_unit for a in layout.axes])
    sent = np.array([cy.target for cy in decode_cycles(read_log(run / "bus.log"), layout)]) * cpu
    n = len(layout.axes)
    cmd = np.loadtxt(run / "joint_trajectory.csv", delimiter=",", skiprows=1)[:, 1 : 1 + n] * cpu
    sent = np.nan_to_num(sent, nan=np.inf)  # cycles before the first RPDO match nothing
    worst = min(  # the stream's place in the log: where it matches best
        np.max(np.abs(sent[k : k + len(cmd)] - cmd)) for k in range(len(sent) - len(cmd) + 1)
    )
    assert worst <= 1.0


def stop(proc: subprocess.Popen) -> None:
    """End `bench drives` (if still running) and close its pipes."""
    proc.kill()
    proc.communicate(timeout=10)


def test_a_foreign_canopen_master_reads_the_served_drives(tmp_path: Path) -> None:
    """Plain canopen, no bench code, on the bridge: the drives answer SDO as on a real bus."""
    proc, url = serve(tmp_path, "--nodes", "1-2")
    try:
        code = (
            "import can, canopen\n"
            f"bus = can.Bus({url!r}, interface='remote')\n"
            "net = canopen.Network(bus); net.connect()\n"
            f"node = canopen.RemoteNode(2, {str(SHIPPED_EDS)!r}); net.add_node(node)\n"
            "print(hex(node.sdo[0x1000].raw), hex(node.sdo[0x6502].raw))\n"
            "net.send_message(0, [0x02, 0])\n"  # NMT stop: bench drives exits
            "net.disconnect()\n"
        )
        done = subprocess.run(
            [sys.executable, "-c", code], capture_output=True, text=True, timeout=60, check=False
        )
        assert done.stdout.split() == ["0x20192", "0xc0"], done.stderr
    finally:
        stop(proc)


def test_the_foreign_master_example_streams_and_faults_the_served_drives(tmp_path: Path) -> None:
    """docs/examples/foreign_master.py as the docs run it: six drives enabled, axis 1 follows a
    CSP ramp within 1 %, a target beyond its software limit faults it (EMCY 0x8612), NMT stop
    ends `bench drives`, whose plant recording is written."""
    proc, url = serve(tmp_path, "--scenario", "water_tank")
    try:
        example = Path(__file__).parents[3] / "docs" / "examples" / "foreign_master.py"
        done = subprocess.run(
            [sys.executable, str(example), url], capture_output=True, text=True, timeout=120
        )
        assert done.returncode == 0 and "Traceback" not in done.stderr, done.stdout + done.stderr
        lines = done.stdout.splitlines()
        assert lines[0] == "operation enabled on [1, 2, 3, 4, 5, 6]"
        assert lines[2] == "beyond the limit: state FAULT, EMCY ['0x8612']"
        assert proc.wait(60) == 0
    finally:
        stop(proc)
    assert list((tmp_path / "plant" / "water_tank").glob("plant-*/*-plant.rrd"))
    (summary,) = (tmp_path / "plant" / "water_tank").glob("plant-*/plant-summary.json")
    truth = json.loads(summary.read_text())
    # the ramp moved the container (the shoulder turned 0.11 rad at 0.45 rad/s), the liquid
    # followed: its surface tilted, and it held in the model's range
    assert truth["peak_container_acceleration_m_s2"] > 0.1 and truth["peak_phi_true_rad"] > 1e-4
    assert truth["liquid_model_invalid"] is None and truth["min_spill_margin_m"] > 0


def test_bridge_addresses_are_checked_and_a_silent_one_is_named_at_once() -> None:
    with pytest.raises(BridgeError, match="a port in 1..65535"):
        parse_bridge("ws://127.0.0.1")
    with pytest.raises(BridgeError, match="no path or query"):
        parse_bridge("ws://127.0.0.1:5/x")
    bridge = Bridge("ws://127.0.0.1:0")
    port = bridge.address.port
    try:
        assert bridge.address.loopback and listeners(port) == ["0100007F"]
        assert far_end(bridge.url).startswith("Virtual bus channel bridge-")
    finally:
        bridge.close()
    assert listeners(port) == []
    t = time.monotonic()
    with pytest.raises(BridgeError, match="no bridge answers there"):
        far_end(f"ws://127.0.0.1:{port}/")
    assert time.monotonic() - t < 1.0


def test_virtual_across_processes_is_refused_at_once_with_the_way(tmp_path, capsys) -> None:
    argv = ["run", "water_tank", "--driver", "can", "--drives", "remote", "--channel", "virtual"]
    t = time.monotonic()
    assert main([*argv, "--out", str(tmp_path / "runs")]) == 2
    assert time.monotonic() - t < 1.0
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "ws://127.0.0.1:PORT" in err and "one process" in err
    url = "ws://127.0.0.1:1/"
    t = time.monotonic()
    assert main([*argv[:-1], url, "--out", str(tmp_path / "runs")]) == 2
    assert time.monotonic() - t < 1.0 and "no bridge answers there" in capsys.readouterr().err


def test_the_bridge_carries_frames_both_ways() -> None:
    bridge = Bridge("ws://127.0.0.1:0")
    local = can.Bus(bridge.local_channel.partition(":")[2], interface="virtual")
    remote = can.Bus(bridge.url, interface="remote")
    try:
        remote.send(can.Message(arbitration_id=0x123, data=b"\x01\x02", is_extended_id=False))
        got = local.recv(2.0)
        assert got is not None and got.arbitration_id == 0x123 and bytes(got.data) == b"\x01\x02"
        local.send(can.Message(arbitration_id=0x456, data=b"\x03", is_extended_id=False))
        back = remote.recv(2.0)
        assert back is not None and back.arbitration_id == 0x456 and bytes(back.data) == b"\x03"
    finally:
        remote.shutdown()
        local.shutdown()
        bridge.close()


def live_review(url: str, out: Path) -> subprocess.Popen:
    """`bench review --live URL` in its own process, on the bridge before the run's first
    frame."""
    review = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "bench",
            "review",
            "--live",
            url,
            "--eds",
            str(SHIPPED_EDS),
            "--nodes",
            *map(str, range(1, 7)),
            "--scenario",
            "water_tank",
            "--out",
            str(out),
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    line = review.stdout.readline()  # "listening on ...": it is on the bridge
    assert "listening on" in line, (line, review.poll())
    return review


def assert_live_review_matches_the_plan(out: Path) -> None:
    """The live capture stopped at the master's NMT stop, and its review (on the SYNC clock)
    has the arm where the simulated run puts it, as a review of the master's own log does."""
    (folder,) = [p for p in out.glob("review_water_tank/*/") if p.name != "latest"]
    s = json.loads((folder / "summary.json").read_text())
    assert s["cycles"] > 1200 and not s["warnings"]
    assert max(a["max_abs"] for a in s["beside"]["axes"].values()) < 1e-4  # rad
    (log,) = out.glob("bus-live/*/bus.log")
    assert log.with_name("bus.wall.log").is_file()
