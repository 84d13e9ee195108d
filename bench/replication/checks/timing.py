"""Replication of sec. 5.2-5.3: the polynomial plans (eqs. 29-37) and the experiment's durations
and slosh."""

from __future__ import annotations

import math
from fractions import Fraction
from functools import cache

from bench.replication import Entry, compare, count, exact, solver
from planner.paper.corrected import (
    corner_fractions,
    corrected_piecewise_unit,
    water_tank_global_unit,
)
from planner.paper.profiles import (
    EQ32_FRACTIONS,
    EQ35_PRINTED,
    EQ36_AMAX_PRINTED,
    paper_global_unit,
    paper_piecewise_unit,
    peak_abs,
    piecewise_constraints,
    piecewise_profile,
)
from planner.paper.search import search_path
from planner.profiles.polynomial import solve

LENGTHS = (0.103, 0.014, 0.016, 0.044)
ANGLES = (1.221, 1.954, 0.139, 0.872)
STAGE_ACC = (1.39, 1.07, 0.24, 0.36)
# m: "the arc line of the path is only 0.005 m ... for straight-line processing" (sec. 5.2.1 a)
ARC_LENGTH = 0.005

RATIONAL = exact("exact rational solution (fractions), then one rounding to float")
ROOTS = solver(1e-9, "extrema of an exact polynomial by numpy root finding")
LINEAR = solver(1e-9, "eq. 19 by exact discretisation (expm) on a 1 ms grid: rounding only")
NONLINEAR = solver(
    1e-6, "eq. 18 by fixed-step RK4 (w h <= 0.005, ~1e-9 rad), peaks on the 1 ms grid"
)
SEARCHED = solver(1e-3, "bisection on a_max to rel 1e-3 (segment_search)")
MIN_TIME = solver(
    2e-3, "min-time bisection on each segment's duration, rel_tol 2e-3 (HiGHS LPs inside)"
)


@cache
def _study():
    import scenarios
    from planner.studies.timing import StudyConfig, comparison, experiment_53

    cfg = StudyConfig.from_scenario(scenarios.load("water_tank"))
    return cfg, experiment_53(cfg), {r.name: r for r in comparison(cfg)}


def _plans() -> list[Entry]:
    pw, gl = paper_piecewise_unit(), paper_global_unit()
    a = pw.deriv(2).coeffs
    out = [
        compare(
            f"eq35.coeff_t{5 - i}",
            f"eq. 35 coefficient of t^{5 - i}",
            EQ35_PRINTED[i],
            a[5 - i],
            "1",
            abs_tol=5e-4,
            pin=RATIONAL,
            note="exact rational solution of eq. 34",
        )
        for i in range(5)
    ]
    out += [
        compare(
            "eq36.a_max",
            "A_max of the unit piecewise plan",
            EQ36_AMAX_PRINTED,
            peak_abs(pw, 2),
            "1",
            abs_tol=5e-4,
            pin=ROOTS,
            note="at tau = 0.1112",
        ),
        compare(
            "sec5_2.piecewise_degree",
            "'the fitting polynomial of acceleration is only 8 times'",
            8,
            pw.deriv(2).degree,
            "1",
            abs_tol=0,
            pin=count(),
            note="s is degree 7 (8 coefficients), a is degree 5; "
            "the paper counts coefficients here, degree for the global",
        ),
        compare(
            "sec5_2.global_degree",
            "'the fitting polynomial of acceleration is as high as 13 times'",
            13,
            gl.deriv(2).degree,
            "1",
            abs_tol=0,
            pin=count(),
            note="16 conditions (eqs. 29-32): s degree 15",
        ),
        compare(
            "eq29_32.a_max",
            "A_max of the printed global plan ('extremely large')",
            None,
            peak_abs(gl, 2),
            "1",
            pin=solver(1e-6, "extrema of an exact degree-15 polynomial by root finding"),
            note=f"{peak_abs(gl, 2) / peak_abs(pw, 2):.3g}x the piecewise A_max; s(tau) reaches "
            f"{gl.extrema(0)[0]:.0f}: the printed plan reverses by thousands of path lengths",
        ),
        compare(
            "eq34.overshoot",
            "max s of the eq. 34 plan (target 1)",
            None,
            pw.extrema(0)[1],
            "1",
            pin=ROOTS,
            note=f"v reaches {pw.extrema(1)[0]:.4f}: passes the corner by 1.2 % of the segment "
            "and backs up",
        ),
        compare(
            "corrected.piecewise_a_max",
            "A_max of eq. 34 + s''''(1) = 0 (monotone, degree 8)",
            None,
            peak_abs(corrected_piecewise_unit(), 2),
            "1",
            pin=ROOTS,
        ),
        compare(
            "corrected.global_a_max",
            "A_max of eqs. 29-32 with true corner fractions, times optimised",
            None,
            peak_abs(water_tank_global_unit(), 2),
            "1",
            pin=solver(1e-6, "extrema of a degree-15 polynomial"),
            note="v >= 0 throughout",
        ),
    ]
    out += _path_length() + _eq26_readings()
    for k, (printed, true) in enumerate(
        zip(EQ32_FRACTIONS, corner_fractions(LENGTHS), strict=True)
    ):
        out.append(
            compare(
                f"eq32.corner_fraction_{k + 1}",
                f"s at corner {k + 1} (eq. 32) vs cumulative lengths",
                float(printed),
                true,
                "1",
                abs_tol=1e-3,
                pin=exact(),
                note="eq. 32's fractions fit lengths 0.103, 0.011, 0.016, 0.044 of a 0.174 m path",
            )
        )
    return out


