"""`bench replay LOG`: feed a recorded setpoint stream back into the simulator and report the difference."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from bench.cli import CliError

NAME = "replay"
HELP = "replay a recorded CAN setpoint stream in the simulator and report the difference"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("log", help="bus log (candump .log, .asc or .blf)")
    src = p.add_mutually_exclusive_group()
    src.add_argument("--layout", default=None, help="bus layout JSON (default: LOG's stem + .layout.json)")
    src.add_argument("--dbc", metavar="FILE", default=None,
                     help="read the layout from a DBC instead (one bench exported, e.g. another run's bus.dbc)")
    p.add_argument("--bandwidth-hz", type=float, default=30.0, help="ServoPlant bandwidth of the simulator")
    p.add_argument("--json", default=None, help="also write the report as JSON here")


def run(args: argparse.Namespace) -> int:
    from drivers.can.layout import BusLayout
    from drivers.dbc_import import layout_from_dbc
    from drivers.replay import ReplayError, replay_log

    if not Path(args.log).exists():
        raise CliError(f"{args.log}: no such log")
    try:
        layout = BusLayout.load(args.layout) if args.layout else layout_from_dbc(args.dbc) if args.dbc else None
        report = replay_log(args.log, layout, args.bandwidth_hz)
    except ReplayError as exc:
        raise CliError(str(exc)) from exc
    except (OSError, ValueError, KeyError) as exc:
        raise CliError(f"{args.log}: {exc}") from exc
    print(report.table())
    if args.json:
        Path(args.json).write_text(json.dumps(report.as_dict(), indent=2) + "\n")
    return 0
