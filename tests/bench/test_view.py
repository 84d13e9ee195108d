"""The real rerun viewer, headless, loads a run, reports no view errors, and its pictures are real
pictures (not blank, the 3D view changes between two times, each titled, each view alone); the 3D
view shows the run's own pose at every picture time (t = 0 included, with the liquid), and a
recording that leaves t = 0 out fails by name. If the viewer cannot start, this fails."""

from __future__ import annotations

import io
import json
import os
import time
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import bench.review.checks as checks
import bench.rigs.tank.recording as tank_recording
from bench.cli import main
from bench.record.views import LEGEND_PAD_PX, LEGEND_ROW_PX, PLOT_PX, y_range
from bench.review.checks import POSE_TOLERANCE, review_run
from bench.review.viewer import (
    BACKGROUND,
    LABEL_PX,
    TIMELINE,
    TITLE_PX,
    headless_viewer,
    picture_mode,
)

VIEW_PX = (1593, 900)  # a view alone (maximized) in the 1600x1000 window (rerun 0.46)
WINDOW_PX = (1600, 1000)


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("runs")
    assert main(["run", "water_tank", "--out", str(out)]) == 0
    return out / "water_tank" / "latest"


@pytest.fixture(scope="module")
def stage_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("stage")
    assert main(["run", "linear_stage", "--out", str(out)]) == 0
    return out / "linear_stage" / "latest"


def _image(path: Path) -> Image.Image:
    return Image.open(io.BytesIO(path.read_bytes()))


def _pixels(path: Path) -> np.ndarray:
    return np.asarray(_image(path).convert("L"), dtype=float)


def test_viewer_renders_the_run_and_every_check_passes(run_dir: Path) -> None:
    rev = review_run(run_dir, times=[0.5, 2.7], views=["3D scene", "slosh angle [rad]"])
    assert rev.failures == []
    assert rev.end_pose_error is not None and rev.end_pose_error < 1e-3
    assert set(rev.pose_errors) == {0.5, 2.7}
    assert max(rev.pose_errors.values()) < POSE_TOLERANCE
    shots = {p.name: p for p in rev.pictures}
    assert set(shots) == {
        f"{v}_t{t}.png"
        for v in ("window", "3d_scene", "slosh_angle_rad")
        for t in ("0000.500s", "0002.700s")
    }
    for p in rev.pictures:
        px = _pixels(p)
        assert px.std() > 8.0, f"{p.name} is blank (pixel std {px.std():.2f})"
    a, b = _pixels(shots["3d_scene_t0000.500s.png"]), _pixels(shots["3d_scene_t0002.700s.png"])
    assert a.shape == b.shape and np.mean(np.abs(a - b)) > 0.5, (
        "the 3D view did not change with time"
    )
    review = json.loads((run_dir / "views" / "review.json").read_text())
    assert review["failures"] == [] and review["seconds"] < 30.0
    assert set(review["pose_error_m"]) == {"0.500", "2.700"}


def test_each_picture_is_titled_and_each_view_is_shown_alone(run_dir: Path) -> None:
    """The window keeps its size below a title band; a view's picture is the view maximized, a
    time series with its quantity and unit up the left, >= 3 labelled y ticks."""
    rev = review_run(run_dir, times=[2.69], views=["3D scene", "slosh angle [rad]"])
    assert rev.failures == []
    shots = {p.name.rsplit("_t", 1)[0]: p for p in rev.pictures}
    sizes = {k: _image(p).size for k, p in shots.items()}
    assert sizes == {
        "window": (WINDOW_PX[0], WINDOW_PX[1] + TITLE_PX),
        "3d_scene": (VIEW_PX[0], VIEW_PX[1] + TITLE_PX),
        "slosh_angle_rad": (VIEW_PX[0] + LABEL_PX, VIEW_PX[1] + TITLE_PX),
    }
    for name, p in shots.items():
        rgb = np.asarray(_image(p).convert("RGB"))
        band = rgb[:TITLE_PX]
        text = np.any(np.abs(band.astype(int) - BACKGROUND) > 60, axis=2)
        assert 0.005 < text.mean() < 0.2, f"{name}: no title in its band ({text.mean():.4f})"
        assert np.all(band[:, -200:] == BACKGROUND), f"{name}: the band is not plain"
    label = _pixels(shots["slosh_angle_rad"])[TITLE_PX:, :LABEL_PX]
    assert (label > 150).any(), "no y-axis label"
    # tick labels: runs of rows with bright text in the strip right of the label band
    strip = _pixels(shots["slosh_angle_rad"])[TITLE_PX:-24, LABEL_PX : LABEL_PX + 60]
    rows = (strip > 120).any(axis=1)
    ticks = int(np.sum(rows[1:] & ~rows[:-1]) + rows[0])
    assert ticks >= 3, f"{ticks} labelled y ticks"


