"""The reviewed log's plots: commanded vs actual and following error per axis (one panel per
unit), and the slosh measured beside simulated. Same look as a run's plots
(`bench.record.plot_common`, Agg: headless)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from bench.record.plot_common import legend_below, plt
from bench.review.beside_plan import SimBeside
from bench.review.bus_review import ReviewedLog
from bench.review.log_recording import DISPLAY_UNITS


def plot_axes(rev: ReviewedLog, sim: SimBeside | None, path: Path) -> None:
    units = sorted({a.unit for a in rev.axes})
    fig, axs = plt.subplots(2, len(units), figsize=(6.5 * len(units), 6.5), squeeze=False)
    for col, u in enumerate(units):
        f, name = DISPLAY_UNITS[u]
        top, bottom = axs[0][col], axs[1][col]
        for k, a in enumerate(rev.axes):
            if a.unit != u:
                continue
            (line,) = top.plot(rev.t, rev.actual[:, k] * f, lw=1.2, label=f"{a.name} actual")
            top.plot(rev.t, rev.target[:, k] * f, lw=0.8, ls="--", color=line.get_color())
            if sim is not None:
                top.plot(
                    sim.sim_t, sim.sim_actual[:, k] * f, lw=0.8, ls=":", color=line.get_color()
                )
            bottom.plot(
                rev.t, rev.following_error[:, k] * f, lw=1.0, color=line.get_color(), label=a.name
            )
        top.set_ylabel(f"position [{name}]  (-- commanded" + (", : simulated)" if sim else ")"))
        bottom.set_ylabel(f"following error [{name}]")
        bottom.set_xlabel("time since the first SYNC [s]")
        top.legend(fontsize=7, loc="best")
        top.grid(alpha=0.3)
        bottom.grid(alpha=0.3)
    finish(fig, path, f"{rev.log.name}: what the drives were told and did")


def plot_slosh(
    rev: ReviewedLog, slosh: dict[str, np.ndarray], sim: SimBeside | None, path: Path
) -> None:
    fig, axs = plt.subplots(1, 1, figsize=(9, 4.2), squeeze=False)
    ax = axs[0][0]
    for name, v in slosh.items():
        ax.plot(rev.levels_t, v, lw=1.1, label=f"measured: {name} ({rev.levels_source})")
    if sim is not None and sim.sim_slosh_t is not None:
        for name, v in sim.sim_slosh.items():
            ax.plot(sim.sim_slosh_t, v, lw=0.9, ls="--", label=f"simulated: {name}")
        ax.axvline(sim.arrival, color="grey", lw=0.8, ls=":", label="planned arrival")
    ax.set_xlabel("time since the first SYNC [s]")
    ax.set_ylabel("slosh angle [rad]")
    legend_below(ax)
    ax.grid(alpha=0.3)
    finish(fig, path, "slosh from the level sensors" + (" beside the simulated run" if sim else ""))


def finish(fig, path: Path, title: str) -> None:
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)
