"""The real rerun viewer, headless, loads a water-tank run, reports no view errors, and its
pictures are real pictures (not blank, and the 3D view changes between two times). If the viewer
cannot start, this fails."""

from __future__ import annotations

import io
import json
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from bench.cli import main
from bench.review.checks import review_run


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("runs")
    assert main(["run", "water_tank", "--out", str(out)]) == 0
    return out / "water_tank" / "latest"


def _pixels(path: Path) -> np.ndarray:
    return np.asarray(Image.open(io.BytesIO(path.read_bytes())).convert("L"), dtype=float)


def test_viewer_renders_the_run_and_every_check_passes(run_dir: Path) -> None:
    rev = review_run(run_dir, times=[0.5, 2.7], views=["3D scene", "slosh angle [rad]"])
    assert rev.failures == []
    assert rev.end_pose_error is not None and rev.end_pose_error < 1e-3
    shots = {p.name: p for p in rev.pictures}
    assert set(shots) == {
        f"{v}_t{t}.png"
        for v in ("window", "3d_scene", "slosh_angle_rad")
        for t in ("000.50s", "002.70s")
    }
    for p in rev.pictures:
        px = _pixels(p)
        assert px.shape[0] > 100 and px.shape[1] > 300
        assert px.std() > 8.0, f"{p.name} is blank (pixel std {px.std():.2f})"
    a, b = _pixels(shots["3d_scene_t000.50s.png"]), _pixels(shots["3d_scene_t002.70s.png"])
    assert a.shape == b.shape and np.mean(np.abs(a - b)) > 0.5, (
        "the 3D view did not change with time"
    )
    review = json.loads((run_dir / "views" / "review.json").read_text())
    assert review["failures"] == [] and review["seconds"] < 30.0


def test_a_wrong_end_pose_is_named(run_dir: Path, tmp_path: Path) -> None:
    """The reviewer compares the 3D view's container with the plan: a summary that claims another
    end fails."""
    bad = tmp_path / "water_tank"
    bad.mkdir()
    for f in run_dir.glob("*.rrd"):
        (bad / f.name).write_bytes(f.read_bytes())
    summary = json.loads((run_dir / "summary.json").read_text())
    summary["review"]["planned_end_position_m"][2] += 0.01
    (bad / "summary.json").write_text(json.dumps(summary))
    rev = review_run(bad, times=[1.0], views=["3D scene"])
    assert any("from the planned end" in f for f in rev.failures)
