"""`bench view`'s reviewer: pictures of a run at chosen times and the checks a person would make.

What a run expects of its recording is in its summary.json under "review": the root and carried
frames, the views that must exist, the carried frame's planned start and end, and which CSV of
the run folder records the carried frame per cycle. At every picture time the 3D view's carried
frame (the viewer's own transform graph) is compared with that record. Failures are collected
and named.

The pictures go to views/, which holds the latest render only: they are written into a fresh
folder beside it that replaces it when the render is whole.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import time
import uuid
from collections.abc import Iterator
from concurrent.futures import ThreadPoolExecutor
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from bench.review.viewer import (
    TIMELINE,
    WINDOW,
    ViewerError,
    chain_pose,
    headless_viewer,
    maximize,
    picture_mode,
    show_legends,
    titled,
)

END_POSE_TOLERANCE = 1e-3  # m: the view against the plan: the run's own tracking error is ~1e-5 m
# m: the view against the run's own record at the same time. Measured at ~300 times over each
# shipped robot's run: the viewer's float32 transforms compose to within 0.09 um of the record;
# a run over CAN records the engine's frame but animates the positions read off the bus, whose
# counts put FK(actual) up to 1.4 um from it (every cycle of water_tank over CAN). Against that:
# the URDF zero pose is ~0.5 m off, and one 4 ms cycle moves the carried frame ~0.1 mm (median
# while moving; up to 1.8 mm), so a view one cycle late is caught while the robot moves. 5 um is
# 3.5 times the largest difference measured.
POSE_TOLERANCE = 5e-6
VIEWS_FOLDER = "views"


class ReviewError(RuntimeError):
    """The recording does not show what the bench means it to show; the message lists every
    failure."""


@dataclass
class Review:
    run_dir: Path
    times: list[float]
    pictures: list[Path] = field(default_factory=list)
    failures: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    end_pose_error: float | None = None
    pose_errors: dict[float, float] = field(default_factory=dict)  # time s -> |view - record| m
    seconds: float = 0.0


@dataclass(frozen=True)
class CarriedRecord:
    """The run's carried frame per control cycle (a CSV of the run folder), and its start pose,
    which the recording shows at t = 0 before the first cycle's row."""

    source: str
    root: str  # the URDF frames the view's transform graph joins
    frame: str
    t: np.ndarray  # (M,) s
    xyz: np.ndarray  # (M, 3) m
    start: np.ndarray  # (3,) m

    def at(self, t: float) -> tuple[np.ndarray, str]:
        """What the viewer shows at its cursor `t`: the last row logged at or before it (on the
        recording's nanosecond clock), the start pose before the first."""
        ns = np.round(self.t * 1e9).astype(np.int64)
        k = int(np.searchsorted(ns, round(t * 1e9), side="right")) - 1
        if k < 0:
            return self.start, "the start pose"
        return self.xyz[k], f"{self.source} at t = {self.t[k]:.3f} s"


def slug(name: str) -> str:
    return re.sub(r"[^a-z0-9]+", "_", name.lower()).strip("_")


def stem(t: float) -> str:
    """A picture's time in its file name, to the millisecond: t0002.690s."""
    return f"t{t:08.3f}s"


def picture_times(times: list[float]) -> list[float]:
    """`times` to the millisecond (the names' resolution; a control cycle is 4 ms), each once, in
    the order given."""
    return list(dict.fromkeys(round(float(t), 3) for t in times))


def default_times(summary: dict) -> list[float]:
    """Start, peak slosh, arrival, end (simulated seconds), in order, without duplicates."""
    cand = [
        0.0,
        summary.get("peak_slosh_time_s"),
        summary.get("arrival_s"),
        summary.get("duration_s"),
    ]
    return sorted({round(float(t), 3) for t in cand if t is not None})


def carried_record(run_dir: Path, expect: dict) -> CarriedRecord | str | None:
    """The record `expect` names, a failure's text if it cannot be read, None for a run that
    keeps none (a log review: the log's own positions animate its recording)."""
    if "carried_record" not in expect or "planned_start_position_m" not in expect:
        return (
            "summary.json has no review.carried_record / planned_start_position_m: the 3D view "
            "cannot be compared with the run (a run folder written by an older bench: run the "
            "scenario again)"
        )
    spec = expect["carried_record"]
    if spec is None:
        return None
    path = run_dir / spec["file"]
    try:
        with path.open() as f:
            header = f.readline().strip().split(",")
        cols = [header.index(c) for c in ["t_s", *spec["columns"]]]
        data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    except (OSError, ValueError) as exc:
        return f"{spec['file']}: not the run's record of {spec['columns']} ({exc})"
    return CarriedRecord(
        spec["file"],
        expect.get("root_frame", ""),
        expect.get("carried_frame", ""),
        data[:, cols[0]],
        data[:, cols[1:]],
        np.asarray(expect["planned_start_position_m"], dtype=float),
    )