def straightening_gain(arc: float, turn: float) -> float:
    """How much longer two tangent lines extended to their corner are than the arc of length
    `arc` turning by `turn` rad between them: 2 r tan(turn/2) - r turn, r = arc / turn."""
    r = arc / turn
    return 2.0 * r * math.tan(turn / 2.0) - arc


def _path_length() -> list[Entry]:
    """Sec. 5.2.1 a: 'the path length is 0.174 m. Because the arc line of the path is only 0.005
    m ... for straight-line processing, the length of each broken line is 0.103, 0.014, 0.016,
    0.044 m'."""
    turns = [abs(b - a) for a, b in zip(ANGLES, ANGLES[1:], strict=False)]
    gain_min = straightening_gain(ARC_LENGTH, min(turns))  # all 5 mm of arc at the gentlest corner
    gain_max = straightening_gain(ARC_LENGTH, max(turns))  # all of it at the sharpest (1.815 rad)
    printed = 4 * 0.5e-3 + 0.5e-3  # four lengths and the total, printed to 1 mm
    broken = sum(LENGTHS)
    fr = [float(f) for f in EQ32_FRACTIONS]
    seg2 = (fr[1] - fr[0]) * 0.174
    return [
        compare(
            "sec5_2.straightening_gain",
            "length the 0.005 m of arcs gain when straightened to their corners",
            None,
            gain_max,
            "m",
            pin=exact(),
            note="tangent lines extended to the corner are longer than the arc: "
            f"{1e3 * gain_min:.2f} mm if all 5 mm of arc sit at a 0.733 rad corner, "
            f"{1e3 * gain_max:.2f} mm if at the 1.815 rad one (computed value); straightening by "
            "chords would instead shorten the path",
        ),
        compare(
            "sec5_2.path_length",
            "'the path length is 0.174 m' vs the sum of the stated broken lines",
            0.174,
            broken,
            "m",
            abs_tol=gain_max + printed,
            pin=exact(),
            note=f"the tolerance is what the text allows: straightening adds {1e3 * gain_min:.2f}-"
            f"{1e3 * gain_max:.2f} mm, and five numbers printed to 1 mm add up to "
            f"+-{1e3 * printed:.1f} mm. Readings: 0.174 m is the curved path and the lines are "
            f"extended (expect 0.174 + {1e3 * gain_min:.2f}..{1e3 * gain_max:.2f} mm; the sum is "
            f"{1e3 * (broken - 0.174):.1f} mm over, "
            f"{1e3 * (broken - 0.174 - gain_max):.2f}..{1e3 * (broken - 0.174 - gain_min):.2f} mm "
            "beyond straightening: within the +-2.5 mm print rounding if the arcs gain at least "
            "0.5 mm); or 0.174 m is the broken line itself, which eq. 32's corner fractions "
            "support with segment 2 = 0.011 m (eq32.segment2_length)",
        ),
        compare(
            "eq32.segment2_length",
            "segment 2's length implied by eq. 32's corner fractions on 0.174 m",
            0.014,
            seg2,
            "m",
            abs_tol=0.5e-3,
            pin=exact(),
            note="(0.655 - 0.592) x 0.174 m; fractions printed to 1e-3 leave +-0.17 mm. Eq. 32 "
            "was computed on 0.103, 0.011, 0.016, 0.044 (sum 0.174): the printed 0.014 is not "
            "what the plan used",
        ),
    ]


