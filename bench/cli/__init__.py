"""`bench` command line: one module per subcommand, each with `NAME`, `HELP`, `add_arguments`, `run`."""

from __future__ import annotations

import argparse
import importlib
import signal
import sys
from collections.abc import Sequence

# One line per subcommand; the module does the rest.
SUBCOMMANDS = [
    "bench.cli.cmd_run",
    "bench.cli.cmd_plan",
    "bench.cli.cmd_singular",
    "bench.cli.cmd_drives",
    "bench.cli.cmd_replay",
    "bench.cli.cmd_review",
    "bench.cli.cmd_campaign",
    "bench.cli.cmd_report",
    "bench.cli.cmd_replicate",
    "bench.cli.cmd_view",
    "bench.cli.cmd_scenario",
    "bench.cli.cmd_runs",
    "bench.cli.cmd_clean",
]


class CliError(Exception):
    """A user-facing failure: printed as one line, exit code 2."""


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="bench",
        description="HIL test bench for a foundry pouring robot (4-UPU ladle mechanism, 6-axis verification arm).",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for modname in SUBCOMMANDS:
        mod = importlib.import_module(modname)
        p = sub.add_parser(mod.NAME, help=mod.HELP, description=mod.HELP)
        mod.add_arguments(p)
        p.set_defaults(_run=mod.run)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the console script; returns the process exit code: a named error is one line and 2, Ctrl-C
    anywhere (imports included) is one line and 130 (a run's own handlers stop the drives first), never a
    traceback."""
    try:
        code = _dispatch(argv)
        if argv is None:  # the process's own entry, done and written: a Ctrl-C while the interpreter shuts down
            signal.signal(signal.SIGINT, signal.SIG_IGN)  # would only turn this code into death by SIGINT (-2)
            _exit_now(code)
        return code
    except KeyboardInterrupt:     # Ctrl-C outside a run's own handling (start-up, a subcommand without one)
        print("bench: interrupted (SIGINT)", file=sys.stderr)
        if argv is None:          # the process's own entry: 130 whatever CPython recorded (see _exit_130)
            _exit_130()
        return 130
    except BrokenPipeError:       # `bench ... | head`: the reader left; nothing more to say
        sys.stderr.close()
        return 0


def _exit_now(code: int) -> None:
    """End the process without the interpreter's module teardown: ~0.1 s of every command after numpy, scipy,
    PyBullet and rerun are loaded (measured: `python -c "import rerun"` spends 0.06 s after its last line),
    time a shell run otherwise pays for nothing. Everything the command wrote is closed by then (files by their
    `with`, the bus log and the recordings by their owners); the atexit handlers still run (rerun's flush,
    logging, multiprocessing), then stdout and stderr are flushed."""
    import atexit
    import os

    atexit._run_exitfuncs()
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)


def _exit_130() -> None:
    """Exit 130 now. A KeyboardInterrupt that lands inside a C extension's nested `PyRun_*` during an import
    sets CPython's "unhandled keyboard interrupt" flag even though this handler caught it, and the interpreter
    then ends by re-raising SIGINT (exit -2, measured 2 in 40 sweeps of the start-up) instead of our code."""
    import os

    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(130)


def _dispatch(argv: Sequence[str] | None) -> int:
    from scenarios import ScenarioError  # the scenario layer's one named error

    args = build_parser().parse_args(argv)
    try:
        return int(args._run(args))
    except (CliError, ScenarioError) as exc:
        print(f"bench {args.command}: {one_line(str(exc))}", file=sys.stderr)
        return 2


def one_line(text: str) -> str:
    """A message that stays one line on a terminal: control characters a user's argument may carry (a newline
    in a file name) are shown escaped."""
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in text)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
