"""The replication report: every module's checks against the paper, gathered into one table.

A check is a module in `bench.replication.checks` that defines `entries() -> list[Entry]`; it is
found by discovery, so adding a check is adding one file. Every entry states its pin (how far its
computed value may move) where it is defined; `golden.py` keeps the accepted values. See
`registry.py`.
"""

from bench.replication.registry import (
    Entry,
    Pin,
    collect,
    compare,
    count,
    cpu_time,
    exact,
    given,
    seeded,
    solver,
)

__all__ = [
    "Entry",
    "Pin",
    "collect",
    "compare",
    "count",
    "cpu_time",
    "exact",
    "given",
    "seeded",
    "solver",
]
