"""`bench runs [--root DIR]`: every run folder under runs/, one line each (scenario, run id,
driver, verdict)."""

from __future__ import annotations

import argparse

from bench.cli.paths import folder


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--root", type=folder(), default="runs", help="where the runs are (default runs/)"
    )


def run(args: argparse.Namespace) -> int:
    from bench.run.folder import list_runs

    entries = list_runs(args.root)
    if not entries:
        print(f"no runs under {args.root}/")
        return 0
    print(f"{'scenario':<20} {'run id':<30} {'driver':<6} {'verdict':<7} {'simulated':>9}")
    for e in entries:
        s = e.summary
        print(
            f"{e.scenario:<20} {e.folder.name:<30} {s.get('driver', '?'):<6} {e.verdict:<7} "
            f"{s.get('duration_s', 0.0):8.2f}s"
        )
    return 0
