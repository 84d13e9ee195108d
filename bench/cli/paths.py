"""Path arguments of the subcommands, resolved and checked before any work starts."""

from __future__ import annotations

from pathlib import Path

from bench.cli import CliError


def bus_log_path(arg: str) -> Path:
    """A log file, or the bus.log of a run folder (a run folder, runs/<scenario>, latest)."""
    p = Path(arg)
    if p.is_file():
        return p
    if p.is_dir() or arg == "latest":
        from bench.run.folder import RunFolderError, resolve_run

        try:
            run = resolve_run(arg)
        except RunFolderError as exc:
            raise CliError(
                f"{arg}: a folder, and not a run folder; give a bus log or a CAN run's folder"
            ) from exc
        if not (run / "bus.log").is_file():
            raise CliError(
                f"{arg}: run {run.name} has no bus.log (a --driver sim run); replay needs a CAN run"
            )
        return run / "bus.log"
    raise CliError(f"{arg}: no such log")
