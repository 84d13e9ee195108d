"""The comparison on one path at equal slosh limits: the paper's plans, Ruckig, Ruckig + ZV/ZVD, and
ours.

Every method is judged in the same model: eq. 18 with the consistent signs (the vertical
acceleration kept: on this steep path a_z reaches 13 % of g), the paper's l_f and eq.-21 zeta; the
eq.-19 figures are kept beside it. Same actuator envelope for all (`envelope` "paper": a_max, j_max
the largest the paper's own plan commands on this path; "robot": the robot's a_max along the path,
`planner.studies.envelope`, with the paper's j_max since the robot states no jerk limit) and the
same slosh limits (phi_max while moving, phi_res after arrival). Methods with one free speed
parameter get it by the paper's search (per segment, carried slosh) or one common value
(`search_common`); those searches run on eq. 19, so each is repeated with its phi limits scaled down
by the eq.-18 excess until it meets them in eq. 18 (`fitted`), the same budget rule the min-time
planner uses.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from planner.min_time.bound import slosh_lower_bound
from planner.min_time.ltv import nonlinear_path_response
from planner.min_time.polyline import plan_min_time
from planner.min_time.segment import Limits
from planner.paper.corrected import (
    WATER_TANK_CORNER_TIMES,
    WATER_TANK_LENGTHS,
    optimise_corner_times,
    water_tank_global_unit,
)
from planner.paper.profiles import global_profiles, paper_envelope, piecewise_profile
from planner.paper.search import search_common, search_path
from planner.profiles.ruckig import ruckig_limits_factory, ruckig_path
from planner.profiles.shapers import shaped_factory
from planner.slosh.params import SloshParams, paper_params
from planner.slosh.path import PathRun, path_response
from planner.studies.envelope import Envelope
from planner.trajectory import SegmentProfile

PAPER_PHI_MAX = 0.08  # rad: the paper's maximum slosh angle (sec. 5.3)
TAIL = 3.0  # s of free slosh simulated after arrival (eq. 19)
# s after arrival in eq. 18: > one slosh period (0.40 s); the free decay only shrinks after it
NL_TAIL = 0.6
ENVELOPES = ("paper", "robot")
FIT_ROUNDS = 4


@dataclass(frozen=True)
class StudyConfig:
    lengths: tuple[float, ...]
    angles: tuple[float, ...]
    stage_acc: tuple[float, ...]
    limits: Limits
    params: SloshParams
    dt: float = 5e-4
    envelope: str = "paper"

    @classmethod
    def from_scenario(
        cls,
        scenario,
        phi_max: float = PAPER_PHI_MAX,
        phi_res: float | None = None,
        params: SloshParams | None = None,
        envelope: str = "paper",
        robot: Envelope | None = None,
    ) -> StudyConfig:
        """`envelope` "robot" takes the robot's Cartesian envelope along the path as `robot` (its
        kinematics are the caller's: the planner imports no robot)."""
        if envelope not in ENVELOPES:
            raise ValueError(f"envelope = {envelope!r}: must be one of {ENVELOPES}")
        if envelope == "robot" and robot is None:
            raise ValueError(
                "envelope = 'robot': give the robot's envelope along the path (robot=)"
            )
        lengths = tuple(float(x) for x in scenario.path.segment_lengths)
        acc = tuple(float(x) for x in scenario.timing.segment_peak_acceleration)
        a_max, j_max = paper_envelope(lengths, acc)
        v_max = Limits.v_max
        if envelope == "robot":
            a_max, v_max = robot.a_max, robot.v_max
        lim = Limits(a_max, j_max, phi_max, phi_max if phi_res is None else phi_res, v_max)
        return cls(
            lengths,
            tuple(float(x) for x in scenario.path.segment_angles),
            acc,
            lim,
            params or paper_params(),
            envelope=envelope,
        )


@dataclass(frozen=True)
class Row:
    name: str
    duration: float  # s, motion time
    peak_motion: float  # rad
    residual: float  # rad, free-slosh amplitude at arrival
    peak_after: float  # rad, over the tail
    a_peak: float  # m/s^2
    j_peak: float  # m/s^3
    feasible: bool  # meets phi_max, phi_res, a_max, j_max
    note: str
    accelerations: list[float] = field(
        default_factory=list
    )  # peak |a| reached on each segment, m/s^2
    profiles: list[SegmentProfile] = field(default_factory=list, repr=False)
    run: PathRun | None = field(default=None, repr=False)  # eq. 18
    peak_linear: float = math.nan  # rad: the same motion through eq. 19
    residual_linear: float = math.nan

    def as_dict(self) -> dict:
        keys = (
            "name",
            "duration",
            "peak_motion",
            "residual",
            "peak_after",
            "a_peak",
            "j_peak",
            "feasible",
            "note",
            "accelerations",
            "peak_linear",
            "residual_linear",
        )
        return {k: getattr(self, k) for k in keys}


