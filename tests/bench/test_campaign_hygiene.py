"""`bench campaign`'s manners: every listener of a local cluster on a random port of 127.0.0.1 (no
fixed 8787, no dashboard unless asked), a scheduler that does not answer named within seconds with
nothing written, nothing on stderr from the workers (no PyBullet banner), and `[campaign] keep`
deciding which runs keep their recording (every run keeps its summary.json and its row)."""

from __future__ import annotations

import importlib.util
import json
import os
import re
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request
import warnings
from pathlib import Path

import psutil
import pytest

from bench.campaign import engine
from bench.campaign.engine import local_cluster, run_campaign
from bench.campaign.results import summarise
from bench.campaign.spec import KEEP, CampaignError, load_campaign
from bench.cli import main

ROOT = Path(__file__).resolve().parents[2]
TOML = """
[campaign]
name = "hygiene"
scenario = "water_tank"
{keep}

[axes]
"container.fill_depth" = [{depths}]

[gates]
peak_slosh = "0.11rad"
"""
# water_tank's peak slosh: 0.098 rad at 60 mm of fill (passes 0.11 rad), 0.120 at 90, 0.125 at 150
DEPTHS = '"60mm", "90mm", "120mm", "150mm"'


def _write(tmp_path: Path, depths: str = DEPTHS, keep: str | None = None) -> Path:
    p = tmp_path / "c.toml"
    p.write_text(TOML.format(depths=depths, keep="" if keep is None else f"keep = {keep}"))
    return p


def _listening(pid: int) -> list[tuple[str, int]]:
    """(address, port) of every listening TCP socket of `pid` and its descendants."""
    me = psutil.Process(pid)
    return [
        (c.laddr.ip, c.laddr.port)
        for p in [me, *me.children(recursive=True)]
        for c in p.net_connections(kind="inet")
        if c.status == psutil.CONN_LISTEN
    ]


def _http_status(url: str) -> int:
    opener = urllib.request.build_opener(urllib.request.ProxyHandler({}))  # no proxy for loopback
    try:
        with opener.open(url, timeout=10) as r:
            return r.status
    except urllib.error.HTTPError as exc:
        return exc.code


def test_every_listener_of_a_campaign_is_on_loopback_and_none_on_a_fixed_port(tmp_path) -> None:
    """Sampled while the campaign runs: the scheduler, its HTTP server and the two nannies in this
    process, each worker's own server and HTTP server: 8 sockets, all 127.0.0.1, none on 8787."""
    c = load_campaign(_write(tmp_path, depths='"60mm", "150mm"'))
    seen: list[list[tuple[str, int]]] = []
    res = run_campaign(
        c,
        tmp_path / "out",
        workers=2,
        progress=False,
        on_row=lambda _r: seen.append(_listening(os.getpid())),
    )
    assert len(res.rows) == 2 and len(seen) == 2
    for sockets in seen:
        assert len(sockets) == 8, sockets
        assert {ip for ip, _ in sockets} == {"127.0.0.1"}, sockets
        assert 8787 not in {port for _, port in sockets}, sockets


def test_two_local_clusters_at_once_and_a_dashboard_only_when_asked() -> None:
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        plain, asked = local_cluster(1), local_cluster(1, dashboard=True)
    try:
        assert [str(w.message) for w in caught if "8787" in str(w.message)] == []
        ports = [cl.scheduler_info["services"]["dashboard"] for cl in (plain, asked)]
        assert 8787 not in ports and ports[0] != ports[1]
        base = f"http://127.0.0.1:{ports[0]}"
        assert (_http_status(f"{base}/health"), _http_status(f"{base}/status")) == (200, 404)
        assert asked.dashboard_link == f"http://127.0.0.1:{ports[1]}/status"
        assert _http_status(asked.dashboard_link) == 200
        worker = next(iter(plain.scheduler_info["workers"]))
        with pytest.raises(CampaignError) as exc:
            engine.connect(worker)
        assert str(exc.value) == f"scheduler {worker}: not a Dask scheduler (a Dask Worker answers)"
    finally:
        plain.close()
        asked.close()


def test_dashboard_prints_its_random_loopback_link(tmp_path, capsys) -> None:
    toml = _write(tmp_path, depths='"60mm"')
    argv = ["campaign", str(toml), "--out", str(tmp_path / "out"), "--no-progress", "--dashboard"]
    assert main(argv) == 0
    first = capsys.readouterr().out.splitlines()[0]
    port = int(re.fullmatch(r"dashboard: http://127\.0\.0\.1:(\d+)/status.*", first).group(1))
    note = "" if importlib.util.find_spec("bokeh") else " (bokeh is not installed: no plots there)"
    assert first == f"dashboard: http://127.0.0.1:{port}/status{note}" and port != 8787


def test_a_scheduler_nobody_listens_on_is_named_at_once_and_nothing_is_written(
    tmp_path, capsys
) -> None:
    out = tmp_path / "out"
    argv = [
        "campaign",
        str(_write(tmp_path)),
        "--out",
        str(out),
        "--scheduler",
        "tcp://127.0.0.1:1",
    ]
    t0 = time.monotonic()
    assert main(argv) == 2
    assert time.monotonic() - t0 < 3.0
    assert capsys.readouterr().err == (
        "bench campaign: scheduler tcp://127.0.0.1:1: nothing answers there (Connection refused)\n"
    )
    assert not out.exists()


