"""`bench run --keep-files failed`: a run that passes keeps summary.json alone (a campaign's
points), a run that fails a gate keeps everything; what needs the recording refuses by name."""

from __future__ import annotations

import json
from pathlib import Path

from bench.cli import main


def _run(tmp_path: Path, *extra: str) -> tuple[int, Path]:
    code = main(["run", "linear_stage", "--no-plots", "--quiet", "--out", str(tmp_path), *extra])
    return code, (tmp_path / "linear_stage" / "latest").resolve()


def test_a_passing_run_keeps_its_summary_alone(tmp_path: Path, capsys) -> None:
    code, run = _run(tmp_path, "--keep-files", "failed")
    assert code == 0
    assert sorted(p.name for p in run.iterdir()) == ["summary.json"]
    s = json.loads((run / "summary.json").read_text())
    assert s["verdict"]["passed"] and s["recording"] is None and "passed" in s["files"]
    assert main(["view", str(run)]) == 2
    assert "no recording to view" in capsys.readouterr().err


def test_a_failing_run_keeps_everything(tmp_path: Path) -> None:
    code, run = _run(tmp_path, "--keep-files", "failed", "--set", "accept.tracking_error=1e-9 mm")
    assert code == 1
    s = json.loads((run / "summary.json").read_text())
    assert not s["verdict"]["passed"] and "files" not in s
    assert (run / s["recording"]).is_file() and (run / "joint_trajectory.csv").is_file()


def test_the_default_keeps_everything_and_the_summary_is_the_same(tmp_path: Path) -> None:
    """The summary does not depend on whether the files were written (the verdict is read first)."""
    _, kept = _run(tmp_path / "a")
    _, alone = _run(tmp_path / "b", "--keep-files", "failed")
    a, b = (json.loads((r / "summary.json").read_text()) for r in (kept, alone))
    assert (kept / a["recording"]).is_file()
    same = ("verdict", "slosh_rad", "peak_container_error_m", "spill", "cycles")
    assert {k: a[k] for k in same} == {k: b[k] for k in same}


def test_spawn_needs_the_recording(tmp_path: Path, capsys) -> None:
    assert main(["run", "linear_stage", "--spawn", "--keep-files", "failed"]) == 2
    assert "--spawn needs the recording" in capsys.readouterr().err


def test_a_master_only_run_refuses_it(capsys) -> None:
    argv = ["run", "linear_stage", "--driver", "can", "--channel", "virtual", "--drives", "remote"]
    assert main([*argv, "--keep-files", "failed"]) == 2
    assert "not with --drives remote" in capsys.readouterr().err
