"""Two `bench run`s of one scenario started together both succeed, each in its own folder: the
run id is the UTC second and a hash of what was run, so identical runs share it, and the folder's
name is claimed atomically (the staging folder's mkdir) by whichever process gets there first."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

from bench.run.folder import staged_run_folder


def test_two_identical_runs_started_together_both_land(tmp_path: Path) -> None:
    cmd = [
        sys.executable,
        "-m",
        "bench",
        "run",
        "linear_stage",
        "--no-plots",
        "--quiet",
        "--out",
        str(tmp_path),
    ]
    procs = [subprocess.Popen(cmd, stderr=subprocess.PIPE, text=True) for _ in range(3)]
    codes = [(p.wait(timeout=300), p.stderr.read()) for p in procs]
    assert [c for c, _ in codes] == [0, 0, 0], codes
    folders = sorted(p for p in (tmp_path / "linear_stage").iterdir() if p.name != "latest")
    assert len(folders) == 3 and not [p for p in folders if p.name.startswith(".")]
    stamps = {json.loads((f / "summary.json").read_text())["scenario_sha256"] for f in folders}
    assert len(stamps) == 1  # the same run three times, three folders


def test_a_name_taken_while_staging_is_skipped(tmp_path: Path) -> None:
    """A second process that finds the staging folder of the same name takes the next one."""
    (tmp_path / "sc" / ".staging-ID").mkdir(parents=True)
    with staged_run_folder(tmp_path, "sc", "ID") as (stage, rid):
        assert rid == "ID-2" and stage.name == ".staging-ID-2"
        (stage / "summary.json").write_text("{}")
    assert (tmp_path / "sc" / "ID-2" / "summary.json").is_file()
    assert (tmp_path / "sc" / "latest").resolve() == (tmp_path / "sc" / "ID-2").resolve()


def test_a_campaign_and_a_run_beside_it_both_land(tmp_path: Path) -> None:
    """A campaign of the stage and a `bench run` of the same scenario, started together into one
    output folder: both exit 0, the run in its own folder, the campaign's rows all passing."""
    spec = tmp_path / "beside.toml"
    spec.write_text(
        '[campaign]\nname = "beside"\nscenario = "linear_stage"\nseed = 0\nplots = false\n\n'
        '[axes]\n"sensors.seed" = [1, 2]\n'
    )
    out = str(tmp_path / "out")
    base = [sys.executable, "-m", "bench"]
    procs = [
        subprocess.Popen(
            [*base, "campaign", str(spec), "--out", out, "--workers", "1", "--no-progress"],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        ),
        subprocess.Popen(
            [*base, "run", "linear_stage", "--no-plots", "--quiet", "--out", out],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        ),
    ]
    codes = [(p.wait(timeout=300), p.stderr.read()) for p in procs]
    assert [c for c, _ in codes] == [0, 0], codes
    runs = [p for p in (tmp_path / "out" / "linear_stage").iterdir() if p.name != "latest"]
    assert len(runs) == 1 and (runs[0] / "summary.json").is_file()
    rows = (tmp_path / "out" / "beside" / "rows.jsonl").read_text().splitlines()
    assert [json.loads(r)["status"] for r in rows] == ["pass", "pass"]
