"""A user's input file (an EDS, a DBC) read and parsed so that every failure is one named error, in
one line.

The parsers (canopen, cantools) raise whatever their grammar does and log what they skip or
overwrite; the bench names the file and the fault instead, so their loggers are silenced while they
parse (process-wide, under one lock, for the few milliseconds a parse takes).
"""

from __future__ import annotations

import logging
import threading
from collections.abc import Callable
from pathlib import Path
from typing import TypeVar

T = TypeVar("T")
_log_lock = threading.Lock()


def read_text(path: Path, kind: str, error: type[Exception]) -> str:
    """The file as UTF-8 text; a missing, unreadable or binary file is `error` naming it."""
    try:
        return path.read_bytes().decode("utf-8")
    except FileNotFoundError:
        raise error(f"{path}: no such {kind} file") from None
    except UnicodeDecodeError as exc:
        raise error(f"{path}: not a text file (byte {exc.start} is not UTF-8)") from None
    except OSError as exc:
        raise error(f"{path}: cannot be read ({exc.strerror or exc})") from None


def parse_quietly(
    path: Path, kind: str, error: type[Exception], logger: logging.Logger, parse: Callable[[], T]
) -> T:
    """`parse()` with `logger` (and its children) silenced; anything it raises is `error` naming
    the file."""
    with _log_lock:
        was = logger.level
        logger.setLevel(logging.CRITICAL + 1)
        try:
            return parse()
        except Exception as exc:  # noqa: BLE001 - whatever the parser raises on a malformed file
            detail = " ".join(str(exc).split())[:200]
            raise error(f"{path}: not a usable {kind} ({type(exc).__name__}: {detail})") from None
        finally:
            logger.setLevel(was)
