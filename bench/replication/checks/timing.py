"""Replication of sec. 5.2-5.3: the polynomial plans (eqs. 29-37) and the experiment's durations and slosh."""

from __future__ import annotations

from functools import cache

from bench.replication import Entry, compare
from planner.corrected_profiles import corner_fractions, corrected_piecewise_unit, water_tank_global_unit
from planner.paper_profiles import (
    EQ32_FRACTIONS,
    EQ35_PRINTED,
    EQ36_AMAX_PRINTED,
    paper_global_unit,
    paper_piecewise_unit,
    peak_abs,
    piecewise_profile,
)
from planner.segment_search import search_path

LENGTHS = (0.103, 0.014, 0.016, 0.044)
ANGLES = (1.221, 1.954, 0.139, 0.872)
STAGE_ACC = (1.39, 1.07, 0.24, 0.36)


@cache
def _study():
    import scenarios
    from planner.timing_study import StudyConfig, comparison, experiment_53

    cfg = StudyConfig.from_scenario(scenarios.load("water_tank"))
    return cfg, experiment_53(cfg), {r.name: r for r in comparison(cfg)}


def _plans() -> list[Entry]:
    pw, gl = paper_piecewise_unit(), paper_global_unit()
    a = pw.deriv(2).coeffs
    out = [compare(f"eq35.coeff_t{5 - i}", f"eq. 35 coefficient of t^{5 - i}", EQ35_PRINTED[i], a[5 - i], "1",
                   abs_tol=5e-4, note="exact rational solution of eq. 34")
           for i in range(5)]
    out += [
        compare("eq36.a_max", "A_max of the unit piecewise plan", EQ36_AMAX_PRINTED, peak_abs(pw, 2), "1",
                abs_tol=5e-4, note="at tau = 0.1112"),
        compare("sec5_2.piecewise_degree", "'the fitting polynomial of acceleration is only 8 times'", 8,
                pw.deriv(2).degree, "1", abs_tol=0, note="s is degree 7 (8 coefficients), a is degree 5; "
                                                          "the paper counts coefficients here, degree for the global"),
        compare("sec5_2.global_degree", "'the fitting polynomial of acceleration is as high as 13 times'", 13,
                gl.deriv(2).degree, "1", abs_tol=0, note="16 conditions (eqs. 29-32): s degree 15"),
        compare("eq29_32.a_max", "A_max of the printed global plan ('extremely large')", None, peak_abs(gl, 2), "1",
                note=f"{peak_abs(gl, 2) / peak_abs(pw, 2):.3g}x the piecewise A_max; s(tau) reaches "
                     f"{gl.extrema(0)[0]:.0f}: the printed plan reverses by thousands of path lengths"),
        compare("eq34.overshoot", "max s of the eq. 34 plan (target 1)", None, pw.extrema(0)[1], "1",
                note=f"v reaches {pw.extrema(1)[0]:.4f}: passes the corner by 1.2 % of the segment and backs up"),
        compare("corrected.piecewise_a_max", "A_max of eq. 34 + s''''(1) = 0 (monotone, degree 8)", None,
                peak_abs(corrected_piecewise_unit(), 2), "1"),
        compare("corrected.global_a_max", "A_max of eqs. 29-32 with true corner fractions, times optimised",
                None, peak_abs(water_tank_global_unit(), 2), "1", note="v >= 0 throughout"),
        compare("sec5_2.path_length", "'the path length is 0.174 m' vs the sum of the stated segments", 0.174,
                sum(LENGTHS), "m", abs_tol=5e-4),
    ]
    for k, (printed, true) in enumerate(zip(EQ32_FRACTIONS, corner_fractions(LENGTHS), strict=True)):
        out.append(compare(f"eq32.corner_fraction_{k + 1}", f"s at corner {k + 1} (eq. 32) vs cumulative lengths",
                           float(printed), true, "1", abs_tol=1e-3,
                           note="eq. 32's fractions fit lengths 0.103, 0.011, 0.016, 0.044 of a 0.174 m path"))
    return out


