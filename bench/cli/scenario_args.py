"""The scenario options every subcommand that loads a scenario takes: `--set SECTION.KEY=VALUE`
and `--speed-scale S` (the same as `--set bench.speed_scale=S`), turned into one list of
overrides so the scenario's one validator checks them (a bad value names the key and its range)."""

from __future__ import annotations

import argparse

from bench.cli import CliError


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--set",
        dest="overrides",
        action="append",
        default=[],
        metavar="SECTION.KEY=VALUE",
        help="override a scenario key, validated as the file is (e.g. container.fill_depth=60mm, "
        "timing.method=min_time); `bench scenario keys` lists them",
    )
    p.add_argument(
        "--speed-scale",
        type=float,
        default=None,
        metavar="S",
        help="run the planned motion at S (0.01..1) of its speed, path unchanged: velocities x S, "
        "accelerations x S^2 (= --set bench.speed_scale=S); for a first run on real drives",
    )


def overrides(args: argparse.Namespace) -> list[str]:
    """The --set list, with --speed-scale as one more; both for the same key is refused."""
    out = list(args.overrides)
    if args.speed_scale is not None:
        if any(o.split("=", 1)[0].strip() == "bench.speed_scale" for o in out):
            raise CliError("--speed-scale and --set bench.speed_scale: give one of them")
        out.append(f"bench.speed_scale={args.speed_scale!r}")
    return out


def given(args: argparse.Namespace) -> bool:
    return bool(args.overrides) or args.speed_scale is not None
