"""PNG maps of the 4-UPU singular regions like the paper's Fig. 3 (ox, oz, gamma) and Fig. 4 (XZ
projection).

Drawn for the model (robots/upu/singularity.py) and for the paper's eq. 7 read with n = f, plus a
wider XZ map that shows where the model's singular sets actually lie relative to the workspace. mm
and degrees only here.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from robots.upu.geometry import WORKSPACE  # noqa: E402
from robots.upu.paper_eq7 import paper_efg_margin  # noqa: E402
from robots.upu.singularity import actuation_sine, constraint_sine, singularity_margin  # noqa: E402
from robots.upu.survey import survey, workspace_grid  # noqa: E402

Margin = Callable[[np.ndarray, np.ndarray, np.ndarray], np.ndarray]
MODELS: dict[str, tuple[str, Margin]] = {
    "model": ("model (screw theory): min(|s_act|, |s_con|)", singularity_margin),
    "paper_eq7": ("paper eq. 7, n = f: min(|E|, |F|)/sqrt(H), |G|/|(ox,oz)|", paper_efg_margin),
}


def _fig3(path: Path, title: str, margin: Margin, n: int, band: float) -> None:
    ox, oz, g = workspace_grid(n)
    m = margin(ox, oz, g)
    fig = plt.figure(figsize=(7, 6))
    ax = fig.add_subplot(projection="3d")
    step = max(n // 15, 1)
    sub = (slice(None, None, step),) * 3
    sc = ax.scatter(
        ox[sub] * 1e3,
        oz[sub] * 1e3,
        np.degrees(g[sub]),
        c=m[sub],
        cmap="viridis",
        s=4,
        alpha=0.25,
        vmin=0,
        vmax=1,
    )
    inside = m < band
    if inside.any():
        ax.scatter(
            ox[inside] * 1e3,
            oz[inside] * 1e3,
            np.degrees(g[inside]),
            c="red",
            s=2,
            label=f"margin < {band}",
        )
        ax.legend(loc="upper left")
    ax.set_xlabel("ox [mm]")
    ax.set_ylabel("oz [mm]")
    ax.set_zlabel("gamma [deg]")
    ax.set_title(
        f"{title}\n{100 * inside.mean():.2f} % of the workspace within band {band} "
        f"(min margin {m.min():.3f})",
        fontsize=9,
    )
    fig.colorbar(sc, ax=ax, shrink=0.6, label="normalised margin")
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _fig4(path: Path, title: str, margin: Margin, n: int, band: float) -> None:
    ox, oz, g = workspace_grid(n)
    m = margin(ox, oz, g).min(axis=2)  # worst tilt for each (ox, oz): the XZ projection of the set
    fig, ax = plt.subplots(figsize=(6, 6))
    cs = ax.contourf(
        ox[:, :, 0] * 1e3, oz[:, :, 0] * 1e3, m, levels=np.linspace(0, 1, 21), cmap="viridis"
    )
    if m.min() < band:
        ax.contourf(
            ox[:, :, 0] * 1e3, oz[:, :, 0] * 1e3, m, levels=[0, band], colors="red", alpha=0.6
        )
    ax.set_xlabel("ox [mm]")
    ax.set_ylabel("oz [mm]")
    ax.set_title(
        f"{title}\nXZ projection: min over gamma in [-28, 62] deg (red: < band {band})", fontsize=9
    )
    fig.colorbar(cs, ax=ax, label="min normalised margin over gamma")
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _xz_extended(path: Path) -> None:
    ox, oz = np.meshgrid(np.linspace(-0.8, 0.4, 400), np.linspace(-1.2, 0.05, 400), indexing="ij")
    fig, ax = plt.subplots(figsize=(7, 7))
    colours = plt.cm.plasma(np.linspace(0, 0.85, 4))
    for gdeg, col in zip((-28, 0, 20, 62), colours, strict=True):
        g = np.radians(gdeg)
        ax.contour(
            ox * 1e3, oz * 1e3, actuation_sine(ox, oz, g), levels=[0], colors=[col], linestyles="-"
        )
        ax.contour(
            ox * 1e3,
            oz * 1e3,
            constraint_sine(ox, oz, g),
            levels=[0],
            colors=[col],
            linestyles="--",
        )
        ax.plot([], [], color=col, label=f"gamma = {gdeg} deg")
    lo_x, hi_x = (v * 1e3 for v in WORKSPACE.ox)
    lo_z, hi_z = (v * 1e3 for v in WORKSPACE.oz)
    ax.add_patch(plt.Rectangle((lo_x, lo_z), hi_x - lo_x, hi_z - lo_z, fill=False, lw=2, color="k"))
    ax.plot([], [], "k-", lw=2, label="paper workspace")
    ax.plot([], [], "k-", lw=0.8, label="actuation: G = 0")
    ax.plot([], [], "k--", lw=0.8, label="constraint: legs 1-2 // 3-4 in XZ")
    ax.set_xlabel("ox [mm]")
    ax.set_ylabel("oz [mm]")
    ax.set_aspect("equal")
    ax.legend(fontsize=8, loc="lower left")
    ax.set_title("model singular sets around the workspace (oy = 0)", fontsize=9)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def write_maps(out: Path, n: int = 60, band: float = 0.1) -> dict:
    """Write fig3_/fig4_{model,paper_eq7}.png, xz_extended.png and summary.json under out; return
    the summary."""
    out.mkdir(parents=True, exist_ok=True)
    files = []
    for key, (title, margin) in MODELS.items():
        for stem, draw in (("fig3", _fig3), ("fig4", _fig4)):
            path = out / f"{stem}_{key}.png"
            draw(path, title, margin, n, band)
            files.append(path.name)
    _xz_extended(out / "xz_extended.png")
    files.append("xz_extended.png")
    summary = survey(n, band)
    summary["files"] = files
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    return summary
