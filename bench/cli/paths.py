"""Path and address arguments of the subcommands, checked when the command line is parsed, before
any work starts: a missing file, a folder given for a file (or a file for a folder), a folder that
cannot be written or an address that is not one is one line naming the option, exit 2, nothing
written. The argparse `type`s below carry their kind (`PathKind`), so a test can find every such
option of every subcommand."""

from __future__ import annotations

import argparse
import os
from dataclasses import dataclass
from pathlib import Path
from urllib.parse import urlsplit

from bench.cli import CliError


@dataclass(frozen=True)
class PathKind:
    """An argparse `type` for a path (or address) of one kind; calling it checks a value."""

    kind: str  # "input file", "output folder", "output file", "folder", "address"
    what: str = "file"  # what the file is, for the message (an EDS, a campaign file, ...)

    def __call__(self, text: str) -> Path | str:
        check = {
            "input file": _input_file,
            "output folder": _output_folder,
            "output file": _output_file,
            "folder": _folder,
            "address": _address,
        }[self.kind]
        return check(text, self.what)


def _input_file(text: str, what: str) -> Path:
    p = Path(text)
    if p.is_dir():
        raise argparse.ArgumentTypeError(f"{text}: is a folder; give the {what}")
    if not p.is_file():
        raise argparse.ArgumentTypeError(f"{text}: no such {what}")
    if not os.access(p, os.R_OK):
        raise argparse.ArgumentTypeError(f"{text}: the {what} cannot be read")
    return p


def _writable_ancestor(p: Path, text: str) -> None:
    """The nearest existing folder above `p` must be a folder this process may write in."""
    up = p.parent
    while not up.exists() and up != up.parent:
        up = up.parent
    if not up.is_dir():
        raise argparse.ArgumentTypeError(f"{text}: {up} is a file, so no folder can be made here")
    if not os.access(up, os.W_OK | os.X_OK):
        raise argparse.ArgumentTypeError(f"{text}: {up} cannot be written")


def _output_folder(text: str, what: str) -> Path:
    p = Path(text)
    if p.exists() and not p.is_dir():
        raise argparse.ArgumentTypeError(f"{text}: is a file; give a folder")
    if p.is_dir():
        if not os.access(p, os.W_OK | os.X_OK):
            raise argparse.ArgumentTypeError(f"{text}: the folder cannot be written")
        return p
    _writable_ancestor(p, text)
    return p


def _output_file(text: str, what: str) -> Path:
    p = Path(text)
    if p.is_dir():
        raise argparse.ArgumentTypeError(f"{text}: is a folder; give a file name for the {what}")
    if not p.parent.is_dir():
        raise argparse.ArgumentTypeError(f"{text}: its folder {p.parent} does not exist")
    if not os.access(p.parent, os.W_OK | os.X_OK) or (p.exists() and not os.access(p, os.W_OK)):
        raise argparse.ArgumentTypeError(f"{text}: cannot be written")
    return p


def _folder(text: str, what: str) -> Path:
    """A folder that is read (it may not exist yet: then there is nothing in it)."""
    p = Path(text)
    if p.exists() and not p.is_dir():
        raise argparse.ArgumentTypeError(f"{text}: is a file; give a folder")
    return p


def _address(text: str, what: str) -> str:
    """tcp://HOST:PORT or tls://HOST:PORT (what Dask and the bench's servers take), or inproc://."""
    parts = urlsplit(text)
    if parts.scheme == "inproc" and parts.netloc:  # Dask's in-process transport
        return text
    try:
        port = parts.port
    except ValueError:
        port = None
    if parts.scheme not in ("tcp", "tls") or not parts.hostname or port is None or not 0 < port:
        raise argparse.ArgumentTypeError(f"{text}: must be an address such as tcp://10.0.0.5:8786")
    return text


def input_file(what: str = "file") -> PathKind:
    return PathKind("input file", what)


def output_folder() -> PathKind:
    return PathKind("output folder", "folder")


def output_file(what: str = "file") -> PathKind:
    return PathKind("output file", what)


def folder() -> PathKind:
    return PathKind("folder", "folder")


def address() -> PathKind:
    return PathKind("address", "address")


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
