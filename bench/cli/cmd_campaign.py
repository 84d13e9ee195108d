"""`bench campaign CAMPAIGN.toml`: every combination of the campaign's axes as an ordinary run, on
Dask.

Exit 0: every run passed its gates; 1: a run failed or raised (its row says why); 130:
interrupted by Ctrl-C (every finished row kept; run the same command again to finish the
campaign); 2: the campaign cannot run."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from bench.cli import CliError
from bench.cli.paths import address, input_file, output_file, output_folder


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "campaign",
        type=input_file("campaign file"),
        help="campaign TOML file (see campaigns/water_tank_fill.toml)",
    )
    p.add_argument(
        "--workers",
        type=int,
        default=2,
        help="local worker processes (default 2; ignored with --scheduler)",
    )
    p.add_argument(
        "--scheduler",
        type=address(),
        default=None,
        metavar="tcp://HOST:PORT",
        help="a running Dask scheduler to submit to instead of a local cluster",
    )
    p.add_argument(
        "--out",
        type=output_folder(),
        default="runs/campaigns",
        help="root of campaign folders (default runs/campaigns/)",
    )
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument(
        "--dashboard",
        action="store_true",
        help="print the link to the scheduler's Dask dashboard (a local cluster serves one only "
        "then, on a random port of 127.0.0.1; it needs bokeh)",
    )
    p.add_argument(
        "--junit",
        type=output_file("JUnit XML report"),
        default=None,
        metavar="FILE",
        help="also write the points as JUnit XML for CI: a testcase per point (not on exit 2)",
    )


def _print_dashboard(addresses: dict[str, list[str]]) -> None:
    """The link as the campaign starts (a local cluster's port is random)."""
    import importlib.util

    note = "" if importlib.util.find_spec("bokeh") else " (bokeh is not installed: no plots there)"
    print(f"dashboard: {addresses['dashboard'][0]}{note}", flush=True)


def run(args: argparse.Namespace) -> int:
    from bench.campaign.engine import run_campaign
    from bench.campaign.results import summarise, worst_text, write_report
    from bench.campaign.spec import CampaignError, load_campaign

    if args.workers < 1:
        raise CliError(f"--workers {args.workers}: must be >= 1")
    if args.scheduler is not None and not args.scheduler.startswith(
        ("tcp://", "tls://", "inproc://")
    ):
        raise CliError(
            f"--scheduler {args.scheduler}: must be an address such as tcp://10.0.0.5:8786"
        )
    try:
        campaign = load_campaign(args.campaign)
        folder = Path(args.out) / campaign.name
        result = run_campaign(
            campaign,
            folder,
            workers=args.workers,
            scheduler=args.scheduler,
            progress=not args.no_progress,
            dashboard=args.dashboard,
            on_start=_print_dashboard if args.dashboard else None,
        )
    except CampaignError as exc:
        raise CliError(str(exc)) from None
    if result.interrupted:  # no table or plot (matplotlib's import alone is a second): one line
        summary, files = summarise(result.rows), []
    else:
        summary, files = write_report(result.rows, campaign.axes, folder)
    doc = {
        "campaign": campaign.name,
        "file": str(campaign.file),
        "points": len(campaign.points),
        "ran": result.ran,
        "cached": result.cached,
        "interrupted": result.interrupted,
        "wall_s": result.wall_s,
        "workers": None if args.scheduler else args.workers,
        "scheduler": args.scheduler or "local",
        "summary": summary,
    }
    if folder.is_dir():  # (a Ctrl-C while the cluster started: nothing was written)
        (folder / "summary.json").write_text(json.dumps(doc, indent=2, default=str) + "\n")
    if args.junit is not None:
        from bench.run.junit import write_campaign

        write_campaign(args.junit, campaign, result)
    if result.interrupted:
        kept = (
            f"{len(result.rows)} of {len(campaign.points)} rows kept in {folder / 'rows.jsonl'}"
            if folder.is_dir()
            else "before the cluster was up, nothing written"
        )
        print(
            f"bench campaign: interrupted (SIGINT): {kept}; run the same command to go on",
            file=sys.stderr,
        )
        return 130
    print(worst_text(summary))
    print(
        f"{result.ran} run, {result.cached} cached, {result.wall_s:.1f} s; wrote "
        f"{', '.join(map(str, files))}"
    )
    return (
        0
        if summary["fail"] == 0
        and summary["error"] == 0
        and len(result.rows) == len(campaign.points)
        else 1
    )
