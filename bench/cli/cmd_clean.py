"""`bench clean --keep N [--root DIR]`: remove all but the newest N runs of each scenario."""

from __future__ import annotations

import argparse

from bench.cli.paths import folder


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--keep", type=int, required=True, help="runs to keep per scenario (>= 0)")
    p.add_argument(
        "--root", type=folder(), default="runs", help="where the runs are (default runs/)"
    )


def run(args: argparse.Namespace) -> int:
    from bench.cli import CliError
    from bench.run.folder import clean_runs

    try:
        gone = clean_runs(args.root, args.keep)
    except ValueError as exc:
        raise CliError(str(exc)) from None
    print(f"removed {len(gone)} folder(s) under {args.root}/")
    return 0
