"""`bench report [RUN_DIR ...]`: print a table of one run or compare several."""

from __future__ import annotations

import argparse
from pathlib import Path

from bench.cli import CliError

NAME = "report"
HELP = "print the summary table of one run, or compare several runs"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("run_dirs", nargs="*", help="run folders (default: the newest under runs/)")
    p.add_argument("--root", default="runs", help="where to look for the newest run (default runs/)")


def run(args: argparse.Namespace) -> int:
    from bench.review.report_table import ReportError, load_summary, newest_run, render

    try:
        dirs = [Path(d) for d in args.run_dirs] or [newest_run(Path(args.root))]
        names = [d.name for d in dirs]
        if len(set(names)) < len(names):   # same scenario in several roots: name the columns by root too
            names = [f"{d.parent.name}/{d.name}" for d in dirs]
        summaries = [(n, load_summary(d)) for n, d in zip(names, dirs, strict=True)]
    except ReportError as exc:
        raise CliError(str(exc)) from None
    print(render(summaries))
    return 0
