"""`bench report`: a table of the figures in each run's summary.json; a folder that is not a run
is a named error, not a traceback."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from bench.cli import main


def _run(tmp: Path, name: str, err_m: float) -> Path:
    d = tmp / name
    d.mkdir()
    (d / "summary.json").write_text(
        json.dumps({"driver": "sim", "cycles": 1250, "peak_container_error_m": err_m, "faults": []})
    )
    return d


def test_compares_runs_column_by_column(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    a, b = _run(tmp_path, "a", 2e-6), _run(tmp_path, "b", 3.5e-4)
    assert main(["report", str(a), str(b)]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0] == "| | a | b |"
    row = next(line for line in out if line.startswith("| peak tracking error"))
    assert row == "| peak tracking error, carried frame (simulated) [mm] | 0.002 | 0.35 |"


def test_the_latest_run_by_default(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from bench.run.folder import staged_run_folder

    for err in (1e-6, 2e-6):
        with staged_run_folder(tmp_path, "only", f"run-{err}") as (stage, _rid):
            (stage / "summary.json").write_text(
                json.dumps({"scenario": "only", "peak_container_error_m": err})
            )
    assert main(["report", "--root", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert out.startswith("| | only |") and "| 0.002 |" in out  # the newer of the two


@pytest.mark.parametrize("content", [None, "{not json"])
def test_not_a_run_is_a_one_line_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], content
) -> None:
    d = tmp_path / "x"
    d.mkdir()
    if content is not None:
        (d / "summary.json").write_text(content)
    assert main(["report", str(d)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("bench report: ") and len(err.splitlines()) == 1


def test_a_min_time_plans_own_figures_are_rows_and_absent_ones_dashes() -> None:
    """The nested min_time_plan figures of one run appear in its column; a run timed otherwise
    shows a dash."""
    from bench.review.report_table import render

    timed = {
        "robot": "upu",
        "timing_method": "min_time",
        "motion_time_s": 0.765,
        "min_time_plan": {"peak_phi_rad": 0.0796, "residual_phi_rad": 0.076},
    }
    other = {"robot": "arm", "timing_method": "paper_piecewise", "min_time_plan": None}
    lines = {
        ln.split(" | ")[0].strip("| "): ln
        for ln in render([("a", timed), ("b", other)]).splitlines()
    }
    assert lines["peak phi, the min-time plan in its own model (eq. 18) [rad]"].endswith(
        "| 0.0796 | — |"
    )
    assert lines["motion time [s]"].endswith("| 0.765 | — |")
    assert lines["timing"].endswith("| min_time | paper_piecewise |")
