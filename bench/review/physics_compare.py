"""The same scenario through both physics engines: how far the plant's figures depend on the engine.

One `run_scenario` per engine (simulator driver, so both worlds get the same setpoint stream: the
plan is deterministic and the driver interpolates it the same way), then per figure the two values,
their difference and the tolerance it is held to. A figure beyond its tolerance is named with the
measured quantities that explain it: the loop closures' error (constraint compliance), the axes'
following error (the motors' model), the carried frame's acceleration (what drives the liquid).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from scenarios import Scenario

ENGINES = ("pybullet", "mujoco")
#: the tolerance each kind of figure is held to: (absolute, relative to the larger magnitude)
TOLERANCE = {
    "carried frame": (1e-4, 0.0),  # m: 0.1 mm
    "following error": (0.0, 0.10),  # of the larger peak, per axis (and 1e-3 of the window)
    "acceleration": (0.0, 0.02),  # of the peak carried-frame acceleration
    "effort": (0.0, 0.02),  # of the larger peak, per axis (and 1 % of the robot's largest peak)
    "slosh": (0.0, 0.01),  # 1 % of each estimate's peak and residual
    "spill margin": (5e-4, 0.0),  # m: 0.5 mm of freeboard
}


@dataclass(frozen=True)
class Row:
    figure: str
    kind: str
    unit: str
    values: tuple[float, float]  # pybullet, mujoco
    tolerance: float  # on |difference|, in `unit`
    why: str = ""
    between: float | None = None  # a difference measured between the runs (not of the values)

    @property
    def difference(self) -> float:
        return abs(self.values[0] - self.values[1]) if self.between is None else self.between

    @property
    def within(self) -> bool:
        return self.difference <= self.tolerance

    def as_dict(self) -> dict:
        return {
            "figure": self.figure,
            "kind": self.kind,
            "unit": self.unit,
            "pybullet": self.values[0],
            "mujoco": self.values[1],
            "difference": self.difference,
            "tolerance": self.tolerance,
            "within": self.within,
            "why": self.why,
        }


def _tol(kind: str, a: float, b: float, floor: float = 0.0) -> float:
    absolute, relative = TOLERANCE[kind]
    return max(absolute, relative * max(abs(a), abs(b)), floor)


def compare(name: str, overrides: list[str] | tuple[str, ...] = ()) -> tuple[list[Row], dict]:
    """The table's rows of scenario `name` (with `overrides`), and each engine's loop wall time
    (s)."""
    import scenarios
    from bench.run.options import RunOptions
    from bench.run.pipeline import run_scenario

    results, walls = {}, {}
    for engine in ENGINES:
        sc: Scenario = scenarios.load(name, [*overrides, f"bench.physics={engine}"])
        result = run_scenario(sc, RunOptions())
        walls[engine] = result.log.wall_time
        results[engine] = result
    return _rows(results), walls


def _rows(results: dict) -> list[Row]:
    pb, mj = results["pybullet"].record, results["mujoco"].record
    axes = results["pybullet"].robot.axes
    rows: list[Row] = []
    n = min(len(pb.log.t), len(mj.log.t))
    frames = (pb.carried_frames[:n, :3, 3], mj.carried_frames[:n, :3, 3])
    gap = float(np.max(np.linalg.norm(frames[0] - frames[1], axis=1)))
    own = tuple(_tracking(r) for r in (pb, mj))
    rows.append(
        Row(
            "carried frame: tracking error (|diff|: runs apart)",
            "carried frame",
            "m",
            own,
            _tol("carried frame", 0.0, 0.0),
            _why_frame(pb, mj),
            between=gap,
        )
    )
    for k, axis in enumerate(axes):
        a, b = (float(np.max(np.abs(r.log.following_error[:, k]))) for r in (pb, mj))
        rows.append(
            Row(
                f"following error, {axis.name} (peak)",
                "following error",
                axis.unit,
                (a, b),
                _tol("following error", a, b, 1e-3 * axis.following_error_window),
                "the motors' model: PyBullet's iterative velocity constraint, MuJoCo's "
                "per-step force solution",
            )
        )
    rows += _effort_rows(pb, mj, axes, n)
    acc = [r.liquid.accel_world for r in (pb, mj)]
    m = min(len(acc[0]), len(acc[1]))
    peaks = tuple(float(np.max(np.linalg.norm(x[:m], axis=1))) for x in acc)
    dacc = float(np.max(np.linalg.norm(acc[0][:m] - acc[1][:m], axis=1)))
    rows.append(
        Row(
            "carried frame acceleration: peak (|diff|: largest)",
            "acceleration",
            "m/s^2",
            peaks,
            _tol("acceleration", *peaks),
            "the cycles' velocity steps, read over one cycle by the liquid's input",
            between=dacc,
        )
    )
    arrival = results["pybullet"].plan.trajectory.arrival
    slosh = (pb.slosh.peaks(arrival), mj.slosh.peaks(arrival))
    for name in slosh[0]:
        for what in ("peak", "residual"):
            a, b = slosh[0][name][what], slosh[1][name][what]
            if a is None or b is None:
                continue
            rows.append(
                Row(
                    f"slosh {name}, {what}",
                    "slosh",
                    "rad",
                    (a, b),
                    _tol("slosh", a, b),
                    "driven by the carried frame's acceleration (above)",
                )
            )
    margins = [float(np.min(r.liquid.spill_margin)) for r in (pb, mj)]
    rows.append(
        Row(
            "spill margin (lowest freeboard)",
            "spill margin",
            "m",
            tuple(margins),
            _tol("spill margin", *margins),
        )
    )
    return rows


def _effort_rows(pb, mj, axes, n: int) -> list[Row]:
    """Per axis the motor's force at the end of each cycle (the load held at the cycle's
    velocity): peaks, and the largest difference at one cycle."""
    eff = (pb.axis_effort[:n], mj.axis_effort[:n])
    floor = 0.01 * max(float(np.max(np.abs(e))) for e in eff) if n else 0.0
    follow = [float(np.max(np.abs(r.log.following_error[:n]))) for r in (pb, mj)]
    rows = []
    for k, axis in enumerate(axes):
        a, b = (float(np.max(np.abs(e[:, k]))) for e in eff)
        unit = "N m" if axis.unit == "rad" else "N"
        rows.append(
            Row(
                f"effort, {axis.name} (peak; |diff|: largest)",
                "effort",
                unit,
                (a, b),
                _tol("effort", a, b, floor),
                "the motors' model and, in a closed loop, the closures' compliance: how the legs "
                f"share the load is the constraint solution ({_closure(pb, mj)}peak following "
                f"error PyBullet {follow[0] * 1e6:.2g} um, MuJoCo {follow[1] * 1e6:.2g} um)",
                between=float(np.max(np.abs(eff[0][:, k] - eff[1][:, k]))) if n else 0.0,
            )
        )
    return rows


def _closure(pb, mj) -> str:
    """The loops' peak closure error in each engine, for a closed-loop robot's record."""
    if not hasattr(pb, "loop_closure"):
        return ""
    lp = [float(np.max(r.loop_closure[:, 0])) * 1e6 for r in (pb, mj)]
    return f"loops open {lp[0]:.2g} um in PyBullet, {lp[1]:.2g} um in MuJoCo; "


def _tracking(record) -> float:
    """The carried frame's peak distance from the plan in one engine's run."""
    e = getattr(record, "container_error", None)
    return float(np.max(e if e is not None else record.position_error))


def _why_frame(pb, mj) -> str:
    """The measured quantities behind a carried frame that differs: the loops' closure error and
    the tracking error of each engine."""
    parts = []
    if hasattr(pb, "loop_closure"):
        lp = [float(np.max(r.loop_closure[:, 0])) for r in (pb, mj)]
        parts.append(
            f"loop closure error PyBullet {lp[0] * 1e6:.2g} um, MuJoCo {lp[1] * 1e6:.2g} um "
            "(constraint compliance)"
        )
    err = [_tracking(r) for r in (pb, mj)]
    parts.append(f"tracking error PyBullet {err[0] * 1e6:.2g} um, MuJoCo {err[1] * 1e6:.2g} um")
    return "; ".join(parts)


def table(rows: list[Row], walls: dict[str, float]) -> str:
    """The rows as a fixed-width table; lengths in mm, angles in rad."""
    scale = {"m": (1e3, "mm")}
    out = [f"{'figure':<50} {'pybullet':>11} {'mujoco':>11} {'|diff|':>10} {'tol':>9} {'unit':<6}"]
    for r in rows:
        k, unit = scale.get(r.unit, (1.0, r.unit))
        vals = "".join(f" {v * k:>11.5g}" for v in r.values)
        mark = "" if r.within else "  BEYOND: " + r.why
        out.append(
            f"{r.figure:<52}{vals} {r.difference * k:>10.3g} {r.tolerance * k:>9.3g} "
            f"{unit:<6}{mark}"
        )
    beyond = [r.figure for r in rows if not r.within]
    out.append(
        f"loop wall time: PyBullet {walls['pybullet']:.2f} s, MuJoCo {walls['mujoco']:.2f} s"
    )
    out.append(
        "every figure within its tolerance"
        if not beyond
        else f"{len(beyond)} beyond: {', '.join(beyond)}"
    )
    return "\n".join(out)


def finite(rows: list[Row]) -> bool:
    return all(math.isfinite(v) for r in rows for v in r.values)