@contextmanager
def fresh_folder(final: Path) -> Iterator[Path]:
    """A new folder beside `final` that replaces it when the block ends without an error and is
    removed otherwise: `final` never mixes two renders. What an interrupted render left beside it
    (`.views-PID-*` of a process that is gone) goes first."""
    parent = final.parent
    for left in parent.glob(f".{final.name}-*"):
        if not _alive(left.name.split("-")[1]):
            shutil.rmtree(left, ignore_errors=True)
    tag = f"{os.getpid()}-{uuid.uuid4().hex[:8]}"
    work, old = parent / f".{final.name}-{tag}", parent / f".{final.name}-{tag}-old"
    work.mkdir()  # as views/ itself would be made (mkdtemp's folder is private to its owner)
    try:
        yield work
    except BaseException:
        shutil.rmtree(work, ignore_errors=True)
        raise
    if final.exists():
        final.rename(old)
    work.rename(final)
    shutil.rmtree(old, ignore_errors=True)


def _alive(pid: str) -> bool:
    """Whether process `pid` (a leftover folder's) still runs: its render may be under way."""
    if not pid.isdigit() or int(pid) == os.getpid():
        return False
    try:
        os.kill(int(pid), 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def review_run(
    run_dir: Path, times: list[float] | None = None, views: list[str] | None = None
) -> Review:
    t_start = time.perf_counter()
    run_dir = Path(run_dir)
    try:
        summary = json.loads((run_dir / "summary.json").read_text())
        if summary.get("files"):  # a run that kept summary.json alone (bench run --keep-files)
            raise ReviewError(f"{run_dir}: no recording to view: {summary['files']}")
        rrd = run_dir / summary["recording"]
        if not rrd.is_file():
            raise FileNotFoundError(f"no recording {summary['recording']}")
    except (FileNotFoundError, KeyError, json.JSONDecodeError) as exc:
        raise ReviewError(
            f"{run_dir}: not a run folder with summary.json and its .rrd ({exc})"
        ) from None
    duration = float(summary.get("duration_s", 0.0))
    outside = [t for t in (times or []) if not 0.0 <= t <= duration]
    if outside:
        raise ReviewError(
            f"--at {' '.join(f'{t:g}' for t in outside)}: outside the run (0 to {duration:g} s)"
        )
    expect = summary.get("review", {})
    rev = Review(run_dir, picture_times(times) if times else default_times(summary))
    record = carried_record(run_dir, expect)
    if isinstance(record, str):
        rev.failures.append(record)
    elif record is None:
        rev.notes.append(
            "the folder keeps no per-cycle record of the carried frame: the 3D "
            "view's poses are not compared"
        )
    final = run_dir / VIEWS_FOLDER
    with fresh_folder(final) as out, headless_viewer(rrd) as client:
        state = client.get_state()
        by_name = {v.name: v for v in state.views}
        for name in expect.get("views", []):
            if name not in by_name:
                rev.failures.append(f"view {name!r} is missing (views: {sorted(by_name)})")
        for v in state.views:
            for r in v.reports:
                rev.failures.append(f"view {v.name!r} reports {r.severity}: {r.summary}")
        _check_timeline(state, summary, rev)
        unknown = [n for n in views or [] if n not in by_name]
        if unknown:
            raise ReviewError(
                f"--views {' '.join(unknown)}: no such view; the recording has "
                f"{', '.join(repr(n) for n in sorted(by_name))}"
            )
        wanted = [by_name[n] for n in views] if views else list(state.views)
        _pictures(client, state, wanted, out, rev, record if not isinstance(record, str) else None)
        _check_end_pose(client, summary, expect, rev)
        rev.seconds = time.perf_counter() - t_start
        (out / "review.json").write_text(
            json.dumps(
                {
                    "times": rev.times,
                    "failures": rev.failures,
                    "notes": rev.notes,
                    "end_pose_error_m": rev.end_pose_error,
                    "pose_error_m": {f"{t:.3f}": e for t, e in rev.pose_errors.items()},
                    "pose_tolerance_m": POSE_TOLERANCE,
                    "pictures": [p.name for p in rev.pictures],
                    "seconds": rev.seconds,
                },
                indent=2,
            )
            + "\n"
        )
    rev.pictures = [final / p.name for p in rev.pictures]
    return rev


def _pictures(client, state, wanted, out: Path, rev: Review, record) -> None:
    """The window at every time (legends off: its panels are too small for them), its carried
    frame compared with the record; then each wanted view alone (maximized) at every time, with
    its title and, for a time series, its y axis's quantity and unit. Titling and writing a
    picture (~60 ms) runs on a thread while the viewer renders the next (~200 ms)."""
    series = [str(v.view_id) for v in state.views if v.view_class == "TimeSeries"]
    run = f"{rev.run_dir.parent.name}/{rev.run_dir.name}"
    height = int(0.8 * int(WINDOW.split("x")[1]))  # a view alone fills most of the window
    with ThreadPoolExecutor(max_workers=1) as pool:
        writes = []

        def keep(png: bytes, name: str, title: str, label: str | None = None) -> None:
            path = out / name
            writes.append(pool.submit(lambda: path.write_bytes(titled(png, title, label))))
            rev.pictures.append(path)

        picture_mode(client)
        show_legends(client, series, False)
        for t in rev.times:
            client.set_time(TIMELINE, duration=float(t), play_state="paused")
            if record is not None:
                _check_pose(client, record, t, rev)
            keep(client.take_screenshot(), f"window_{stem(t)}.png", f"{run}   t = {t:.3f} s")
        show_legends(client, series, True)
        for v in wanted:
            maximize(client, str(v.view_id))
            name = slug(v.name) or slug(v.view_class)  # a heuristic view's name may be "/"
            label = v.name if v.view_class == "TimeSeries" else None
            for t in rev.times:
                client.set_time(TIMELINE, duration=float(t), play_state="paused")
                png = client.take_screenshot(v.view_id)
                if _png_height(png) < height:
                    rev.failures.append(
                        f"view {v.name!r} at t = {t:.3f} s: its picture is {_png_height(png)} px "
                        "high, the view was not shown alone"
                    )
                keep(png, f"{name}_{stem(t)}.png", f"{v.name}   t = {t:.3f} s   {run}", label)
        maximize(client, None)
        for w in writes:
            w.result()  # a failed write raises here


def _png_height(png: bytes) -> int:
    return int.from_bytes(png[20:24], "big")  # the IHDR chunk's height


def _check_pose(client, record: CarriedRecord, t: float, rev: Review) -> None:
    """The carried frame in the 3D view at `t` stands where the run's record has it then."""
    root, frame = record.root, record.frame
    try:
        pose = chain_pose(client.get_transform_graph(include_transforms=True), root, frame)
    except ViewerError as exc:
        rev.failures.append(f"at t = {t:.3f} s: {exc}")
        return
    want, what = record.at(t)
    err = float(np.linalg.norm(pose[:3, 3] - want))
    rev.pose_errors[t] = err
    if err > POSE_TOLERANCE:
        rev.failures.append(
            f"at t = {t:.3f} s the 3D view shows {frame!r} at {np.round(pose[:3, 3], 4).tolist()}"
            f" m, {err * 1e3:.3f} mm from {what} ({np.round(want, 4).tolist()} m)"
        )


def _check_timeline(state, summary: dict, rev: Review) -> None:
    recs = [r for r in state.recordings if any(t.name == TIMELINE for t in r.timelines)]
    if not recs:
        rev.failures.append(f"no recording has the {TIMELINE!r} timeline")
        return
    tl = next(t for t in recs[0].timelines if t.name == TIMELINE)
    start, end = tl.start / 1e9, tl.end / 1e9
    duration = float(summary.get("duration_s", end))
    if start > 0.01 or abs(end - duration) > 0.01:
        rev.failures.append(
            f"timeline spans [{start:.3f}, {end:.3f}] s, the run [0, {duration:.3f}] s"
        )


def _check_end_pose(client, summary: dict, expect: dict, rev: Review) -> None:
    """At arrival (and after), the carried frame in the 3D view stands where the plan ends."""
    goal = expect.get("planned_end_position_m")
    root, frame = expect.get("root_frame"), expect.get("carried_frame")
    if goal is None or root is None or frame is None:
        rev.failures.append(
            "summary.json has no review.planned_end_position_m / root_frame / carried_frame"
        )
        return
    client.set_time(TIMELINE, duration=float(summary["duration_s"]), play_state="paused")
    try:
        pose = chain_pose(client.get_transform_graph(include_transforms=True), root, frame)
    except ViewerError as exc:
        rev.failures.append(str(exc))
        return
    rev.end_pose_error = float(np.linalg.norm(pose[:3, 3] - np.asarray(goal, dtype=float)))
    if rev.end_pose_error > END_POSE_TOLERANCE:
        rev.failures.append(
            f"the 3D view shows {frame!r} at {np.round(pose[:3, 3], 4).tolist()} m at the end, "
            f"{rev.end_pose_error * 1e3:.2f} mm from the planned end {goal} m"
        )
