"""`--junit FILE` on `bench run` and `bench campaign`, read back with junitparser (an independent
reader of the format CI systems take): one testcase per gate of scenarios/water_tank.toml's
[accept] (tracking_error, following_error, spill_margin, no_fault), a failed gate is that testcase
alone with its measured value and limit, a fault fails no_fault with the fault's text, a signal is
an error testcase, bad input writes no file, and a campaign is one testcase per point."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from junitparser import Error, Failure, JUnitXml, Skipped

from bench.campaign.engine import CampaignResult
from bench.campaign.spec import load_campaign
from bench.cli import main
from bench.run.junit import write_campaign, write_run

WATER_TANK_GATES = ["tracking_error", "following_error", "spill_margin", "no_fault"]


def _suite(path: Path):
    """The one testsuite of the file, and its testcases by name."""
    [suite] = list(JUnitXml.fromfile(str(path)))
    return suite, {c.name: c for c in suite}


def _summary(out: Path) -> dict:
    return json.loads((out / "water_tank" / "latest" / "summary.json").read_text())


def test_a_passing_run_is_one_passed_testcase_per_gate(tmp_path: Path) -> None:
    j = tmp_path / "j.xml"
    assert main(["run", "water_tank", "--out", str(tmp_path), "--quiet", "--junit", str(j)]) == 0
    suite, cases = _suite(j)
    s = _summary(tmp_path)
    assert suite.name == "water_tank"
    assert [c.name for c in suite] == WATER_TANK_GATES == [g["gate"] for g in s["verdict"]["gates"]]
    assert (suite.tests, suite.failures, suite.errors, suite.skipped) == (4, 0, 0, 0)
    assert all(c.is_passed and c.classname == "bench.run.water_tank" for c in suite)
    assert suite.time == pytest.approx(s["total_wall_time_s"], abs=5e-4)
    assert sum(c.time for c in suite) == pytest.approx(s["total_wall_time_s"], abs=2e-3)
    props = {p.name: p.value for p in suite.properties()}
    assert props["exit_code"] == "0" and props["driver"] == "sim"
    assert Path(props["run"]) == (tmp_path / "water_tank" / "latest").resolve()


def test_a_failed_gate_is_exactly_that_testcase_with_its_value_and_limit(tmp_path: Path) -> None:
    j = tmp_path / "j.xml"
    argv = ["run", "water_tank", "--out", str(tmp_path), "--quiet", "--junit", str(j)]
    assert main([*argv, "--set", "accept.tracking_error=0.000001mm"]) == 1
    suite, cases = _suite(j)
    assert (suite.tests, suite.failures, suite.errors) == (4, 1, 0)
    assert [c.name for c in suite if not c.is_passed] == ["tracking_error"]
    [failure] = cases["tracking_error"].result
    gate = next(g for g in _summary(tmp_path)["verdict"]["gates"] if g["gate"] == "tracking_error")
    assert isinstance(failure, Failure) and failure.type == "gate"
    assert gate["limit"] == pytest.approx(1e-9) and gate["measured"] > 1e-6
    assert failure.message == (
        f"measured {gate['measured']:.6g} m, limit 1e-09 m (margin {gate['margin']:.6g} m)"
    )
    assert failure.text == gate["model"]


def test_a_fault_fails_no_fault_with_the_faults_text(tmp_path: Path) -> None:
    j = tmp_path / "j.xml"
    argv = ["run", "water_tank", "--driver", "can", "--channel", "virtual", "--inject", "emcy:3"]
    assert main([*argv, "--out", str(tmp_path), "--quiet", "--no-plots", "--junit", str(j)]) == 1
    s = _summary(tmp_path)
    [fault] = s["faults"]
    assert "EMCY" in fault and "node 3" in fault
    suite, cases = _suite(j)
    [failure] = cases["no_fault"].result
    assert isinstance(failure, Failure) and failure.type == "fault"
    assert failure.message == f"1 fault: {fault}"
    assert failure.text.splitlines() == [
        fault,
        f"injected emcy:3 at SYNC {s['fault']['injected']['sync']}, detected at SYNC "
        f"{s['fault']['detected']['sync']}: {s['fault']['detected']['reason']}",
    ]


def test_bad_input_writes_no_file_and_a_bad_path_is_named_before_the_run(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    j = tmp_path / "j.xml"
    argv = ["run", "water_tank", "--out", str(tmp_path / "runs"), "--quiet"]
    assert main([*argv, "--set", "accept.tracking_error=-1mm", "--junit", str(j)]) == 2
    assert not j.exists() and not (tmp_path / "runs").exists()
    capsys.readouterr()
    for bad in (tmp_path, tmp_path / "no_such_folder" / "j.xml"):
        assert main([*argv, "--junit", str(bad)]) == 2
        err = capsys.readouterr().err.strip()
        assert err.startswith(f"bench run: argument --junit: {bad}: ") and "\n" not in err
    assert sorted(p.name for p in tmp_path.iterdir()) == []


def test_a_signal_is_an_error_testcase_beside_the_gates(tmp_path: Path) -> None:
    """Exit 143 (SIGTERM while the outputs were written) with the run's summary; exit 130 before
    the motion: no summary, the error alone."""
    assert main(["run", "water_tank", "--out", str(tmp_path), "--quiet", "--no-plots"]) == 0
    s = _summary(tmp_path)
    write_run(tmp_path / "late.xml", "water_tank", 143, s)
    suite, cases = _suite(tmp_path / "late.xml")
    assert [c.name for c in suite] == [*WATER_TANK_GATES, "interrupted"]
    assert (suite.tests, suite.failures, suite.errors) == (5, 0, 1)
    [error] = cases["interrupted"].result
    assert isinstance(error, Error) and error.type == "SIGTERM"
    assert error.message == (
        f"stopped by SIGTERM at t = {s['duration_s']:.3f} s; drives quick-stopped, outputs complete"
    )
    write_run(tmp_path / "early.xml", "water_tank", 130, None)
    suite, cases = _suite(tmp_path / "early.xml")
    assert [c.name for c in suite] == ["interrupted"] and suite.errors == 1 and suite.time == 0
    [error] = cases["interrupted"].result
    assert error.message == "stopped by SIGINT before the motion started; nothing written"


CAMPAIGN = """
[campaign]
name = "junit_small"
scenario = "water_tank"

