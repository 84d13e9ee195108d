"""Plots both run kinds draw alike (matplotlib, Agg: headless)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from bench.plant.liquid_rig import LiquidRecord  # noqa: E402
from planner.trajectory import Trajectory  # noqa: E402


def legend_below(ax, ncol: int = 2) -> None:
    """The legend under the axes, outside the data (the figure is saved with
    bbox_inches="tight")."""
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=ncol, fontsize=8, frameon=False)


def plot_planned_vs_actual_acceleration(
    traj: Trajectory, liq: LiquidRecord, title: str, planned: str, actual: str, path: Path
) -> None:
    """Planned acceleration (wide, pale) against what the physics engine did (thin), x and z,
    like the paper's Fig. 13."""
    fig, ax = plt.subplots(figsize=(10, 3.8))
    for col, name, c in ((0, "x", "C0"), (2, "z", "C1")):
        ax.plot(
            traj.t,
            traj.acceleration[:, col],
            color=c,
            lw=2.2,
            alpha=0.35,
            label=f"planned a_{name} {planned}",
        )
        ax.plot(liq.t, liq.accel_world[:, col], color=c, lw=0.9, label=f"actual a_{name} {actual}")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("acceleration [m/s^2]")
    ax.set_title(title)
    legend_below(ax)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)
