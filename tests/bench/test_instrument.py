"""The bench as a test instrument: gates end in a verdict and an exit code, every run has its own
folder, overrides are validated and recorded, options that cannot apply are refused, and the
terminal stays clean."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest

from bench.cli import main

ROOT = Path(__file__).resolve().parents[2]


def _summary(out: Path, name: str = "water_tank") -> dict:
    return json.loads((out / name / "latest" / "summary.json").read_text())


@pytest.fixture(scope="module")
def two_runs(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("runs")
    assert main(["run", "water_tank", "--out", str(out), "--quiet"]) == 0
    assert (
        main(
            [
                "run",
                "water_tank",
                "--out",
                str(out),
                "--quiet",
                "--set",
                "container.fill_depth=60mm",
                "--set",
                "timing.method=min_time",
            ]
        )
        == 0
    )
    return out


def test_each_run_has_its_own_folder_and_latest_points_to_the_newest(two_runs: Path) -> None:
    runs = sorted(p for p in (two_runs / "water_tank").iterdir() if not p.is_symlink())
    assert len(runs) == 2 and all(
        (r / "summary.json").is_file() and list(r.glob("*.rrd")) for r in runs
    )
    newest = (two_runs / "water_tank" / "latest").resolve()
    assert newest == (two_runs / "latest").resolve()
    assert json.loads((newest / "summary.json").read_text())["overrides"] == [
        "container.fill_depth=60mm",
        "timing.method=min_time",
    ]
    ids = [r.name for r in runs]
    assert ids[0] != ids[1] and all(
        len(i.split("-")[-1]) == 8 for i in ids
    )  # UTC stamp + 8 hex of the hash


def test_overrides_reach_the_run_and_the_report_shows_what_differs(
    two_runs: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    s = _summary(two_runs)
    assert s["timing_method"] == "min_time"
    runs = sorted(p for p in (two_runs / "water_tank").iterdir() if not p.is_symlink())
    assert main(["report", str(runs[0]), str(runs[1])]) == 0
    out = capsys.readouterr().out
    row = next(line for line in out.splitlines() if line.startswith("| --set"))
    assert "container.fill_depth=60mm timing.method=min_time" in row and row.count("—") == 1
    assert (
        "pendulum eq. 19" in out and "l_f = 40.0 mm (the paper's)" in out
    )  # every slosh row names its model
    assert "verdict ([accept] gates) | PASS | PASS" in out


def test_runs_lists_them_and_clean_keeps_the_newest(
    two_runs: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    import shutil

    root = tmp_path / "copy"
    shutil.copytree(two_runs, root, symlinks=True)
    assert main(["runs", "--root", str(root)]) == 0
    listed = [ln for ln in capsys.readouterr().out.splitlines() if ln.startswith("water_tank")]
    assert len(listed) == 2 and all("PASS" in ln for ln in listed)
    newest = (root / "water_tank" / "latest").resolve().name
    assert main(["clean", "--keep", "1", "--root", str(root)]) == 0
    left = [p.name for p in (root / "water_tank").iterdir() if not p.is_symlink()]
    assert left == [newest] and (root / "latest").resolve().name == newest


def test_a_failed_gate_exits_1_with_the_verdict(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code = main(
        ["run", "water_tank", "--out", str(tmp_path), "--set", "accept.tracking_error=0.0001mm"]
    )
    cap = capsys.readouterr()
    assert code == 1
    assert cap.err.strip().splitlines()[-1] == "bench run: water_tank: gates failed: tracking_error"
    row = next(ln for ln in cap.out.splitlines() if ln.startswith("tracking_error"))
    assert "FAIL" in row
    gates = {g["gate"]: g for g in _summary(tmp_path)["verdict"]["gates"]}
    assert not gates["tracking_error"]["passed"] and gates["tracking_error"]["margin"] < 0
    assert gates["no_fault"]["passed"] and gates["spill_margin"]["passed"]


def test_the_fast_plan_is_judged_in_the_model_it_was_made_in(tmp_path: Path) -> None:
    """water_tank_fast's 0.08 rad holds in eq. 18 (its planner's model), judged there; eq. 19's
    relative angle on the same plan is larger, so the gate names its model."""
    assert main(["run", "water_tank_fast", "--out", str(tmp_path), "--quiet"]) == 0
    s = _summary(tmp_path, "water_tank_fast")
    peak = next(g for g in s["verdict"]["gates"] if g["gate"] == "peak_slosh")
    assert peak["passed"] and peak["measured"] <= 0.08 and "eq. 18" in peak["model"]
    assert s["slosh_rad"]["model"]["peak"] > 0.08 and "eq. 19" in s["slosh_labels"]["model"]


def test_a_fill_near_the_rim_is_refused_before_anything_moves(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert (
        main(["run", "water_tank", "--out", str(tmp_path), "--set", "container.fill_depth=195mm"])
        == 2
    )
    err = capsys.readouterr().err.strip().splitlines()[-1]
    assert "plan refused" in err and "spills over the rim" in err and "limit 0.00 mm" in err
    assert not list(tmp_path.glob("water_tank/*")), "nothing written"
    assert (
        main(
            [
                "run",
                "water_tank",
                "--out",
                str(tmp_path),
                "--quiet",
                "--set",
                "container.fill_depth=150mm",
            ]
        )
        == 0
    )
    spill = _summary(tmp_path)["spill"]
    assert 0.0 < spill["min_margin_m"] < 0.05 and spill["planned_min_margin_m"] == pytest.approx(
        spill["min_margin_m"], abs=1e-3
    )  # the plan's model and the run's plant agree within 1 mm


@pytest.mark.parametrize(
    ("argv", "named"),
    [
        (["--channel", "can0"], "--channel can0: needs --driver can"),
        (["--hardware"], "--hardware: needs --driver can"),
        (["--drives", "remote"], "--drives remote: needs --driver can"),
        (["--inject", "drop:0.1"], "--inject drop:0.1: needs --driver can"),
        (["--eds", "x.eds"], "--eds x.eds: needs --driver can"),
        (["--set", "container.fill_depth=5000mm"], "container.fill_depth = 5.0 m: must be in"),
        (["--set", "container.fill_depth=60deg"], "deg is not a unit of container.fill_depth"),
        (["--set", "accept.nonsense=1"], "unknown key; allowed keys of [accept]"),
        (["--set", "nosuchthing"], "must be section.key=VALUE"),
    ],
)
def test_options_that_cannot_apply_exit_2_naming_them(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], argv: list[str], named: str
) -> None:
    assert main(["run", "water_tank", "--out", str(tmp_path), *argv]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and named in err, err
    assert not list(tmp_path.glob("*/*")), "nothing written"


def test_path_arguments_take_what_a_user_would_pass(
    two_runs: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    latest = two_runs / "water_tank" / "latest"
    for arg in (str(latest), str(latest / "summary.json"), str(two_runs / "water_tank")):
        assert main(["report", arg]) == 0, arg
    capsys.readouterr()
    (tmp_path / "file").write_text("x")
    cases = [
        (["run", "water_tank", "--out", str(tmp_path / "file")], "--out"),
        (["run", str(ROOT / "scenarios")], "is a folder"),
        (["report", str(tmp_path)], "not a run folder"),
        (["view", str(tmp_path / "nope")], "no such run folder"),
        (["replay", str(latest)], "has no bus.log"),
        (["replay", str(tmp_path)], "not a run folder"),
        (["replay", str(latest / "summary.json")], "no layout file summary.layout.json beside it"),
        (
            [
                "replay",
                str(latest / "joint_trajectory.csv"),
                "--layout",
                str(latest / "summary.json"),
            ],
            "bus layout: malformed",
        ),
        (
            ["replay", str(tmp_path / "file"), "--layout", str(tmp_path / "file")],
            "bus layout: malformed (JSON",
        ),
    ]
    for argv, named in cases:
        assert main(argv) == 2, argv
        err = capsys.readouterr().err.strip()
        assert len(err.splitlines()) == 1 and named in err and "Traceback" not in err, (argv, err)


def test_scenario_show_and_keys_print_the_schema(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["scenario", "show", "water_tank", "--set", "container.fill_depth=60mm"]) == 0
    out = capsys.readouterr().out
    assert "fill_depth = 0.06  # m" in out and "[liquid]" in out and 'damping = "empirical"' in out
    assert main(["scenario", "keys"]) == 0
    keys = capsys.readouterr().out
    row = next(ln for ln in keys.splitlines() if ln.startswith("accept.peak_slosh"))
    assert " rad " in row and "(0, 1.5]" in row


def _cli(*argv: str, env: dict | None = None, **kw) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "bench", *argv],
        capture_output=True,
        text=True,
        cwd=ROOT,
        env=env,
        timeout=300,
        **kw,
    )


def test_the_terminal_stays_clean_and_json_is_one_object(tmp_path: Path) -> None:
    before = set(Path(tempfile.gettempdir()).glob("pourbench-*"))
    proc = _cli("run", "water_tank", "--driver", "can", "--out", str(tmp_path), "--json")
    assert proc.returncode == 0, proc.stderr[-2000:]
    doc = json.loads(proc.stdout)  # stdout is the verdict and nothing else
    assert doc["exit_code"] == 0 and doc["verdict"]["passed"] and Path(doc["run"]).is_dir()
    assert (
        "pybullet build time" not in proc.stderr and "\r" not in proc.stderr
    )  # no banner, no bar off a TTY
    assert set(Path(tempfile.gettempdir()).glob("pourbench-*")) == before, (
        "nothing written outside the run"
    )
    bus = Path(doc["run"])
    assert {"bus.log", "bus.dbc", "bus.layout.json"} <= {p.name for p in bus.iterdir()}
    s = json.loads((bus / "summary.json").read_text())
    assert s["dry_run"]["sync"]["paced"] is False and "jitter_p99" not in s["dry_run"]["sync"]


def test_spawn_without_a_display_is_one_line(tmp_path: Path) -> None:
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    proc = _cli("run", "water_tank", "--spawn", "--out", str(tmp_path), env=env)
    assert proc.returncode == 2 and proc.stderr.strip().splitlines() == [
        "bench run: --spawn: no display (DISPLAY / WAYLAND_DISPLAY unset); open the .rrd "
        "elsewhere, or render pictures headless with `bench view`"
    ]