def test_the_start_shows_the_runs_pose_and_its_liquid(run_dir: Path) -> None:
    """t = 0 and the first cycle (4 ms later, 36 ms before the first surface snapshot) picture
    the same scene: the start pose and the still surface, under distinct names."""
    rev = review_run(run_dir, times=[0.0, 0.004], views=["3D scene"])
    assert rev.failures == []
    assert max(rev.pose_errors.values()) < POSE_TOLERANCE
    shots = {p.name: p for p in rev.pictures}
    a, b = _pixels(shots["3d_scene_t0000.000s.png"]), _pixels(shots["3d_scene_t0000.004s.png"])
    assert np.mean(np.abs(a - b)) < 0.2  # measured 0.03; the URDF zero pose at t = 0: 7.7


def test_a_wrong_end_pose_is_named(run_dir: Path, tmp_path: Path) -> None:
    """The reviewer compares the 3D view's container with the plan: a summary that claims another
    end fails."""
    bad = tmp_path / "water_tank"
    bad.mkdir()
    for f in [*run_dir.glob("*.rrd"), run_dir / "joint_trajectory.csv"]:
        (bad / f.name).write_bytes(f.read_bytes())
    summary = json.loads((run_dir / "summary.json").read_text())
    summary["review"]["planned_end_position_m"][2] += 0.01
    (bad / "summary.json").write_text(json.dumps(summary))
    rev = review_run(bad, times=[1.0], views=["3D scene"])
    [fail] = rev.failures
    assert "from the planned end" in fail


def test_a_recording_without_the_start_pose_is_named(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The recording as written before the start was logged: joints and surface from the first
    cycle on. The view's t = 0 is then the URDF zero pose, and only t = 0 fails."""
    monkeypatch.setattr(tank_recording, "at_start", lambda t, rows, start: (t, rows))
    assert main(["run", "linear_stage", "--out", str(tmp_path)]) == 0
    monkeypatch.undo()
    rev = review_run(tmp_path / "linear_stage" / "latest", times=[0.0, 1.0], views=["3D scene"])
    [fail] = rev.failures
    assert fail.startswith("at t = 0.000 s the 3D view shows 'container' at ")
    assert "from the start pose" in fail
    assert rev.pose_errors[0.0] > 0.05 and rev.pose_errors[1.0] < POSE_TOLERANCE


def test_views_holds_the_latest_render_only(stage_run: Path, monkeypatch) -> None:
    """A render replaces views/ whole; an interrupted one leaves the previous render as it
    was and nothing beside it."""
    views = stage_run / "views"
    views.mkdir(exist_ok=True)
    (views / "3d_scene_t000.00s.png").write_bytes(b"stale")
    (stage_run / ".views-12345678-left").mkdir()  # no such process: an interrupted render's
    busy = stage_run / f".views-{os.getppid()}-busy"  # a render under way in a live process
    busy.mkdir()
    review_run(stage_run, times=[1.0], views=["3D scene"])
    assert sorted(p.name for p in views.iterdir()) == [
        "3d_scene_t0001.000s.png",
        "review.json",
        "window_t0001.000s.png",
    ]
    assert [p.name for p in stage_run.glob(".views*")] == [busy.name]
    busy.rmdir()

    def interrupted(*_a, **_k):
        raise KeyboardInterrupt

    monkeypatch.setattr(checks, "titled", interrupted)
    with pytest.raises(KeyboardInterrupt):
        review_run(stage_run, times=[2.0], views=["3D scene"])
    assert sorted(p.name for p in views.iterdir()) == [
        "3d_scene_t0001.000s.png",
        "review.json",
        "window_t0001.000s.png",
    ]
    assert [p.name for p in stage_run.glob(".views*")] == []


def test_no_viewer_notice_is_in_the_pictures(stage_run: Path) -> None:
    """In picture mode the first window picture equals one taken 3 s later (the start-up notices
    have gone by then: without picture mode 6 % of the pixels differ)."""
    rrd = next(stage_run.glob("*.rrd"))
    with headless_viewer(rrd) as client:
        picture_mode(client)
        client.set_time(TIMELINE, duration=1.0, play_state="paused")
        first = client.take_screenshot()
        time.sleep(3.0)
        later = client.take_screenshot()
    assert np.array_equal(
        np.asarray(Image.open(io.BytesIO(first))), np.asarray(Image.open(io.BytesIO(later)))
    )


@pytest.mark.parametrize("rows", [1, 2, 5, 6])
def test_the_y_range_keeps_the_legend_above_the_data(rows: int) -> None:
    data = [np.array([-0.2, 0.25])]
    lo, hi = y_range(data, legend_rows=rows)
    legend = (LEGEND_ROW_PX * rows + LEGEND_PAD_PX) / PLOT_PX  # of the plot's height, top
    assert (hi - 0.25) / (hi - lo) > legend
    assert (hi - 0.25) / (hi - lo) < legend + 0.05  # and no more than that: the data fills it
    assert lo < -0.2
