"""PNG plots of a run carrying the water tank (matplotlib, Agg: headless)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from bench.record.plot_common import legend_below, plot_planned_vs_actual_acceleration  # noqa: E402
from bench.rigs.tank.run import TankRun  # noqa: E402


def plot_container_tracking(run: TankRun, path: Path) -> None:
    """Planned vs actual container path in the XZ plane, and the tracking error over time."""
    traj = run.plan.trajectory
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.2))
    ax1.plot(
        traj.position[:, 0] * 1e3,
        traj.position[:, 2] * 1e3,
        "-",
        lw=2.5,
        color="0.75",
        label="planned",
    )
    ax1.plot(
        run.container_actual[:, 0, 3] * 1e3,
        run.container_actual[:, 2, 3] * 1e3,
        "-",
        lw=1,
        color="C0",
        label="actual (simulated)",
    )
    ax1.set_xlabel("x [mm]")
    ax1.set_ylabel("z [mm]")
    ax1.set_aspect("equal")
    ax1.set_title("container frame, world XZ plane")
    legend_below(ax1)
    ax2.plot(run.log.t, run.container_error * 1e3, color="C3")
    ax2.axvline(traj.arrival, color="0.5", ls="--", lw=1, label="arrival (plan)")
    ax2.set_xlabel("t [s]")
    ax2.set_ylabel("|actual - planned| [mm]")
    ax2.set_title(f"tracking error (peak {run.container_error.max() * 1e3:.3f} mm)")
    fig.suptitle(f"{run.scenario.name}: {run.scenario.meta.description}", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)


def plot_slosh(run: TankRun, path: Path) -> None:
    """Like the paper's Fig. 16: slosh angle over time, the planner's pendulum against the
    "measurement"."""
    s = run.slosh
    fig, ax = plt.subplots(figsize=(10, 4.2))
    ax.plot(
        s.t, s.model, color="0.2", lw=1.8, label="pendulum model on the planned motion (eq. 19)"
    )
    ax.plot(
        s.t, s.formula38, color="C3", lw=1, label="formula 38 as printed: arctan((dp2-dp1)/(Bp/2))"
    )
    ax.plot(s.t, s.two_point, color="C0", lw=1, label="two-point: arctan((dp2-dp1)/Bp)")
    ax.plot(s.t, s.true, color="C2", lw=1.2, ls="--", label="plant: mean surface tilt (truth)")
    ax.axvline(run.plan.trajectory.arrival, color="0.5", ls=":", lw=1, label="arrival (plan)")
    ax.text(
        run.plan.trajectory.arrival, ax.get_ylim()[1] * 0.9, " arrival", color="0.4", fontsize=8
    )
    ax.set_xlabel("t [s]")
    ax.set_ylabel("slosh angle [rad]")
    ax.set_title(f"{run.scenario.name}: slosh angle (cf. the paper's Fig. 16)")
    legend_below(ax)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)


def plot_acceleration(run: TankRun, path: Path) -> None:
    """Like the paper's Fig. 13: the container's acceleration along the path, planned and actual
    (simulated)."""
    plot_planned_vs_actual_acceleration(
        run.plan.trajectory,
        run.liquid,
        f"{run.scenario.name}: container acceleration (cf. the paper's Fig. 13)",
        "",
        "(simulated)",
        path,
    )