def _eq26_readings() -> list[Entry]:
    """Eq. 26 ('pure translational motion time : translational + rotational motion time = 3 : 7')
    has three readings for a segment's plan; only the first reproduces eqs. 35-36, which says
    what the paper computed."""
    base = [c for c in piecewise_constraints() if not (c.order == 2 and c.time == Fraction(3, 10))]
    a37 = peak_abs(solve(piecewise_constraints(Fraction(3, 7))), 2)
    a_free = peak_abs(solve(base), 2)
    pw = peak_abs(paper_piecewise_unit(), 2)
    t_ratio = math.sqrt(a_free / pw)
    return [
        compare(
            "eq26.reading_a_0_3",
            "A_max with eq. 26 read as a(0.3) = 0 in each segment (eq. 34, ours)",
            EQ36_AMAX_PRINTED,
            pw,
            "1",
            abs_tol=5e-4,
            pin=ROOTS,
            note="the acceleration phase ends at 30 % of each segment's time; reproduces eq. 35's "
            "coefficients and eq. 36 exactly, so this is what the paper solved. The text does not "
            "tie the 3 : 7 to where acceleration ends: the entries below are the other readings",
        ),
        compare(
            "eq26.reading_a_3_7",
            "A_max with the ratio read as t_T / t_TR = 3 / 7, i.e. a(3/7) = 0",
            None,
            a37,
            "1",
            pin=ROOTS,
            note=f"{a37 / pw:.3f}x eq. 36; eq. 33's time at the same a_max changes by "
            f"{math.sqrt(a37 / pw):.3f}x",
        ),
        compare(
            "eq26.reading_time_split",
            "A_max with the ratio read as a time split of translation-only vs translation + "
            "rotation (no condition on a translation-only segment: eq. 34 less a(0.3) = 0)",
            None,
            a_free,
            "1",
            pin=ROOTS,
            note="degree 6 in s; the water tank only translates, so under this reading eq. 26 "
            "constrains "
            f"nothing there; {a_free / pw:.3f}x eq. 36 and eq. 33's times x {t_ratio:.3f}",
        ),
    ]


