"""The real rerun viewer, headless, driven as a reviewer would: load a run, move the time cursor,
take pictures of the window and of each view, and check what the views show.

The viewer renders in software Vulkan (Debian's mesa-vulkan-drivers); every viewer gets its own port
and a scratch HOME, plays nothing (a playing viewer burns CPU), and is stopped with its whole
process group on success, error or Ctrl-C (the `rerun` script starts the real binary as a child).
"""

from __future__ import annotations

import io
import os
import signal
import socket
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np
from rerun import (
    Viewer as ViewerClient,
)  # rerun >= 0.46: the scripted viewer (was experimental.ViewerClient)

WINDOW = "1600x1000"
TIMELINE = "sim_time"
BACKGROUND = (13, 13, 13)  # the viewer's dark theme behind its plots
TEXT = (225, 225, 225)
TITLE_PX = 40  # px: the band above every picture, with its title
LABEL_PX = 34  # px: the band left of a time series, with its y axis's quantity and unit
FONT_PX = 22


class ViewerError(RuntimeError):
    """The viewer did not start, load or answer; the message says which step and why."""


def free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def rerun_executable() -> str:
    exe = Path(sys.executable).parent / "rerun"
    if not exe.exists():
        raise ViewerError(f"no rerun viewer next to {sys.executable} (is rerun-sdk installed?)")
    return str(exe)


@contextmanager
def headless_viewer(rrd: Path, *, timeout: float = 60.0) -> Iterator[ViewerClient]:
    """A connected client of a headless viewer that has finished loading `rrd`; stopped on exit."""
    port = free_port()
    with tempfile.TemporaryDirectory(prefix="pourbench-viewer-") as home:
        log = Path(home) / "viewer.log"
        with open(log, "wb") as out:
            proc = subprocess.Popen(
                [
                    rerun_executable(),
                    "--headless",
                    "--port",
                    str(port),
                    "--window-size",
                    WINDOW,
                    str(rrd),
                ],
                env=dict(os.environ, HOME=home),
                stdout=out,
                stderr=subprocess.STDOUT,
                stdin=subprocess.DEVNULL,
                start_new_session=True,
            )
        try:
            client = _connect(port, proc, log, timeout)
            _wait_loaded(client, timeout)
            client.set_time(TIMELINE, play_state="paused")
            yield client
        finally:
            _stop(proc)


def _connect(port: int, proc: subprocess.Popen, log: Path, timeout: float) -> ViewerClient:
    deadline = time.monotonic() + timeout
    last: Exception | None = None
    while time.monotonic() < deadline:
        if proc.poll() is not None:
            raise ViewerError(
                f"the viewer exited with code {proc.returncode} before answering: "
                f"{log.read_text(errors='replace')[-800:]}"
            )
        try:
            client = ViewerClient.connect(f"rerun+http://127.0.0.1:{port}/proxy")
            client.get_state()
            return client
        except Exception as exc:  # the viewer is still starting: retry until the deadline
            last = exc
            time.sleep(0.2)
    raise ViewerError(
        f"the viewer did not answer on port {port} within {timeout:g} s ({last}); log: "
        f"{log.read_text(errors='replace')[-800:]}"
    )


def _wait_loaded(client: ViewerClient, timeout: float) -> None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        st = client.get_state()
        if st.recordings and not st.loading:
            return
        time.sleep(0.1)
    raise ViewerError(f"the viewer had not loaded the recording after {timeout:g} s")


def _stop(proc: subprocess.Popen) -> None:
    for sig, wait in ((signal.SIGTERM, 5.0), (signal.SIGKILL, 5.0)):
        if proc.poll() is not None:
            break
        try:
            os.killpg(proc.pid, sig)
        except ProcessLookupError:
            break
        try:
            proc.wait(timeout=wait)
        except subprocess.TimeoutExpired:
            continue


def chain_pose(graph: dict[str, Any], root: str, frame: str) -> np.ndarray:
    """root_from_frame, composed from the viewer's transform graph (parent_from_child edges)."""
    parent_of = {e["child"]: e for e in graph.get("edges", [])}
    pose = np.eye(4)
    node = frame
    seen = set()
    while node != root:
        edge = parent_of.get(node)
        if edge is None or node in seen:
            raise ViewerError(
                f"the viewer's transform graph has no path from {frame!r} to {root!r}"
            )
        seen.add(node)
        pose = np.asarray(edge["source"]["parent_from_child"], dtype=float) @ pose
        node = edge["parent"]
    return pose


def picture_mode(client: ViewerClient) -> None:
    """The viewer as `bench view` pictures it: no notices (its notification toasts off, a setting
    kept in the viewer's scratch HOME; its top panel, with the software-rasterizer badge,
    hidden) and the side panels collapsed, as the rigs' blueprints have them (a recording without
    a blueprint, e.g. a master's, gets rerun's heuristic one with them open)."""
    client.set_settings({"show_notification_toasts": False})
    client.set_blueprint(
        {
            "/top_panel": {"PanelBlueprint": {"state": "Hidden"}},
            "/blueprint_panel": {"PanelBlueprint": {"state": "Collapsed"}},
            "/selection_panel": {"PanelBlueprint": {"state": "Collapsed"}},
            "/time_panel": {"TimePanelBlueprint": {"state": "Collapsed"}},
        },
        of="recording",
        mode="partial",
    )


def show_legends(client: ViewerClient, view_ids: list[str], visible: bool) -> None:
    """Legends of these time-series views on or off: a panel of the whole window is too small
    for its legend; the view's own picture (maximized) has room for it above the data."""
    client.set_blueprint(
        {f"/view/{v}/PlotLegend": {"PlotLegend": {"visible": visible}} for v in view_ids},
        of="recording",
        mode="partial",
    )


def maximize(client: ViewerClient, view_id: str | None) -> None:
    """The view alone in the viewport (None: the layout again), as a double click on it does."""
    client.set_blueprint(
        {"/viewport": {"ViewportBlueprint": {"maximized": view_id}}},
        of="recording",
        mode="partial",
    )


def titled(png: bytes, title: str, y_label: str | None = None) -> bytes:
    """`png` below a TITLE_PX band with `title`, and with `y_label` up the left (a LABEL_PX
    band): rerun's screenshot of a view has neither its name nor an axis title."""
    from PIL import Image, ImageDraw, ImageFont

    shot = Image.open(io.BytesIO(png)).convert("RGB")
    font = ImageFont.load_default(size=FONT_PX)
    left = LABEL_PX if y_label else 0
    out = Image.new("RGB", (shot.width + left, shot.height + TITLE_PX), BACKGROUND)
    out.paste(shot, (left, TITLE_PX))
    draw = ImageDraw.Draw(out)
    draw.text((left + 8, TITLE_PX // 2), title, fill=TEXT, font=font, anchor="lm")
    if y_label:
        w = int(draw.textlength(y_label, font=font)) + 4
        label = Image.new("RGB", (w, LABEL_PX), BACKGROUND)
        ImageDraw.Draw(label).text((2, LABEL_PX // 2), y_label, fill=TEXT, font=font, anchor="lm")
        label = label.rotate(90, expand=True)
        out.paste(label, (0, TITLE_PX + max(0, (shot.height - label.height) // 2)))
    buf = io.BytesIO()
    out.save(buf, format="PNG", compress_level=1)
    return buf.getvalue()
