"""`bench plan timing water_tank`: the files it writes and the facts the table must show."""

from __future__ import annotations

import json
from pathlib import Path

from bench.cli import main


def test_plan_timing_writes_table_plots_and_json(tmp_path: Path) -> None:
    assert main(["plan", "timing", "water_tank", "--out", str(tmp_path)]) == 0
    doc = json.loads((tmp_path / "timing.json").read_text())
    rows = {r["name"]: r for r in doc["table"]}
    for name in (
        "paper-piecewise",
        "paper-global",
        "ruckig (per segment)",
        "ruckig+zv",
        "ruckig+zvd",
        "ours (min-time)",
    ):
        assert name in rows
    ours, zv = rows["ours (min-time)"], rows["ruckig+zv"]
    lim = doc["limits"]
    assert (
        ours["feasible"]
        and ours["peak_motion"] <= lim["phi_max"]
        and ours["residual"] <= lim["phi_res"]
    )
    assert ours["duration"] < zv["duration"] and ours["duration"] >= rows["lower bound"]["duration"]
    # every method that meets the limits is slower than ours (same model, same limits)
    assert all(r["duration"] >= ours["duration"] for r in doc["table"] if r["feasible"])
    assert doc["experiment_53"]["stated"]["total"] > 3.7  # eq. 33 at the stated accelerations
    for png in ("fig12_global.png", "fig13_piecewise.png", "phi_t.png"):
        assert (tmp_path / png).stat().st_size > 10_000


def test_plan_timing_of_a_curved_path_ranks_every_method_in_one_model(tmp_path: Path) -> None:
    """The water tank on the GA-IPSO path at phi_max = 0.05 rad (the option reaches the
    scenario's [timing]): every row is judged in eq. 18 on the exact geometry, ours meets the
    limits and no feasible row is faster, the bounds are below ours, and every plan keeps the
    water in the container (the plant's margin)."""
    assert (
        main(["plan", "timing", "water_tank_smooth", "--phi-max", "0.05", "--out", str(tmp_path)])
        == 0
    )
    doc = json.loads((tmp_path / "timing.json").read_text())
    rows = {r["name"]: r for r in doc["rows"]}
    ours = rows["ours (min-time, whole path)"]
    assert ours["feasible"] and ours["peak"] <= 0.05 and ours["residual"] <= 0.05
    feasible = [r for r in doc["rows"] if r["feasible"]]
    assert {"paper-piecewise", "ruckig+zv"} <= {r["name"] for r in feasible}
    assert all(r["duration"] >= ours["duration"] for r in feasible)
    assert (
        rows["kinematic bound"]["duration"]
        <= rows["local slosh bound"]["duration"]
        <= ours["duration"]
    )
    assert all(r["margin_mm"] > 50.0 for r in feasible)  # 100 mm of freeboard, a few cm of slosh
    fig = next(
        f for f in doc["figures"] if f["what"] == "water tank smooth: ours / local slosh bound"
    )
    assert (
        fig["value"] <= 1.03
        and fig["value"] == ours["duration"] / rows["local slosh bound"]["duration"]
    )
    assert (tmp_path / "table.md").read_text().count("\n") == len(doc["rows"]) + 2
