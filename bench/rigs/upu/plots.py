"""PNG plots of a pouring run (matplotlib, Agg: headless); mm and degrees only here, at the edge."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from bench.record.plot_common import legend_below, plot_planned_vs_actual_acceleration  # noqa: E402
from bench.rigs.upu.run import UpuRun  # noqa: E402

MM = 1e3  # mm per m, for axis labels


def plot_path_xz(run: UpuRun, path: Path) -> None:
    """The planned and the actual platform path in the mechanism's XZ plane, with the pouring cup
    and the safety circle (radius r about the cup's near rim corner), and the tracking error over
    time."""
    case, traj = run.plan.case, run.plan.trajectory
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 5.2), gridspec_kw={"width_ratios": [1.3, 1]})
    cup = np.vstack([case.cup.vertices, case.cup.vertices[:1]]) * MM
    ax1.fill(cup[:, 0], cup[:, 1], color="0.85", ec="0.3", lw=1, label="pouring cup")
    corner = case.cup.vertices[0] * MM
    ang = np.linspace(0, 2 * np.pi, 721)
    ax1.plot(
        corner[0] + case.r * MM * np.cos(ang),
        corner[1] + case.r * MM * np.sin(ang),
        "r-",
        lw=0.8,
        label=f"safety circle r = {case.r * MM:.0f} mm",
    )
    ax1.plot(
        traj.position[:, 0] * MM,
        traj.position[:, 2] * MM,
        "-",
        lw=3,
        color="0.6",
        label="planned (GA-IPSO)",
    )
    ax1.plot(
        run.pose_actual[:, 0] * MM,
        run.pose_actual[:, 2] * MM,
        "-",
        lw=1,
        color="C0",
        label="actual platform origin (simulated)",
    )
    a, b = case.start_xz * MM, case.goal_xz * MM
    ax1.plot(*a, "ko", ms=4)
    ax1.plot(*b, "k*", ms=8)
    ax1.set_aspect("equal")
    xs = np.concatenate([cup[:, 0], [a[0], b[0]]])
    zs = np.concatenate([cup[:, 1], [a[1], b[1]]])
    ax1.set_xlim(xs.min() - 60, xs.max() + 60)
    ax1.set_ylim(zs.min() - 60, max(zs.max(), corner[1] + case.r * MM) + 60)
    ax1.set_xlabel("ox [mm]")
    ax1.set_ylabel("oz [mm]")
    ax1.set_title("tilt centre o_r, fixed frame O-XZ")
    legend_below(ax1)
    t = run.log.t
    ax2.plot(t, run.position_error * MM, color="C3", label="|position - IK pose| [mm]")
    ax2.plot(t, np.degrees(run.tilt_error), color="C1", label="|tilt - IK tilt| [deg]")
    ax2.plot(t, run.loop_closure[:, 0] * MM, color="C2", label="loop closure [mm]")
    ax2.axvline(traj.arrival, color="0.5", ls="--", lw=1, label="arrival (plan)")
    ax2.set_xlabel("t [s]")
    ax2.set_title(
        f"tracking (peak {run.position_error.max() * MM:.3f} mm, "
        f"{np.degrees(run.tilt_error.max()):.4f} deg)"
    )
    legend_below(ax2)
    ax2.grid(alpha=0.3)
    fig.suptitle(f"{run.scenario.name}: {run.scenario.meta.description}", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)


def plot_slosh(run: UpuRun, path: Path) -> None:
    """Slosh angle to the horizontal: the paper's pendulum (l_f = 0.04 m), the same pendulum at
    the ladle's own first mode, and the liquid plant's mean surface tilt on the actual motion."""
    s = run.slosh
    fig, ax = plt.subplots(figsize=(10, 4.2))
    ax.plot(
        s.t, s.model, color="0.2", lw=1.8, label="pendulum, paper l_f = 0.04 m (planned motion)"
    )
    ax.plot(
        s.t, s.ladle_mode, color="C1", lw=1.2, label="pendulum at the ladle cylinder's first mode"
    )
    ax.plot(
        s.t, s.true, color="C2", lw=1.2, ls="--", label="plant: mean surface tilt (actual motion)"
    )
    arrival = run.plan.trajectory.arrival
    ax.axvline(arrival, color="0.5", ls=":", lw=1, label="arrival (plan)")
    ax.text(arrival, ax.get_ylim()[1] * 0.9, " arrival", color="0.4", fontsize=8)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("slosh angle phi [rad]")
    ax.set_title(f"{run.scenario.name}: slosh angle to the horizontal")
    legend_below(ax)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)


def plot_tilt(run: UpuRun, path: Path) -> None:
    """The ladle's tilt: the planner's (against path length), the timed plan and the simulated
    (against time)."""
    p, traj = run.plan.path, run.plan.trajectory
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4))
    ax1.plot(p.s * MM, np.degrees(p.tilt), ".", ms=2, color="0.5", label="planner (0.1 deg levels)")
    ax1.set_xlabel("path length s [mm]")
    ax1.set_ylabel("tilt gamma [deg]")
    legend_below(ax1)
    ax1.grid(alpha=0.3)
    ax2.plot(traj.t, np.degrees(traj.tilt), lw=2.5, color="0.7", label="planned gamma(s(t))")
    ax2.plot(
        run.log.t, np.degrees(run.pose_actual[:, 3]), lw=1, color="C0", label="actual (simulated)"
    )
    ax2.set_xlabel("t [s]")
    ax2.set_ylabel("tilt gamma [deg]")
    legend_below(ax2)
    ax2.grid(alpha=0.3)
    fig.suptitle(f"{run.scenario.name}: ladle tilt (paper sec. 5.2.2)", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)


def plot_acceleration(run: UpuRun, path: Path) -> None:
    """The tilt centre's planned acceleration and the cylinder bottom's actual one (simulated)."""
    plot_planned_vs_actual_acceleration(
        run.plan.trajectory,
        run.liquid,
        f"{run.scenario.name}: acceleration",
        "(o_r)",
        "(liquid's bottom)",
        path,
    )