def kinematic_peaks(profiles: Sequence[SegmentProfile], dt: float) -> tuple[float, float]:
    """max |a| and max |j| over the segments: exact where the profile knows its peak jerk, else
    by differencing a on a fine grid (a is continuous, so differences never exceed the true
    peak)."""
    a_pk = j_pk = 0.0
    for prof in profiles:
        t = np.linspace(0.0, prof.duration, max(3, int(prof.duration / dt) + 1))
        _, _, a = prof.evaluate(t)
        a_pk = max(a_pk, float(np.max(np.abs(a))))
        exact = getattr(prof, "peak_jerk", None)
        j_pk = max(
            j_pk,
            float(exact) if exact is not None else float(np.max(np.abs(np.diff(a) / np.diff(t)))),
        )
    return a_pk, j_pk


def evaluate(
    cfg: StudyConfig,
    name: str,
    profiles: Sequence[SegmentProfile],
    note: str = "",
    accelerations: Sequence[float] | None = (),
    params: SloshParams | None = None,
) -> Row:
    """The motion judged in eq. 18 (consistent; `feasible` on these), with its eq.-19 peak /
    residual kept."""
    p = params or cfg.params
    lin = path_response(p, list(profiles), cfg.angles, dt=cfg.dt, tail=TAIL)
    run = nonlinear_path_response(p, list(profiles), cfg.angles, dt=cfg.dt, tail=NL_TAIL, rtol=1e-9)
    a_pk, j_pk = kinematic_peaks(profiles, cfg.dt)
    lim, tol = cfg.limits, 1e-6
    ok = (
        run.peak_motion <= lim.phi_max * (1 + tol)
        and run.residual <= lim.phi_res * (1 + tol)
        and a_pk <= lim.a_max * (1 + tol)
        and j_pk <= lim.j_max * (1 + 2e-3)
    )
    seg_acc = [
        kinematic_peaks([prof], cfg.dt)[0] for prof in profiles
    ]  # what each segment really reaches
    return Row(
        name,
        run.arrival,
        run.peak_motion,
        run.residual,
        run.peak_after,
        a_pk,
        j_pk,
        ok,
        note,
        seg_acc if accelerations is not None else [],
        list(profiles),
        run,
        lin.peak_motion,
        lin.residual,
    )


def fitted(cfg: StudyConfig, name: str, search, note: str) -> Row:
    """A searched method made eq.-18 safe: `search(phi_max, phi_res) -> (profiles, accelerations)`
    on eq. 19, repeated with both limits scaled by (1 - 1e-3) / excess until its eq.-18 run meets
    them (FIT_ROUNDS at most).
    """
    lim, beta, row = cfg.limits, 1.0, None
    for _ in range(FIT_ROUNDS):
        profs, acc = search(beta * lim.phi_max, beta * lim.phi_res)
        row = evaluate(cfg, name, profs, f"{note}; eq.-19 limits x {beta:.3f}", acc)
        excess = max(row.peak_motion / lim.phi_max, row.residual / lim.phi_res)
        if excess <= 1.0:
            return row
        beta *= (1.0 - 1e-3) / excess
    return row


def jerk_capped(make, j_max: float):
    """A polynomial family capped to j_max: for a unit plan scaled to (L, T), j = J_u L / T^3
    grows as a^1.5, so a too-fast request is lowered by (j_max / j)^(2/3) to meet the jerk limit
    exactly."""

    def capped(*args):
        profs = make(*args)
        many = isinstance(profs, list)
        j = max(kinematic_peaks(profs if many else [profs], 2.5e-4)[1], 1e-12)
        if j <= j_max:
            return profs
        args = (*args[:-1], args[-1] * (j_max / j) ** (2.0 / 3.0))
        return make(*args)

    return capped


