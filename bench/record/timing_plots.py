"""Plots of the timing stage: the paper's Figs. 12 and 13 (unit acceleration of the global and
piecewise plans, with their corrected versions), and phi(t) of the compared methods against the
slosh limit."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from bench.record.plot_common import legend_below  # noqa: E402
from planner.paper.corrected import corrected_piecewise_unit, water_tank_global_unit  # noqa: E402
from planner.paper.profiles import paper_global_unit, paper_piecewise_unit  # noqa: E402
from planner.studies.timing import Row  # noqa: E402

TAU = np.linspace(0.0, 1.0, 2001)


def fig12(path: Path) -> None:
    """Global plan: the printed eqs. 29-32 (A_max ~ 1e6, s leaves [0, 1]) beside the corrected
    one."""
    fig, axes = plt.subplots(2, 2, figsize=(10, 6), sharex=True)
    for col, (poly, title) in enumerate(
        (
            (paper_global_unit(), "eqs. 29-32 as printed"),
            (water_tank_global_unit(), "corrected corners, v >= 0"),
        )
    ):
        axes[0, col].plot(TAU, poly(TAU, 2))
        axes[0, col].set_title(f"{title}: unit acceleration")
        axes[1, col].plot(TAU, poly(TAU), label="s")
        axes[1, col].plot(TAU, poly(TAU, 1), label="v")
        legend_below(axes[1, col])
        axes[1, col].set_xlabel("unit time tau")
        for ax in axes[:, col]:
            ax.grid(alpha=0.3)
    fig.suptitle("Fig. 12: global acceleration planning (degree 15 in s, 13 in a)")
    fig.tight_layout()
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)


def fig13(path: Path) -> None:
    """Piecewise plan: eq. 35 (overshoots s = 1, v < 0 near the end) and the degree-8 correction."""
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.8))
    for poly, label in (
        (paper_piecewise_unit(), "eq. 34/35 (paper)"),
        (corrected_piecewise_unit(), "corrected"),
    ):
        for ax, k, name in zip(
            axes, (2, 1, 0), ("unit acceleration", "unit velocity", "unit position"), strict=True
        ):
            ax.plot(TAU, poly(TAU, k), label=label)
            ax.set_title(name)
    axes[2].axhline(1.0, color="k", lw=0.6, ls="--", label="1")
    axes[1].axhline(0.0, color="k", lw=0.6, label="0")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.set_xlabel("unit time tau")
    legend_below(axes[0])
    fig.suptitle("Fig. 13: piecewise acceleration planning (A_max 14.11 paper, 13.07 corrected)")
    fig.tight_layout()
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)


def phi_plot(
    path: Path, rows: Sequence[Row], phi_max: float, names: Sequence[str] | None = None
) -> None:
    """phi(t) of each method, arrival marked, against +-phi_max."""
    keep = [r for r in rows if r.run is not None and (names is None or r.name in names)]
    fig, axes = plt.subplots(
        len(keep), 1, figsize=(10, 1.9 * len(keep) + 0.6), sharex=True, squeeze=False
    )
    for ax, r in zip(axes[:, 0], keep, strict=True):
        ax.plot(r.run.t, r.run.phi, lw=1.0)
        ax.axhline(phi_max, color="r", lw=0.7, ls="--", label="+-phi_max")
        ax.axhline(-phi_max, color="r", lw=0.7, ls="--")
        ax.axvline(r.run.arrival, color="k", lw=0.7, ls=":", label="arrival")
        ax.set_ylabel("phi (rad)")
        ax.set_title(
            f"{r.name}: motion {r.duration:.2f} s, peak {r.peak_motion:.3f}, residual "
            f"{r.residual:.3f} rad",
            fontsize=9,
        )
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("t from motion start (s)")
    fig.tight_layout()
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)


def write_all(out: Path, rows: Sequence[Row], phi_max: float) -> list[Path]:
    out.mkdir(parents=True, exist_ok=True)
    paths = [out / "fig12_global.png", out / "fig13_piecewise.png", out / "phi_t.png"]
    fig12(paths[0])
    fig13(paths[1])
    phi_plot(paths[2], rows, phi_max)
    return paths
