"""`bench view RUN_DIR`: the real rerun viewer, headless, renders a run into pictures and checks
it."""

from __future__ import annotations

import argparse

from bench.cli import CliError
from bench.cli.paths import folder


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "run_dir",
        nargs="?",
        default="latest",
        help="a run folder, a file inside one, runs/<scenario> (its latest run) or latest "
        "(default)",
    )
    p.add_argument(
        "--root", type=folder(), default="runs", help="where 'latest' is looked up (default runs/)"
    )
    p.add_argument(
        "--at",
        type=float,
        nargs="+",
        default=None,
        metavar="T",
        help="simulated times in s, to the millisecond (default: start, peak slosh, arrival, end)",
    )
    p.add_argument(
        "--views", nargs="+", default=None, help="names of the views to picture (default: all)"
    )


def run(args: argparse.Namespace) -> int:
    from bench.review.checks import ReviewError, review_run
    from bench.review.viewer import ViewerError
    from bench.run.folder import RunFolderError, resolve_run

    try:
        run_dir = resolve_run(args.run_dir, args.root)
        rev = review_run(run_dir, args.at, args.views)
    except (RunFolderError, ReviewError, ViewerError, KeyError) as exc:
        raise CliError(str(exc)) from None
    print(
        f"{len(rev.pictures)} pictures at t = {', '.join(f'{t:g}' for t in rev.times)} s in "
        f"{run_dir}/views/ ({rev.seconds:.1f} s)"
    )
    if rev.pose_errors:
        from bench.review.checks import POSE_TOLERANCE

        worst = max(rev.pose_errors.values())
        print(
            f"carried frame in the 3D view: at most {worst * 1e6:.3f} um from the run's record "
            f"at the picture times (tolerance {POSE_TOLERANCE * 1e6:g} um)"
        )
    if rev.end_pose_error is not None:
        print(f"carried frame at the end: {rev.end_pose_error * 1e3:.3f} mm from the planned end")
    for n in rev.notes:
        print(f"note: {n}")
    if rev.failures:
        for f in rev.failures:
            print(f"FAIL: {f}")
        return 1
    print("review: every check passed")
    return 0