def per_segment(cfg: StudyConfig, make, phi_max: float, phi_res: float):
    s = search_path(
        cfg.params,
        make,
        cfg.lengths,
        cfg.angles,
        phi_max,
        phi_res,
        a_hi=cfg.limits.a_max,
        dt=cfg.dt,
    )
    return s.profiles, s.a_max


def _common(cfg: StudyConfig, make, phi_max: float, phi_res: float):
    c = search_common(
        cfg.params, make, cfg.angles, phi_max, phi_res, a_hi=cfg.limits.a_max, dt=cfg.dt
    )
    return c.profiles, [c.a_max]


def comparison(cfg: StudyConfig) -> list[Row]:
    """The table's rows (the paper's plans, the Ruckig baselines, ours), plus the paper's plan as
    printed and the lower bound.

    A pure function of the frozen config (~8 s), so computed once per process for each config:
    `bench plan timing` and the replication's timing check ask for the same study (and do so in
    one test session)."""
    return list(_comparison(cfg))


@functools.cache
def _comparison(cfg: StudyConfig) -> tuple[Row, ...]:
    lim, p = cfg.limits, cfg.params
    rows = [
        evaluate(
            cfg,
            "paper-piecewise (stated accelerations)",
            [piecewise_profile(L, a) for L, a in zip(cfg.lengths, cfg.stage_acc, strict=True)],
            f"eq. 33-37 at {'/'.join(f'{a:g}' for a in cfg.stage_acc)} m/s^2, not searched",
            cfg.stage_acc,
        )
    ]
    rows.append(
        fitted(
            cfg,
            "paper-piecewise",
            lambda f, r: per_segment(cfg, jerk_capped(piecewise_profile, lim.j_max), f, r),
            "eq. 34 plan, paper's search per segment",
        )
    )
    times = (
        WATER_TANK_CORNER_TIMES
        if cfg.lengths == WATER_TANK_LENGTHS
        else optimise_corner_times(cfg.lengths)
    )
    unit = water_tank_global_unit() if times is WATER_TANK_CORNER_TIMES else None
    if unit is None:
        from planner.paper.corrected import global_unit

        unit = global_unit(cfg.lengths, times)
    rows.append(
        fitted(
            cfg,
            "paper-global",
            lambda f, r: _common(
                cfg,
                jerk_capped(lambda a: global_profiles(cfg.lengths, a, unit, times), lim.j_max),
                f,
                r,
            ),
            "eqs. 29-32, corrected corners (printed one swings to s = -3785), one a for the path",
        )
    )
    rk = ruckig_limits_factory(lim.a_max, lim.j_max, lim.v_max)
    rows.append(
        fitted(
            cfg,
            "ruckig (per segment)",
            lambda f, r: per_segment(cfg, rk, f, r),
            "searched per segment",
        )
    )
    rows.append(
        fitted(
            cfg,
            "ruckig (whole path)",
            lambda f, r: _common(
                cfg, lambda a: ruckig_path(cfg.lengths, a, lim.j_max, lim.v_max), f, r
            ),
            "one a_max for all segments",
        )
    )
    for kind in ("zv", "zvd"):
        make = shaped_factory(rk, kind, p.omega_n, p.zeta)
        rows.append(
            fitted(
                cfg,
                f"ruckig+{kind}",
                lambda f, r, make=make: per_segment(cfg, make, f, r),
                "shaped per segment, searched per segment",
            )
        )
    lin = plan_min_time(p, cfg.lengths, cfg.angles, lim, model="linear")
    rows.append(
        evaluate(
            cfg, "ours, planned on eq. 19", lin.profiles, "LP on eq. 19 only, not checked in eq. 18"
        )
    )
    plan = plan_min_time(p, cfg.lengths, cfg.angles, lim)
    rows.append(
        evaluate(
            cfg,
            "ours (min-time)",
            plan.profiles,
            f"LP per segment on the LTV pendulum, eq.-18 checked (budget x {plan.budget:.4f}); gap "
            f"to the Ruckig lower bound {100 * plan.gap:.1f} %",
        )
    )
    rows.append(
        Row(
            "lower bound",
            plan.lower_bound,
            math.nan,
            math.nan,
            math.nan,
            lim.a_max,
            lim.j_max,
            False,
            "sum of Ruckig rest-to-rest times at a_max, j_max: no plan that stops at corners is "
            "faster",
        )
    )
    sb = slosh_lower_bound(p, cfg.lengths, cfg.angles, lim)
    rows.append(
        Row(
            "slosh lower bound",
            sb.duration,
            math.nan,
            math.nan,
            math.nan,
            lim.a_max,
            lim.j_max,
            False,
            f"eq. 19, each segment alone from the best corner state (relaxed LP; {sb.coarse:.4f} s "
            f"at N = {sb.segments[0].n}, {sb.fine:.4f} s at {sb.segments[0].n_check}, "
            "extrapolated): no corner-stopping plan is faster; ours is "
            f"{100 * (plan.duration / sb.duration - 1):.1f} % above it",
        )
    )
    return tuple(rows)


