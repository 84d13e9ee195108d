"""`pybullet`, imported without its build-time banner: the C extension prints it on stderr at
import, which would land in every CLI run, log and `--json` consumer's stream. Import it from
here: `from robots.physics.pybullet.quiet import pb`."""

from __future__ import annotations

import ctypes
import os
import sys


def _import_quietly():
    """Import pybullet with file descriptor 2 pointed at /dev/null for the import alone (C stdio
    flushed first)."""
    if "pybullet" in sys.modules:
        return sys.modules["pybullet"]
    try:
        fd = sys.stderr.fileno()
    except (
        AttributeError,
        OSError,
        ValueError,
    ):  # no real stderr (an embedding): nothing to keep clean
        import pybullet

        return pybullet
    sys.stderr.flush()
    saved, null = os.dup(fd), os.open(os.devnull, os.O_WRONLY)
    os.dup2(null, fd)
    try:
        import pybullet

        ctypes.CDLL(None).fflush(None)
    finally:
        os.dup2(saved, fd)
        os.close(saved)
        os.close(null)
    return pybullet


pb = _import_quietly()
