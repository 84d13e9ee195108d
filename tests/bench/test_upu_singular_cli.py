"""`bench singular` writes the Fig. 3/4-like maps for the model and eq. 7, and a JSON summary."""

from __future__ import annotations

import json

from bench.cli import main


def test_bench_singular_writes_maps_and_summary(tmp_path) -> None:
    out = tmp_path / "sing"
    assert main(["singular", "--out", str(out), "--grid", "12"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    for name in (
        "fig3_model.png",
        "fig4_model.png",
        "fig3_paper_eq7.png",
        "fig4_paper_eq7.png",
        "xz_extended.png",
    ):
        assert (out / name).stat().st_size > 1000 and name in summary["files"]
    assert summary["model"]["zero_cells"] == 0 and summary["n_reading"] == "f"
    assert summary["paper_eq7"]["f"]["zero_cells"] == 0


def test_bench_singular_refuses_a_bad_band(tmp_path, capsys) -> None:
    assert main(["singular", "--out", str(tmp_path), "--band", "2"]) == 2
    assert "--band 2.0: must be in (0, 1]" in capsys.readouterr().err
