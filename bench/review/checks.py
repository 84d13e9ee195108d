"""`bench view`'s reviewer: pictures of a run at chosen times and the checks a person would make.

What a run expects of its recording is in its summary.json under "review": the root and carried
frames, the views that must exist, the planned end position of the carried frame. Failures are
collected and named.
"""

from __future__ import annotations

import json
import re
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from bench.review.viewer import TIMELINE, ViewerError, chain_pose, headless_viewer

END_POSE_TOLERANCE = 1e-3  # m: the viewer works in float32; the run's own tracking error is ~1e-5 m


class ReviewError(RuntimeError):
    """The recording does not show what the bench means it to show; the message lists every
    failure."""


@dataclass
class Review:
    run_dir: Path
    times: list[float]
    pictures: list[Path] = field(default_factory=list)
    failures: list[str] = field(default_factory=list)
    end_pose_error: float | None = None
    seconds: float = 0.0


def slug(name: str) -> str:
    return re.sub(r"[^a-z0-9]+", "_", name.lower()).strip("_")


def default_times(summary: dict) -> list[float]:
    """Start, peak slosh, arrival, end (simulated seconds), in order, without duplicates."""
    cand = [
        0.0,
        summary.get("peak_slosh_time_s"),
        summary.get("arrival_s"),
        summary.get("duration_s"),
    ]
    return sorted({round(float(t), 3) for t in cand if t is not None})


def review_run(
    run_dir: Path, times: list[float] | None = None, views: list[str] | None = None
) -> Review:
    t_start = time.perf_counter()
    run_dir = Path(run_dir)
    try:
        summary = json.loads((run_dir / "summary.json").read_text())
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
    rev = Review(run_dir, times if times else default_times(summary))
    out = run_dir / "views"
    out.mkdir(exist_ok=True)
    with headless_viewer(rrd) as client:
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
        for t in rev.times:
            client.set_time(TIMELINE, duration=float(t), play_state="paused")
            stem = f"t{t:06.2f}s"
            path = out / f"window_{stem}.png"
            path.write_bytes(client.take_screenshot())
            rev.pictures.append(path)
            for v in wanted:
                p = out / f"{slug(v.name)}_{stem}.png"
                p.write_bytes(client.take_screenshot(v.view_id))
                rev.pictures.append(p)
        _check_end_pose(client, summary, expect, rev)
    rev.seconds = time.perf_counter() - t_start
    (out / "review.json").write_text(
        json.dumps(
            {
                "times": rev.times,
                "failures": rev.failures,
                "end_pose_error_m": rev.end_pose_error,
                "pictures": [p.name for p in rev.pictures],
                "seconds": rev.seconds,
            },
            indent=2,
        )
        + "\n"
    )
    return rev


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
