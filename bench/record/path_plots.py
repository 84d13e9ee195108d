"""Figures of the path planner: paths in the XZ plane (the paper's Fig. 8) and tilt against z and
x (Figs. 9-10). Axes in mm and degrees: the plots are an edge of the program."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path as FsPath

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np  # noqa: E402

from bench.record.plot_common import legend_below  # noqa: E402
from planner.path.curve import Path  # noqa: E402
from planner.path.layout import DEG, MM, PathCase  # noqa: E402


def plot_paths(
    case: PathCase,
    paths: Sequence[tuple[str, Path]],
    out: FsPath,
    reference: np.ndarray | None = None,
) -> FsPath:
    """Fig. 8 analogue: each labelled path, the straight line, the safety arc around the cup, the
    optimum."""
    fig, ax = plt.subplots(figsize=(6, 6))
    a, b = case.start_xz / MM, case.goal_xz / MM
    ax.plot([a[0], b[0]], [a[1], b[1]], "k:", lw=1, label="straight")
    corner = case.cup.vertices[0] / MM
    ang = np.linspace(np.pi / 2, 1.1 * np.pi, 400)
    ax.plot(
        corner[0] + case.r / MM * np.cos(ang),
        corner[1] + case.r / MM * np.sin(ang),
        "r-",
        lw=0.8,
        label=f"r = {case.r / MM:.0f} mm from the cup rim",
    )
    if reference is not None:
        ax.plot(
            reference[:, 0] / MM,
            reference[:, 1] / MM,
            "k--",
            lw=1,
            label="certified optimum (delta=1)",
        )
    for label, p in paths:
        ax.plot(p.xz[:, 0] / MM, p.xz[:, 1] / MM, lw=1.2, label=label)
    pad = 15
    ax.set_xlim(min(a[0], b[0]) - pad, max(a[0], b[0]) + pad)
    ax.set_ylim(min(a[1], b[1]) - pad, max(a[1], b[1]) + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("ox (mm)")
    ax.set_ylabel("oz (mm)")
    ax.set_title(f"Planned paths, case '{case.name}'")
    legend_below(ax)
    fig.tight_layout()
    fig.savefig(out, dpi=120, bbox_inches="tight")
    plt.close(fig)
    return out


def plot_tilt(
    case: PathCase, paths: Sequence[tuple[str, Path]], out: FsPath, axis: str = "z"
) -> FsPath:
    """Figs. 9-10 analogue: tilt gamma against oz (axis='z') or ox (axis='x')."""
    if axis not in ("x", "z"):
        raise ValueError(f"axis = {axis!r}: must be 'x' or 'z'")
    k = 1 if axis == "z" else 0
    fig, ax = plt.subplots(figsize=(6, 4))
    for label, p in paths:
        ax.plot(p.xz[:, k] / MM, p.tilt / DEG, lw=1.2, label=label)
    ax.axhline(case.gamma0 / DEG, color="k", ls=":", lw=0.8, label="gamma0")
    ax.set_xlabel(f"o{axis} (mm)")
    ax.set_ylabel("tilt gamma (deg)")
    ax.set_title(f"Tilt against {axis}, case '{case.name}'")
    legend_below(ax)
    fig.tight_layout()
    fig.savefig(out, dpi=120, bbox_inches="tight")
    plt.close(fig)
    return out
