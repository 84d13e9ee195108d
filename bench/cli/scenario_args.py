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
    p.add_argument(
        "--physics",
        default=None,
        metavar="ENGINE",
        help="the physics engine of the robot's world: pybullet (default) or mujoco "
        "(= --set bench.physics=ENGINE)",
    )


#: shortcut flag -> the scenario key it sets
SHORTCUTS = {
    "speed_scale": ("--speed-scale", "bench.speed_scale"),
    "physics": ("--physics", "bench.physics"),
}


def overrides(args: argparse.Namespace) -> list[str]:
    """The --set list, with --speed-scale and --physics as more; a shortcut and --set of its key
    together are refused."""
    out = list(args.overrides)
    for dest, (flag, key) in SHORTCUTS.items():
        value = getattr(args, dest, None)
        if value is None:
            continue
        if any(o.split("=", 1)[0].strip() == key for o in out):
            raise CliError(f"{flag} and --set {key}: give one of them")
        out.append(f"{key}={value!r}" if isinstance(value, float) else f"{key}={value}")
    return out


def given(args: argparse.Namespace) -> bool:
    return bool(args.overrides) or any(getattr(args, d, None) is not None for d in SHORTCUTS)
