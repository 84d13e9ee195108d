"""The drivers' bus options as CLI flags: declared once by each backend's registry entry
(`drivers.registry.BusOption`), added to every subcommand that takes them."""

from __future__ import annotations

import argparse
from collections.abc import Iterable

from drivers.registry import bus_options


def add_bus_arguments(p: argparse.ArgumentParser, fields: Iterable[str] | None = None) -> None:
    """Every backend's bus options (or those named in `fields`), value None / False when not
    given."""
    wanted = None if fields is None else set(fields)
    for opt in bus_options().values():
        if wanted is not None and opt.field not in wanted:
            continue
        if opt.switch:
            p.add_argument(opt.flag, dest=opt.field, action="store_true", help=opt.help)
            continue
        p.add_argument(
            opt.flag,
            dest=opt.field,
            default=None,
            metavar=opt.metavar,
            choices=opt.choices,
            help=opt.help,
        )