def _experiment() -> list[Entry]:
    cfg, ex, rows = _study()
    st, one = ex["stated"], ex["one_mps2"]
    out = [compare(f"sec5_3.duration_{i + 1}", f"segment {i + 1} duration by eq. 33 at {STAGE_ACC[i]} m/s^2", None,
                   d, "s") for i, d in enumerate(st["durations"])]
    out += [
        compare("sec5_3.motion_time", "motion time (0 to 2.91 s) vs eq. 33 at the stated accelerations", 2.91,
                st["total"], "s", rel_tol=0.01),
        compare("sec5_3.motion_time_1mps2", "eq. 33 total with a_max = 1 m/s^2 on every segment", 2.91,
                one["total"], "s", rel_tol=0.01,
                note="a reading that reproduces 2.91 s; not one the text states"),
        compare("sec5_3.peak_phi", "max slosh angle, theta_a per segment, stated accelerations", 0.08,
                st["theta_paper"]["peak_motion"], "rad", rel_tol=0.1, note="linear eq. 19, paper l_f and zeta"),
        compare("sec5_3.peak_phi_theta0", "max slosh angle with theta_a = 0 (all horizontal)", 0.08,
                st["theta_zero"]["peak_motion"], "rad", rel_tol=0.1),
        compare("sec5_3.peak_phi_after", "max slosh after arrival (to 5 s), theta_a per segment", None,
                st["theta_paper"]["peak_after"], "rad"),
        compare("sec5_3.peak_phi_nonlinear_consistent", "max slosh, eq. 18 with the physical signs", 0.08,
                st["nonlinear_consistent"]["peak_motion"], "rad", rel_tol=0.1),
        compare("sec5_3.peak_phi_nonlinear_paper", "max slosh, eq. 18 as printed", 0.08,
                st["nonlinear_paper"]["peak_motion"], "rad", rel_tol=0.1),
        compare("sec5_3.peak_phi_1mps2", "max slosh at a_max = 1 m/s^2 everywhere (the 2.91 s reading)", 0.08,
                one["theta_paper"]["peak_motion"], "rad", rel_tol=0.1),
    ]
    s = search_path(cfg.params, piecewise_profile, LENGTHS, ANGLES, 0.08, 0.08, a_hi=cfg.limits.a_max)
    out += [compare(f"sec5_3.search_acc_{i + 1}", f"search method's a_max, segment {i + 1}, phi_max = 0.08 rad",
                    STAGE_ACC[i], a, "m/s^2", rel_tol=0.05, note="bisection to 1e-3, slosh state carried")
            for i, a in enumerate(s.a_max)]
    ours, old = rows["ours (min-time)"], rows["ours, planned on eq. 19"]
    out += [
        compare("sec5_min_time.peak_eq18", "min-time plan: max slosh in eq. 18 (consistent), limit 0.08 rad", None,
                ours.peak_motion, "rad", note="planned on the LTV pendulum, eq.-18 checked"),
        compare("sec5_min_time.residual_eq18", "min-time plan: residual in eq. 18, limit 0.08 rad", None,
                ours.residual, "rad", note=f"motion {ours.duration:.3f} s"),
        compare("sec5_min_time.eq19_plan_peak_eq18", "the eq.-19 min-time plan's max slosh in eq. 18 (limit 0.08)",
                None, old.peak_motion, "rad", note=f"residual {old.residual:.3f} rad: eq. 19 is not enough "
                "on this steep path"),
    ]
    pw, bound = rows["paper-piecewise"], rows["slosh lower bound"]
    out += [
        Entry("goal.min_time_vs_piecewise", "issue #4 goal: ours <= 0.4 x the paper's piecewise time (searched)",
              "<= 0.4", f"{ours.duration / pw.duration:.3f}", "1", ours.duration <= 0.4 * pw.duration,
              f"the slosh lower bound ({bound.duration:.3f} s) is {bound.duration / pw.duration:.3f} x: no plan that "
              "stops at the corners (the path's corners are sharp) can meet 0.4 x at these limits"),
        compare("sec5_min_time.slosh_lower_bound", "relaxed slosh-aware lower bound on the motion time", None,
                bound.duration, "s", note=f"ours {ours.duration:.3f} s is "
                f"{100 * (ours.duration / bound.duration - 1):.1f} % above it; Ruckig's slosh-free bound "
                f"{rows['lower bound'].duration:.3f} s"),
    ]
    g = rows["paper-global"]
    out.append(Entry("fig12_13.global_vs_piecewise", "which plan is faster at equal phi_max = 0.08 rad",
                     "piecewise (sec. 5.2.1 b)", f"global {g.duration:.3f} s vs piecewise {pw.duration:.3f} s", "s",
                     g.duration >= pw.duration, "global with corrected corners (the printed one is not executable)"))
    return out


def entries() -> list[Entry]:
    return _plans() + _experiment()
