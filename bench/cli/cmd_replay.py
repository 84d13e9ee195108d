"""`bench replay LOG`: feed a recorded setpoint stream back into the simulator and report the
difference."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from bench.cli import CliError
from bench.cli.paths import bus_log_path, input_file, output_file


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "log",
        help="bus log (candump .log, .asc or .blf), or a CAN run's folder (its bus.log), "
        "runs/<scenario> or latest",
    )
    src = p.add_mutually_exclusive_group()
    src.add_argument(
        "--layout",
        type=input_file("layout JSON"),
        default=None,
        help="bus layout JSON (default: LOG's stem + .layout.json)",
    )
    src.add_argument(
        "--dbc",
        type=input_file("DBC"),
        metavar="FILE",
        default=None,
        help="read the layout from a DBC instead (one bench exported, e.g. another run's bus.dbc)",
    )
    p.add_argument(
        "--bandwidth-hz", type=float, default=30.0, help="ServoPlant bandwidth of the simulator"
    )
    p.add_argument(
        "--json",
        type=output_file("report JSON"),
        default=None,
        help="also write the report as JSON here",
    )


def run(args: argparse.Namespace) -> int:
    from drivers.can.files.dbc_import import DbcLayoutError, layout_from_dbc
    from drivers.can.pdo.layout import BusLayout
    from drivers.can.tools.replay import ReplayError, replay_log

    log = bus_log_path(args.log)
    try:
        layout = (
            BusLayout.load(args.layout)
            if args.layout
            else layout_from_dbc(args.dbc)
            if args.dbc
            else None
        )
    except DbcLayoutError as exc:  # names the file and what is missing already
        raise CliError(str(exc)) from None
    except (OSError, ValueError, KeyError) as exc:
        raise CliError(f"{args.layout or args.dbc}: {exc}") from None
    try:
        report = replay_log(log, layout, args.bandwidth_hz)
    except ReplayError as exc:
        raise CliError(str(exc)) from exc
    except (OSError, ValueError, KeyError, EOFError) as exc:
        raise CliError(
            f"{log}: not a CAN log python-can reads (candump .log, .asc, .blf, .trc), or not this "
            f"layout's bus: {type(exc).__name__}: {exc}"
        ) from exc
    print(report.table())
    if args.json:
        Path(args.json).write_text(json.dumps(report.as_dict(), indent=2) + "\n")
    return 0
