"""`bench physics compare`: one run per engine, the figures side by side. On the open chains (the
arm, the stage) every figure lies within its tolerance; on the 4-UPU the slosh does, and the
carried frame's gap between the engines is PyBullet's own tracking error, named in the row."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from bench.cli import main
from bench.review.physics_compare import compare


@pytest.mark.parametrize("name", ["water_tank", "linear_stage"])
def test_an_open_chain_agrees_within_every_tolerance(name: str) -> None:
    rows, walls = compare(name)
    beyond = [(r.figure, r.values, r.difference, r.tolerance) for r in rows if not r.within]
    assert beyond == []
    frame = next(r for r in rows if r.kind == "carried frame")
    assert frame.difference < 1e-5  # measured 2.4e-6 m (arm), 1.5e-8 m (stage)
    slosh = [r for r in rows if r.kind == "slosh"]
    assert slosh and all(r.difference <= 0.01 * max(r.values) for r in slosh)
    assert set(walls) == {"pybullet", "mujoco"} and all(w > 0 for w in walls.values())


def test_the_closed_loop_mechanism_sloshes_alike_and_its_gap_is_named() -> None:
    rows, _ = compare("pouring")
    slosh = [r for r in rows if r.kind == "slosh" and r.figure.startswith("slosh true")]
    assert slosh and all(r.within for r in slosh)  # the plant's truth within 1 % (0.2 %)
    frame = next(r for r in rows if r.kind == "carried frame")
    assert frame.difference < 2e-4  # measured 0.154 mm
    pb, mj = frame.values
    assert abs(frame.difference - abs(pb - mj)) < 5e-5  # the gap is the engines' own tracking
    if not frame.within:
        assert "loop closure error PyBullet" in frame.why and "tracking error PyBullet" in frame.why


def test_the_command_prints_the_table_and_writes_json(tmp_path: Path, capsys) -> None:
    out = tmp_path / "c.json"
    assert main(["physics", "compare", "linear_stage", "--json", str(out)]) == 0
    text = capsys.readouterr().out
    assert "every figure within its tolerance" in text and "spill margin" in text
    doc = json.loads(out.read_text())
    assert doc["scenario"] == "linear_stage" and all(r["within"] for r in doc["rows"])
    assert main(["physics", "compare", "linear_stage", "--set", "bench.physics=mujoco"]) == 2


def test_a_campaign_sweeps_the_engine(tmp_path: Path, capsys) -> None:
    """`bench.physics` is a campaign axis like any scenario key: one run and one row per engine."""
    spec = tmp_path / "engines.toml"
    spec.write_text(
        '[campaign]\nname = "engines"\nscenario = "linear_stage"\nseed = 0\n'
        'plots = false\n\n[axes]\n"bench.physics" = ["pybullet", "mujoco"]\n'
    )
    assert main(["campaign", str(spec), "--out", str(tmp_path / "out"), "--no-progress"]) == 0
    rows = (tmp_path / "out" / "engines" / "results.csv").read_text().splitlines()
    assert len(rows) == 3 and "pybullet" in rows[1] + rows[2] and "mujoco" in rows[1] + rows[2]
    capsys.readouterr()
