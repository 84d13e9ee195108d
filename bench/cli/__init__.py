"""`bench` command line: one module per subcommand, each with `add_arguments` and `run`, named in
SUBCOMMANDS."""

from __future__ import annotations

import argparse
import importlib
import signal
import sys
from collections.abc import Iterable, Sequence

#: name -> (module, one-line help). A subcommand is one module with `add_arguments` and `run`, plus
#: one line here; only the dispatched one is imported (the help lines are here, so `bench --help`
#: imports none).
SUBCOMMANDS: dict[str, tuple[str, str]] = {
    "run": (
        "bench.cli.cmd_run",
        "run a scenario headless into runs/<scenario>/<run id>/ and judge its [accept] gates",
    ),
    "plan": (
        "bench.cli.cmd_plan",
        "run the path planner (GA-IPSO) or the timing planner on a scenario and write its plots",
    ),
    "singular": (
        "bench.cli.cmd_singular",
        "write singular-region maps of the 4-UPU mechanism (like the paper's Fig. 3 and 4) under "
        "runs/singular/",
    ),
    "drives": (
        "bench.cli.cmd_drives",
        "run simulated CiA 402 drives (and the plant behind them) on a CAN channel",
    ),
    "replay": (
        "bench.cli.cmd_replay",
        "replay a recorded CAN setpoint stream in the simulator and report the difference",
    ),
    "review": (
        "bench.cli.cmd_review",
        "review a CAN log (candump .log, .asc, .blf, .trc) in rerun, beside its scenario's plan "
        "and simulated run",
    ),
    "campaign": (
        "bench.cli.cmd_campaign",
        "run a campaign of scenario variations (axes, drivers, faults) on Dask workers into one "
        "table",
    ),
    "report": (
        "bench.cli.cmd_report",
        "print the summary table of one run, or compare several runs",
    ),
    "replicate": (
        "bench.cli.cmd_replicate",
        "recompute every number the paper prints that this project can check; write "
        "runs/replication/",
    ),
    "view": (
        "bench.cli.cmd_view",
        "render a run's recording in the headless rerun viewer into RUN_DIR/views/*.png and check "
        "what it shows",
    ),
    "scenario": (
        "bench.cli.cmd_scenario",
        "print a scenario resolved with every default (show), or the schema of every key (keys)",
    ),
    "runs": (
        "bench.cli.cmd_runs",
        "list the run folders under runs/ (scenario, run id, driver, verdict, simulated time)",
    ),
    "physics": (
        "bench.cli.cmd_physics",
        "compare a scenario's run in every physics engine (PyBullet, MuJoCo): one table of the "
        "differences and the tolerances they are held to",
    ),
    "clean": (
        "bench.cli.cmd_clean",
        "remove all but the newest N runs of each scenario under runs/",
    ),
}


class _OneLineParser(argparse.ArgumentParser):
    """argparse's errors in one line (the command and what is wrong), exit 2, like every other
    refusal of the bench; `--help` still prints the usage."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(2, f"{self.prog}: {one_line(message)} (see {self.prog} --help)\n")


class CliError(Exception):
    """A user-facing failure: printed as one line, exit code 2."""


def build_parser(commands: Iterable[str] | None = None) -> argparse.ArgumentParser:
    """The parser with the arguments of `commands` (None: every subcommand's), importing only
    their modules."""
    wanted = set(SUBCOMMANDS) if commands is None else set(commands)
    parser = _OneLineParser(
        prog="bench",
        description="HIL test bench for a foundry pouring robot (4-UPU ladle mechanism, 6-axis "
        "verification arm, linear stage).",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name, (modname, text) in SUBCOMMANDS.items():
        p = sub.add_parser(name, help=text, description=text)
        if name in wanted:
            mod = importlib.import_module(modname)
            mod.add_arguments(p)
            p.set_defaults(_run=mod.run)
    return parser


def _command(argv: Sequence[str]) -> list[str]:
    """The subcommand named on the command line (its first word that is not an option), if any."""
    first = next((a for a in argv if not a.startswith("-")), None)
    return [first] if first in SUBCOMMANDS else []


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the console script; returns the process exit code: a named error is one
    line and 2, Ctrl-C anywhere (imports included) is one line and 130 (a run's own handlers stop
    the drives first), never a traceback."""
    try:
        code = _dispatch(argv)
        if (
            argv is None
        ):  # the process's own entry, done and written: a Ctrl-C while the interpreter shuts down
            signal.signal(
                signal.SIGINT, signal.SIG_IGN
            )  # would only turn this code into death by SIGINT (-2)
            _exit_now(code)
        return code
    except (
        KeyboardInterrupt
    ):  # Ctrl-C outside a run's own handling (start-up, a subcommand without one)
        print("bench: interrupted (SIGINT)", file=sys.stderr)
        if argv is None:  # the process's own entry: 130 whatever CPython recorded (see _exit_130)
            _exit_130()
        return 130
    except BrokenPipeError:  # `bench ... | head`: the reader left; nothing more to say
        sys.stderr.close()
        return 0


def _exit_now(code: int) -> None:
    """End the process without the interpreter's module teardown: ~0.1 s of every command after
    numpy, scipy, PyBullet and rerun are loaded (measured: `python -c "import rerun"` spends 0.06
    s after its last line), time a shell run otherwise pays for nothing. Everything the command
    wrote is closed by then (files by their `with`, the bus log and the recordings by their
    owners); the atexit handlers still run (rerun's flush, logging, multiprocessing), then stdout
    and stderr are flushed."""
    import atexit
    import os

    atexit._run_exitfuncs()
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)


def _exit_130() -> None:
    """Exit 130 now. A KeyboardInterrupt that lands inside a C extension's nested `PyRun_*`
    during an import sets CPython's "unhandled keyboard interrupt" flag even though this handler
    caught it, and the interpreter then ends by re-raising SIGINT (exit -2, measured 2 in 40
    sweeps of the start-up) instead of our code."""
    import os

    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(130)


def _dispatch(argv: Sequence[str] | None) -> int:
    from scenarios import ScenarioError  # the scenario layer's one named error

    words = sys.argv[1:] if argv is None else list(argv)
    try:
        args = build_parser(_command(words)).parse_args(words)
    except SystemExit as exc:  # argparse: --help (0) or its one-line error (2), already printed
        return int(exc.code or 0)
    try:
        return int(args._run(args))
    except (CliError, ScenarioError) as exc:
        print(f"bench {args.command}: {one_line(str(exc))}", file=sys.stderr)
        return 2
    except OSError as exc:  # a path that could not be read or written after the checks passed
        what = (f"{exc.filename}: " if exc.filename else "") + (exc.strerror or str(exc))
        print(f"bench {args.command}: {one_line(what)}", file=sys.stderr)
        return 2


def one_line(text: str) -> str:
    """A message that stays one line on a terminal: control characters a user's argument may
    carry (a newline in a file name) are shown escaped."""
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in text)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
