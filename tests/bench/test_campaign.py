"""`bench campaign`: the points of a campaign file are exactly the combinations asked for,
checked before anything runs; a real Dask LocalCluster on the loopback address runs them as
ordinary runs (a failed gate and a refused option are rows with their reason); a second call runs
nothing; Ctrl-C keeps the finished rows and leaves no worker behind; a user's scheduler is used
when given."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import psutil
import pytest

from bench.campaign.engine import plan_tasks, read_rows, run_campaign
from bench.campaign.results import summarise, table
from bench.campaign.spec import CampaignError, load_campaign
from bench.cli import main

SMALL = """
[campaign]
name = "small"
scenario = "water_tank"
seed = 3

[axes]
"container.fill_depth" = {{ start = "60mm", stop = "150mm", steps = 2 }}
"timing.method" = ["paper_piecewise", "quintic"]
{extra}

[gates]
peak_slosh = "{limit}"
"""


def _write(tmp_path: Path, extra: str = "", limit: str = "0.25rad", name: str = "c.toml") -> Path:
    p = tmp_path / name
    p.write_text(SMALL.format(extra=extra, limit=limit))
    return p


def test_points_are_the_product_of_the_axes_in_their_written_units(tmp_path) -> None:
    c = load_campaign(
        _write(
            tmp_path,
            extra='"liquid.kinematic_viscosity" = { low = "0.8e-6m^2/s", '
            'high = "1.2e-6m^2/s", samples = 3 }\ndriver = ["sim", "can"]',
        )
    )
    assert len(c.points) == 2 * 2 * 3 * 2
    assert c.axes["container.fill_depth"] == [
        pytest.approx(0.06),
        pytest.approx(0.15),
    ]  # written in m
    visc = c.axes["liquid.kinematic_viscosity"]
    assert len(set(visc)) == 3 and all(0.8e-6 <= v <= 1.2e-6 for v in visc)
    assert (
        load_campaign(
            _write(
                tmp_path,
                name="again.toml",
                extra='"liquid.kinematic_viscosity" = { '
                'low = "0.8e-6m^2/s", high = "1.2e-6m^2/s", samples = 3 }',
            )
        ).axes["liquid.kinematic_viscosity"]
        == visc
    )  # seeded
    can = next(p for p in c.points if p.values["driver"] == "can")
    assert "--channel" in can.argv and "accept.peak_slosh=0.25rad" in can.argv
    assert can.si["container.fill_depth"] == pytest.approx(can.values["container.fill_depth"])


@pytest.mark.parametrize(
    "extra, match",
    [
        ('"container.fill_depht" = [0.1]', "unknown key"),
        ('"container.sensor_spacing" = ["3deg"]', "not a unit of container.sensor_spacing"),
        ('"container.sensor_spacing" = { start = 0.1, stop = 0.2 }', "start, stop, steps"),
        ("fill = [1]", "section.key"),
    ],
)
def test_a_bad_axis_is_named_before_anything_runs(tmp_path, extra, match) -> None:
    with pytest.raises(CampaignError, match=match):
        plan_tasks(load_campaign(_write(tmp_path, extra=extra)), "v")


def test_a_point_out_of_range_is_refused_with_its_values(tmp_path) -> None:
    c = load_campaign(_write(tmp_path, extra='"container.sensor_spacing" = ["0.5m"]'))
    with pytest.raises(CampaignError, match=r"point 0 .*sensor_spacing"):
        plan_tasks(c, "v")
    assert main(["campaign", str(c.file), "--out", str(tmp_path / "out")]) == 2
    assert not (tmp_path / "out").exists(), "a campaign that cannot run wrote a folder"


def test_a_local_cluster_on_loopback_runs_the_points_and_a_second_call_runs_none(tmp_path) -> None:
    c = load_campaign(_write(tmp_path, extra='inject = ["none", "drop:0.01"]', limit="0.11rad"))
    folder = tmp_path / "out"
    res = run_campaign(c, folder, workers=2, progress=False)
    assert res.addresses["scheduler"][0].startswith("tcp://127.0.0.1:")
    assert len(res.addresses["workers"]) == 2 and all(
        w.startswith("tcp://127.0.0.1:") for w in res.addresses["workers"]
    )
    assert len(res.rows) == 8 and res.ran == 8 and not res.interrupted
    # --inject on the simulator driver cannot apply: a row with bench run's own reason, the campaign
    # went on
    refused = [r for r in res.rows if r["values"]["inject"] != "none"]
    assert all(r["status"] == "error" and "--driver can" in r["reason"] for r in refused)
    ok = [r for r in res.rows if r["values"]["inject"] == "none"]
    for r in ok:
        summary = json.loads((Path(r["run"]) / "summary.json").read_text())
        gate = r["gates"]["peak_slosh"]
        assert gate["value"] == summary["peak_phi_true_rad"]  # the run's own summary, not a copy
        assert gate["passed"] == (gate["value"] <= 0.11)
        assert r["status"] == ("pass" if all(g["passed"] for g in r["gates"].values()) else "fail")
        assert r["seeds"]["sensors.seed"] == summary["options"].get("seed", 0) == 0
    assert {r["status"] for r in ok} == {"pass", "fail"}, [
        r["gates"]["peak_slosh"]["value"] for r in ok
    ]
    s = summarise(res.rows)
    assert (s["pass"] + s["fail"], s["error"]) == (4, 4)
    worst = s["gates"]["peak_slosh"]["worst"][0]["value"]
    assert worst == max(r["gates"]["peak_slosh"]["value"] for r in ok)
    assert len(table(res.rows)) == 8
    again = run_campaign(c, folder, workers=2, progress=False)
    assert (again.ran, again.cached) == (4, 4)  # errors are run again, pass and fail are not
    assert len(read_rows(folder)) == 12


def test_a_users_scheduler_is_used_when_given(tmp_path) -> None:
    from distributed import LocalCluster

    c = load_campaign(_write(tmp_path))
    with LocalCluster(
        n_workers=1, threads_per_worker=1, host="127.0.0.1", dashboard_address=None, silence_logs=40
    ) as cluster:
        res = run_campaign(c, tmp_path / "out", scheduler=cluster.scheduler_address, progress=False)
        assert res.addresses["scheduler"] == [cluster.scheduler_address] and len(res.rows) == 4
        assert all(r["status"] in ("pass", "fail") for r in res.rows)


def _workers_of(pid: int) -> list[psutil.Process]:
    try:
        return psutil.Process(pid).children(recursive=True)
    except psutil.NoSuchProcess:
        return []


@pytest.mark.parametrize("target", ["process", "process group"])
def test_ctrl_c_keeps_the_finished_rows_and_leaves_nothing_running(tmp_path, target) -> None:
    """SIGINT to the campaign's process, and to its whole process group as a terminal's Ctrl-C
    sends it (the workers too): one line on stderr, exit 130, every finished row in rows.jsonl."""
    c = _write(
        tmp_path,
        extra='"liquid.damping" = ["boundary_layer", "empirical"]\n"sensors.seed" = [1, 2, 3, 4]',
    )
    out = tmp_path / "out"
    proc = subprocess.Popen(
        [sys.executable, "-m", "bench", "campaign", str(c), "--out", str(out), "--no-progress"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        cwd=Path(__file__).resolve().parents[2],
        env=os.environ | {"PYTHONUNBUFFERED": "1"},
        start_new_session=True,
    )
    rows = out / "small" / "rows.jsonl"
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and not (rows.is_file() and rows.read_text().count("\n")):
        time.sleep(0.05)
    before = len(read_rows(out / "small"))
    kids = _workers_of(proc.pid)
    assert before >= 1 and kids, "no row written / no worker processes started"
    if target == "process":
        proc.send_signal(signal.SIGINT)
    else:
        os.killpg(proc.pid, signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=60)
    kept = read_rows(out / "small")
    assert proc.returncode == 130, stderr
    assert stdout == "" and "Traceback" not in stderr
    assert stderr.splitlines() == [
        f"bench campaign: interrupted (SIGINT): {len(kept)} of 32 rows kept in {rows}; run the "
        "same command to go on"
    ]
    assert before <= len(kept) < 32 and len(rows.read_text().splitlines()) == len(kept)
    assert all(r["status"] in ("pass", "fail") for r in kept)
    assert all((Path(r["run"]) / "summary.json").is_file() for r in kept)
    gone = psutil.wait_procs(kids, timeout=20)[1]
    assert not gone, f"left running: {[p.pid for p in gone]}"
    assert main(["report", str(out / "small")]) == 0


def test_a_campaign_folder_is_neither_listed_nor_cleaned_as_a_run(tmp_path) -> None:
    from bench.run.folder import clean_runs, list_runs

    camp = tmp_path / "campaigns" / "fill"
    camp.mkdir(parents=True)
    (camp / "summary.json").write_text(json.dumps({"campaign": "fill", "summary": {"runs": 3}}))
    run = tmp_path / "water_tank" / "20261218T000000Z-00000000"
    run.mkdir(parents=True)
    (run / "summary.json").write_text(json.dumps({"scenario": "water_tank", "recording": "x.rrd"}))
    assert [e.folder for e in list_runs(tmp_path)] == [run]
    assert clean_runs(tmp_path, keep=0) == [run] and camp.is_dir()
