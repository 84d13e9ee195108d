"""A CAN log read whole, with what could not be read named: a capture cut short is a common thing to
bring back.

python-can's readers (candump .log, .asc, .blf, .trc, .csv) stop with an exception at a cut record,
or (BLF, compressed containers) silently at the last whole container. Both end in
`LogFrames.truncated` naming what was read; a file with no readable frame at all is a
`LogReadError`.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import can

FORMATS = (".log", ".asc", ".blf", ".trc", ".csv")


class LogReadError(ValueError):
    """Not a CAN log python-can reads, or one without a single frame; names the file and why."""


@dataclass(frozen=True)
class LogFrames:
    path: Path
    frames: list[can.Message]
    truncated: str | None  # why the reading stopped early, or None: the whole file was read


def read_frames(path: str | Path) -> LogFrames:
    path = Path(path)
    if not path.is_file():
        raise LogReadError(f"{path}: no such file")
    if path.suffix.lower() not in FORMATS:
        raise LogReadError(
            f"{path}: unknown log format {path.suffix!r} (python-can reads {', '.join(FORMATS)})"
        )
    frames: list[can.Message] = []
    stopped = None
    try:
        reader = can.LogReader(str(path))
        for msg in reader:
            frames.append(msg)
    except Exception as exc:  # noqa: BLE001 - every reader raises its own kinds (ValueError, struct.error, ...)
        stopped = f"{type(exc).__name__}: {exc}"
    truncated = None
    if (
        frames
        and stopped is None
        and path.suffix.lower() != ".blf"
        and not _ends_with_newline(path)
    ):
        frames.pop()  # a text record cut inside its line may still parse, with its data cut short
        truncated = (
            "the last line has no end (the capture was cut): its frame is dropped, "
            f"{len(frames)} read"
        )
    if not frames:
        why = stopped or "the file holds no CAN frame"
        raise LogReadError(f"{path}: not a CAN log python-can reads as {path.suffix} ({why})")
    if stopped is not None:
        truncated = (
            f"reading stopped at an unreadable record after {len(frames)} frames ({stopped})"
        )
    elif path.suffix.lower() == ".blf":
        truncated = _blf_short(path, len(frames))
    elif path.suffix.lower() == ".asc":
        truncated = truncated or _asc_short(path, len(frames))
    return LogFrames(path, frames, truncated)


def _ends_with_newline(path: Path) -> bool:
    with path.open("rb") as f:
        f.seek(-1, 2)
        return f.read(1) == b"\n"


def _blf_short(path: Path, n: int) -> str | None:
    """A BLF header states the file size and the number of objects; a cut file has fewer."""
    header = can.BLFReader(str(path))
    try:
        size, count = header.file_size, header.object_count
    finally:
        header.stop()
    actual = path.stat().st_size
    if actual < size or n < count:
        return (
            f"the BLF header promises {count} objects in {size} bytes; the file has {n} "
            f"frames in {actual} bytes"
        )
    return None


def _asc_short(path: Path, n: int) -> str | None:
    """A whole ASC file ends with 'End TriggerBlock'."""
    with path.open("rb") as f:
        f.seek(max(0, path.stat().st_size - 256))
        tail = f.read().decode("latin-1").strip().splitlines()
    if not tail or tail[-1].strip() != "End TriggerBlock":
        return f"the ASC file has no closing 'End TriggerBlock' line: cut after {n} frames"
    return None
