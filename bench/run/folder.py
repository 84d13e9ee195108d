"""A run folder written whole: files go into a hidden staging folder and move into runs/<scenario>/ only when
every one of them was written, so an error while writing leaves no half-written run behind."""

from __future__ import annotations

import shutil
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path


@contextmanager
def staged_run_folder(out_root: Path, name: str) -> Iterator[tuple[Path, str]]:
    """Yields (staging folder, UTC stamp for the recording's name); on success the files land in out_root/name."""
    stamp = time.strftime("%Y%m%dT%H%M%SZ", time.gmtime())
    stage = Path(out_root) / f".staging-{name}-{stamp}"
    if stage.exists():
        shutil.rmtree(stage)
    stage.mkdir(parents=True)
    try:
        yield stage, stamp
        run_dir = Path(out_root) / name
        run_dir.mkdir(parents=True, exist_ok=True)
        for f in stage.iterdir():
            shutil.move(str(f), run_dir / f.name)
    finally:
        shutil.rmtree(stage, ignore_errors=True)
