"""`bench physics compare SCENARIO`: the scenario through both physics engines, one table of how
far the plant's figures depend on the engine (bench/review/physics_compare.py)."""

from __future__ import annotations

import argparse
import json

from bench.cli import CliError, scenario_args
from bench.cli.paths import output_file


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("what", choices=["compare"], help="compare: the same run in every engine")
    p.add_argument("scenario", nargs="?", default="water_tank", help="scenario name or .toml path")
    p.add_argument(
        "--set",
        dest="overrides",
        action="append",
        default=[],
        metavar="SECTION.KEY=VALUE",
        help="override a scenario key (as bench run)",
    )
    p.add_argument(
        "--json",
        type=output_file("comparison JSON"),
        default=None,
        help="also write the rows as JSON here",
    )


def run(args: argparse.Namespace) -> int:
    from bench.review.physics_compare import compare, table
    from drivers.base import DriverError
    from robots.errors import KinematicsError

    if any(o.split("=", 1)[0].strip() == "bench.physics" for o in args.overrides):
        raise CliError("--set bench.physics: the comparison runs every engine itself")
    try:
        rows, walls = compare(args.scenario, args.overrides)
    except (KinematicsError, DriverError, ValueError) as exc:
        raise CliError(str(exc)) from None
    print(table(rows, walls))
    if args.json is not None:
        args.json.write_text(
            json.dumps(
                {
                    "scenario": args.scenario,
                    "loop_wall_time_s": walls,
                    "rows": [r.as_dict() for r in rows],
                },
                indent=2,
            )
            + "\n"
        )
    return 0 if all(r.within for r in rows) else 1


__all__ = ["add_arguments", "run", "scenario_args"]