def robustness(cfg: StudyConfig, row: Row, other: SloshParams) -> Row:
    """The same motion through a different pendulum (e.g. the container's geometric one)."""
    return evaluate(
        cfg,
        f"{row.name} @ other model",
        row.profiles,
        "planned for the paper's pendulum",
        row.accelerations,
        params=other,
    )


def table_markdown(rows: Sequence[Row], cfg: StudyConfig) -> str:
    lim = cfg.limits
    head = (
        f"{cfg.envelope} envelope: phi_max = {lim.phi_max:g} rad, phi_res = {lim.phi_res:g} rad, "
        f"a_max = {lim.a_max:.3g} m/s^2, j_max = {lim.j_max:.3g} m/s^3, v_max = {lim.v_max:.3g} "
        f"m/s, w_n = {cfg.params.omega_n:.3f} rad/s, zeta = {cfg.params.zeta:.3g}; phi in eq. 18 "
        "(consistent), eq. 19 in brackets"
    )
    lines = [
        head,
        "",
        "| method | motion time (s) | peak phi (rad) | residual (rad) | peak a (m/s^2) | peak j "
        "(m/s^3) | meets limits | note |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r.name} | {r.duration:.3f} | {r.peak_motion:.4f} ({r.peak_linear:.4f}) | "
            f"{r.residual:.4f} ({r.residual_linear:.4f}) | {r.a_peak:.3f} | {r.j_peak:.1f} | "
            f"{'yes' if r.feasible else 'no'} | {r.note} |"
        )
    return "\n".join(lines) + "\n"


def experiment_53(cfg: StudyConfig, window: float = 5.0) -> dict:
    """Sec. 5.3 recomputed: eq.-33 durations at the stated stage accelerations and the slosh they
    cause.

    Four readings of theta_a (the paper's per segment, and 0) x (stated accelerations, 1 m/s^2
    everywhere - the one whose eq.-33 total is the paper's 2.91 s), on the linear model; the stated
    case also on eq. 18.
    """
    from planner.slosh.path import trajectory_response
    from planner.trajectory import polyline_trajectory

    p = cfg.params
    out: dict = {"segment_lengths": list(cfg.lengths), "stage_accelerations": list(cfg.stage_acc)}
    for label, acc in (("stated", cfg.stage_acc), ("one_mps2", (1.0,) * len(cfg.lengths))):
        profs = [piecewise_profile(L, a) for L, a in zip(cfg.lengths, acc, strict=True)]
        total = float(sum(x.duration for x in profs))
        case = {"durations": [x.duration for x in profs], "total": total}
        for ang_label, angles in (
            ("theta_paper", cfg.angles),
            ("theta_zero", (0.0,) * len(cfg.angles)),
        ):
            run = path_response(p, profs, angles, dt=cfg.dt, tail=max(window - total, 0.0))
            case[ang_label] = {
                "peak_motion": run.peak_motion,
                "peak_after": run.peak_after,
                "residual": run.residual,
                "peak_segments": [
                    float(np.max(np.abs(run.phi[run.segment == i]))) for i in range(len(profs))
                ],
            }
        out[label] = case
    profs = [piecewise_profile(L, a) for L, a in zip(cfg.lengths, cfg.stage_acc, strict=True)]
    total = out["stated"]["total"]
    traj = polyline_trajectory([0.0, 0.0, 0.0], cfg.angles, profs, 1e-3, max(window, total + 0.5))
    for variant in ("consistent", "paper"):
        r = trajectory_response(p, traj, model="nonlinear", variant=variant)
        moving = traj.t <= total
        out["stated"][f"nonlinear_{variant}"] = {
            "peak_motion": float(np.max(np.abs(r.phi[moving]))),
            "peak_after": float(np.max(np.abs(r.phi[~moving]))),
        }
    return out