[axes]
"container.fill_depth" = ["60mm", "90mm"]
inject = ["none", "drop:0.01"]

[gates]
peak_slosh = "0.11rad"
"""


def test_a_campaign_is_one_testcase_per_point(tmp_path: Path) -> None:
    """Fill 60 mm peaks at 0.098 rad (passes 0.11 rad), 90 mm at 0.120 rad (fails); --inject on
    the simulator driver is refused by bench run: an error with its reason."""
    toml, j = tmp_path / "c.toml", tmp_path / "c.xml"
    toml.write_text(CAMPAIGN)
    out = tmp_path / "out"
    argv = ["campaign", str(toml), "--out", str(out), "--no-progress", "--junit", str(j)]
    assert main(argv) == 1
    suite, cases = _suite(j)
    rows = {
        r["index"]: r
        for r in map(json.loads, (out / "junit_small" / "rows.jsonl").read_text().splitlines())
    }
    assert suite.name == "junit_small"
    assert [c.name for c in suite] == [
        "#0 container.fill_depth=0.06 inject=none",
        "#1 container.fill_depth=0.06 inject=drop:0.01",
        "#2 container.fill_depth=0.09 inject=none",
        "#3 container.fill_depth=0.09 inject=drop:0.01",
    ]
    assert (suite.tests, suite.failures, suite.errors, suite.skipped) == (4, 1, 2, 0)
    c0, c1, c2, c3 = suite
    assert c0.is_passed and c0.classname == "bench.campaign.junit_small"
    assert c0.time == pytest.approx(rows[0]["wall_s"], abs=5e-4)
    [failure] = c2.result
    slosh = rows[2]["gates"]["peak_slosh"]
    assert isinstance(failure, Failure) and not slosh["passed"]
    assert failure.message == (
        f"gates failed: peak_slosh: measured {slosh['value']:.6g} rad, limit 0.11 rad "
        f"(margin {slosh['margin']:.6g} rad)"
    )
    assert failure.text.splitlines()[0] == f"run {rows[2]['run']}"
    for case, index in ((c1, 1), (c3, 3)):
        [error] = case.result
        assert isinstance(error, Error) and error.message == rows[index]["reason"]
        assert "--driver can" in error.message


def test_an_interrupted_campaign_skips_the_points_it_did_not_run(tmp_path: Path) -> None:
    toml = tmp_path / "c.toml"
    toml.write_text(CAMPAIGN)
    campaign = load_campaign(toml)
    row = {"index": 0, "status": "pass", "wall_s": 1.25, "gates": {}}
    result = CampaignResult(tmp_path, [row], 1, 0, True, 2.0, 2)
    write_campaign(tmp_path / "c.xml", campaign, result)
    suite, cases = _suite(tmp_path / "c.xml")
    assert len(suite) == 5 and (suite.errors, suite.skipped) == (1, 3)
    assert [type(c.result[0]) for c in list(suite)[1:4]] == [Skipped] * 3
    assert cases["#0 container.fill_depth=0.06 inject=none"].time == 1.25
    assert cases["interrupted"].result[0].message == (
        "interrupted by SIGINT: 3 of 4 points not run; run the same command to go on"
    )
