"""`bench report [RUN_DIR ...]`: print a table of one run or compare several."""

from __future__ import annotations

import argparse

from bench.cli import CliError
from bench.cli.paths import folder


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "run_dirs",
        nargs="*",
        help="run folders, files inside them, runs/<scenario> (its latest run) or "
        "latest (default: latest)",
    )
    p.add_argument(
        "--root", type=folder(), default="runs", help="where 'latest' is looked up (default runs/)"
    )


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from bench.campaign.engine import ROWS

    if len(args.run_dirs) == 1 and (Path(args.run_dirs[0]) / ROWS).is_file():
        return _campaign(Path(args.run_dirs[0]))
    return _runs(args)


def _campaign(folder) -> int:
    """A campaign folder: pass/fail counts, the worst runs per gate, the table and the gates'
    plot redrawn."""
    from bench.campaign.engine import read_rows
    from bench.campaign.results import worst_text, write_report
    from bench.campaign.spec import CampaignError, load_campaign

    rows = read_rows(folder)
    if not rows:
        raise CliError(f"{folder}: a campaign folder without a finished row")
    try:
        axes = load_campaign(folder / "campaign.toml").axes
    except CampaignError:  # the copy is gone or unreadable
        axes = {
            k: [r["values"][k] for r in rows] for k in rows[0]["values"]
        }  # the rows' own values
    summary, files = write_report(rows, axes, folder)
    print(worst_text(summary))
    print(f"wrote {', '.join(map(str, files))}")
    return 0


def _runs(args: argparse.Namespace) -> int:
    from bench.review.report_table import ReportError, load_summary, render
    from bench.run.folder import RunFolderError, resolve_run

    try:
        dirs = [resolve_run(d, args.root) for d in (args.run_dirs or ["latest"])]
        docs = [load_summary(d) for d in dirs]
        names = [s.get("scenario") or d.name for d, s in zip(dirs, docs, strict=True)]
        if len(set(names)) < len(names):  # the same scenario twice: name the columns by run id too
            names = [f"{n}/{d.name}" for n, d in zip(names, dirs, strict=True)]
        summaries = list(zip(names, docs, strict=True))
    except (ReportError, RunFolderError) as exc:
        raise CliError(str(exc)) from None
    print(render(summaries))
    return 0