def _experiment() -> list[Entry]:
    cfg, ex, rows = _study()
    st, one = ex["stated"], ex["one_mps2"]
    out = [
        compare(
            f"sec5_3.duration_{i + 1}",
            f"segment {i + 1} duration by eq. 33 at {STAGE_ACC[i]} m/s^2",
            None,
            d,
            "s",
            pin=exact(),
        )
        for i, d in enumerate(st["durations"])
    ]
    out += [
        compare(
            "sec5_3.motion_time",
            "motion time (0 to 2.91 s) vs eq. 33 at the stated accelerations",
            2.91,
            st["total"],
            "s",
            rel_tol=0.01,
            pin=exact(),
        ),
        compare(
            "sec5_3.motion_time_1mps2",
            "eq. 33 total with a_max = 1 m/s^2 on every segment",
            2.91,
            one["total"],
            "s",
            rel_tol=0.01,
            pin=exact(),
            note="a reading that reproduces 2.91 s; not one the text states",
        ),
        compare(
            "sec5_3.peak_phi",
            "max slosh angle, theta_a per segment, stated accelerations",
            0.08,
            st["theta_paper"]["peak_motion"],
            "rad",
            rel_tol=0.1,
            pin=LINEAR,
            note="linear eq. 19, paper l_f and zeta",
        ),
        compare(
            "sec5_3.peak_phi_theta0",
            "max slosh angle with theta_a = 0 (all horizontal)",
            0.08,
            st["theta_zero"]["peak_motion"],
            "rad",
            rel_tol=0.1,
            pin=LINEAR,
        ),
        compare(
            "sec5_3.peak_phi_after",
            "max slosh after arrival (to 5 s), theta_a per segment",
            None,
            st["theta_paper"]["peak_after"],
            "rad",
            pin=LINEAR,
        ),
        compare(
            "sec5_3.peak_phi_nonlinear_consistent",
            "max slosh, eq. 18 with the physical signs",
            0.08,
            st["nonlinear_consistent"]["peak_motion"],
            "rad",
            rel_tol=0.1,
            pin=NONLINEAR,
        ),
        compare(
            "sec5_3.peak_phi_nonlinear_paper",
            "max slosh, eq. 18 as printed",
            0.08,
            st["nonlinear_paper"]["peak_motion"],
            "rad",
            rel_tol=0.1,
            pin=NONLINEAR,
        ),
        compare(
            "sec5_3.peak_phi_1mps2",
            "max slosh at a_max = 1 m/s^2 everywhere (the 2.91 s reading)",
            0.08,
            one["theta_paper"]["peak_motion"],
            "rad",
            rel_tol=0.1,
            pin=LINEAR,
        ),
    ]
    s = search_path(
        cfg.params, piecewise_profile, LENGTHS, ANGLES, 0.08, 0.08, a_hi=cfg.limits.a_max
    )
    out += [
        compare(
            f"sec5_3.search_acc_{i + 1}",
            f"search method's a_max, segment {i + 1}, phi_max = 0.08 rad",
            STAGE_ACC[i],
            a,
            "m/s^2",
            rel_tol=0.05,
            pin=SEARCHED,
            note="bisection to 1e-3, slosh state carried",
        )
        for i, a in enumerate(s.a_max)
    ]
    ours, old = rows["ours (min-time)"], rows["ours, planned on eq. 19"]
    out += [
        compare(
            "sec5_min_time.peak_eq18",
            "min-time plan: max slosh in eq. 18 (consistent), limit 0.08 rad",
            None,
            ours.peak_motion,
            "rad",
            pin=MIN_TIME,
            note="planned on the LTV pendulum, eq.-18 checked",
        ),
        compare(
            "sec5_min_time.residual_eq18",
            "min-time plan: residual in eq. 18, limit 0.08 rad",
            None,
            ours.residual,
            "rad",
            pin=MIN_TIME,
            note=f"motion {ours.duration:.3f} s",
        ),
        compare(
            "sec5_min_time.eq19_plan_peak_eq18",
            "the eq.-19 min-time plan's max slosh in eq. 18 (limit 0.08)",
            None,
            old.peak_motion,
            "rad",
            pin=MIN_TIME,
            note=f"residual {old.residual:.3f} rad: eq. 19 is not enough on this steep path",
        ),
    ]
    pw, bound = rows["paper-piecewise"], rows["slosh lower bound"]
    out += [
        Entry(
            "goal.min_time_vs_piecewise",
            "ours <= 0.4 x the paper's piecewise time (searched)",
            "<= 0.4",
            ours.duration / pw.duration,
            "1",
            ours.duration <= 0.4 * pw.duration,
            f"the slosh lower bound ({bound.duration:.3f} s) is "
            f"{bound.duration / pw.duration:.3f} x: no plan that "
            "stops at the corners (the path's corners are sharp) can meet 0.4 x at these limits",
            pin=MIN_TIME,
        ),
        compare(
            "sec5_min_time.slosh_lower_bound",
            "relaxed slosh-aware lower bound on the motion time",
            None,
            bound.duration,
            "s",
            pin=solver(1e-4, "relaxed LP (HiGHS) at N = 48 and 96, extrapolated"),
            note=f"ours {ours.duration:.3f} s is "
            f"{100 * (ours.duration / bound.duration - 1):.1f} % above it; Ruckig's slosh-free "
            f"bound {rows['lower bound'].duration:.3f} s",
        ),
    ]
    g = rows["paper-global"]
    out.append(
        Entry(
            "fig12_13.global_vs_piecewise",
            "global / piecewise motion time at equal phi_max = 0.08 rad",
            "piecewise faster (sec. 5.2.1 b): ratio > 1",
            g.duration / pw.duration,
            "1",
            g.duration >= pw.duration,
            f"global {g.duration:.3f} s vs piecewise {pw.duration:.3f} s, both searched and made "
            "eq.-18 safe; global with corrected corners (the printed one is not executable)",
            pin=SEARCHED,
        )
    )
    out += [
        compare(
            f"sec5_min_time.table.{_slug(r.name)}",
            f"`bench plan timing water_tank` row '{r.name}': motion time",
            None,
            r.duration,
            "s",
            pin=_row_pin(r.name),
            note=r.note,
        )
        for r in rows.values()
        if r.name != "slosh lower bound"
    ]  # that one is sec5_min_time.slosh_lower_bound
    return out


def _slug(name: str) -> str:
    return "_".join("".join(c if c.isalnum() else " " for c in name.lower()).split())


def _row_pin(name: str):
    if name.startswith("ours") or name == "lower bound":
        return MIN_TIME
    if "stated accelerations" in name:
        return exact()
    return SEARCHED


def entries() -> list[Entry]:
    return _plans() + _experiment()