def test_a_listener_that_is_no_dask_scheduler_is_named_after_the_timeout(
    tmp_path, capsys, monkeypatch
) -> None:
    """A socket that accepts and never answers: Dask's own handshake would wait for it forever."""
    monkeypatch.setattr(engine, "CONNECT_TIMEOUT_S", 1.0)
    out = tmp_path / "out"
    with socket.socket() as mute:
        mute.bind(("127.0.0.1", 0))
        mute.listen()
        address = f"tcp://127.0.0.1:{mute.getsockname()[1]}"
        argv = ["campaign", str(_write(tmp_path)), "--out", str(out), "--scheduler", address]
        t0 = time.monotonic()
        assert main(argv) == 2
        assert time.monotonic() - t0 < 4.0
    assert capsys.readouterr().err == (
        f"bench campaign: scheduler {address}: not a Dask scheduler "
        "(no Dask handshake within 1 s)\n"
    )
    assert not out.exists()


def test_a_campaign_writes_nothing_on_stderr(tmp_path) -> None:
    """No PyBullet banner from the workers, no warning: stderr is for what went wrong."""
    toml = _write(tmp_path, depths='"60mm", "90mm"')
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "bench",
            "campaign",
            str(toml),
            "--out",
            str(tmp_path / "out"),
            "--no-progress",
        ],
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=300,
    )
    assert done.returncode == 1, done.stderr  # 90 mm fails the 0.11 rad gate
    assert done.stderr == ""
    assert done.stdout.startswith("2 runs: 1 passed, 1 failed, 0 errors\n")


@pytest.mark.parametrize(
    "value, shown", [('"some"', "'some'"), ("true", "True"), ('["all"]', "['all']")]
)
def test_keep_is_checked_naming_the_key_and_its_values(tmp_path, value, shown) -> None:
    path = _write(tmp_path, keep=value)
    with pytest.raises(CampaignError) as exc:
        load_campaign(path)
    assert str(exc.value) == (
        f"{path}: campaign.keep: {shown}: must be one of 'all', 'failed', 'worst'"
    )
    assert load_campaign(_write(tmp_path)).keep == "failed"  # the default


@pytest.fixture(scope="module")
def scheduler():
    cluster = local_cluster(2)
    try:
        yield cluster.scheduler_address
    finally:
        cluster.close()


def _files(row: dict) -> list[str]:
    return sorted(f.name for f in Path(row["run"]).iterdir())


def _whole(row: dict) -> list[str]:
    rid = Path(row["run"]).name
    return sorted([f"{rid}.rrd", "joint_trajectory.csv", "summary.json", "water_tank.urdf"])


@pytest.mark.parametrize("keep", KEEP)
def test_keep_decides_which_runs_keep_their_recording(tmp_path, scheduler, keep) -> None:
    """60 mm passes, 90, 120 and 150 mm fail; the worst of peak slosh, tracking, following error
    and spill margin is 150 mm (index 3), of no_fault (0 faults everywhere: a tie) the first
    (index 0)."""
    c = load_campaign(_write(tmp_path, keep=f'"{keep}"'))
    res = run_campaign(c, tmp_path / "out", scheduler=scheduler, progress=False)
    assert [r["status"] for r in res.rows] == ["pass", "fail", "fail", "fail"]
    kept = {"all": {0, 1, 2, 3}, "failed": {1, 2, 3}, "worst": {0, 3}}[keep]
    if keep == "worst":
        worst = {d["worst"][0]["index"] for d in summarise(res.rows)["gates"].values()}
        assert worst == kept
    for r in res.rows:
        assert _files(r) == (_whole(r) if r["index"] in kept else ["summary.json"]), r["index"]
        summary = json.loads((Path(r["run"]) / "summary.json").read_text())
        assert summary["peak_phi_true_rad"] == r["gates"]["peak_slosh"]["value"]


def test_a_worse_run_takes_the_recording_of_the_one_it_displaces(tmp_path, scheduler) -> None:
    """keep = "worst" over two calls: 90 mm (index 1) is the worst of 60 and 90; adding 150 mm (its
    rows of 60 and 90 cached) makes index 2 the worst, and index 1 keeps only its summary."""
    folder = tmp_path / "out"
    first = run_campaign(
        load_campaign(_write(tmp_path, depths='"60mm", "90mm"', keep='"worst"')),
        folder,
        scheduler=scheduler,
        progress=False,
    )
    assert [_files(r) == _whole(r) for r in first.rows] == [True, True]
    again = run_campaign(
        load_campaign(_write(tmp_path, depths='"60mm", "90mm", "150mm"', keep='"worst"')),
        folder,
        scheduler=scheduler,
        progress=False,
    )
    assert (again.ran, again.cached) == (1, 2)
    assert [r["run"] for r in again.rows[:2]] == [r["run"] for r in first.rows]
    assert [_files(r) == _whole(r) for r in again.rows] == [True, False, True]
    assert _files(again.rows[1]) == ["summary.json"]
