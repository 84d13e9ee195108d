"""Replication of the paper's path planning (secs. 3-4, Tables 1-2) by our GA-IPSO and standard PSO.

Computed quickly on the paper's case (its start, goal, gamma0, r = 430 mm, our catalogue-cup layout and the
4-UPU model's singular set, which this path never meets): seeds 0-1 for Table 2 and delta = 0.5, seed 0 for the
other deltas. benchmarks/path_tables.md has the 10-seed tables. Fitness is eq. 17 in steps (1 mm, 0.1 deg).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from bench.replication import Entry, compare
from planner.path.convergence import READINGS, first_reach, full_run, improvements, stop_each, stop_window
from planner.path.experiments import DELTAS, delta1_optimum, run_seeds
from planner.path.layout import DEG, MM, PAPER_CASE, PlannerParams

PAPER_T1 = {1.0: (553, 1182, 178), 0.8: (488, 1022, 149), 0.5: (413, 926, 132), 0.2: (387, 774, 110),
            0.0: (321, 664, 80)}
PAPER_T2 = {"pso": (791, 1673, 141), "gaipso": (413, 926, 132)}
SEEDS2 = (0, 1)
TIME_NOTE = ("CPU seconds of one run, ours numpy on one core, the paper's MATLAB cputime on a Xeon E5 2.10 GHz: "
             "not expected to agree (the goal was <= 1 s)")


def _key(d: float) -> str:
    return f"{d:g}"


def _claim(both: dict, seeds_note: str) -> list[Entry]:
    """Issue #5: Table 2's claim that GA-IPSO needs fewer iterations than standard PSO, with a better fitness."""
    (ps, pr), (gs, gr) = both["pso"], both["gaipso"]
    it_p, it_g = np.mean(ps.iterations), np.mean(gs.iterations)
    reach = [first_reach(g.swarm.history, p.swarm.best_cost) for g, p in zip(gr, pr, strict=True)]
    lit = {m: np.mean([stop_each(r.swarm.history, 2) for r in runs]) for m, (_, runs) in both.items()}
    imp = [improvements(g.swarm) for g in gr]
    ref = "benchmarks/path_tables.md, Convergence"
    return [
        compare("table2.iteration_ratio", "GA-IPSO / standard PSO iterations to termination, delta = 0.5",
                413 / 791, it_g / it_p, "1", rel_tol=0.2,
                note=f"{seeds_note}; ours {it_g:.1f} / {it_p:.1f} with the 50-iteration window. No stop-rule reading "
                f"gives GA-IPSO fewer iterations with a no worse fitness (11 readings, 10 seeds: {ref}): PSO "
                "stalls first, at a worse G"),
        compare("table2.fitness_ratio", "GA-IPSO / standard PSO best G at termination, delta = 0.5", 132 / 141,
                np.mean(gs.fitness) / np.mean(ps.fitness), "1", rel_tol=0.05,
                note=f"{seeds_note}. Agrees, but the gap is the 1 mm staircase of 180 rounded control points, which "
                f"GA-IPSO's reduction to 60 removes: output B-spline path G ratio "
                f"{np.mean(gs.path_cost) / np.mean(ps.path_cost):.4f}"),
        compare("table2.gaipso.iterations_literal_rule", "GA-IPSO iterations, stop when the best improves < 1 in "
                "each of two successive iterations (sec. 4c read literally)", 413, lit["gaipso"], "1", rel_tol=0.2,
                note=f"{seeds_note}; standard PSO {lit['pso']:.1f} (paper 791): both stop at once"),
        compare("table2.gaipso.iterations_to_pso_fitness", "GA-IPSO iterations to first reach standard PSO's final "
                "best G (same seed)", None, float(np.mean(reach)), "1",
                note=f"{seeds_note}; standard PSO needed {it_p:.1f} iterations to stop there. The paper prints no such "
                f"measure; this is the reading under which GA-IPSO is faster ({ref})"),
        compare("sec3.gaipso.best_improvements_by_moves", "GA-IPSO global-best improvements not at a reduction step",
                None, float(sum(b for _, b in imp)), "1",
                note=f"{seeds_note}, of {sum(a for a, _ in imp)} improvements: all the gain is from deleting control "
                "points (eq. 16); IPSO gains and the GA alone end worse than standard PSO (ablation in "
                f"{ref})"),
    ]


def entries() -> list[Entry]:
    out: list[Entry] = []
    case = PAPER_CASE
    both = {m: run_seeds(case, m, 0.5, SEEDS2) for m in ("pso", "gaipso")}
    t2 = {m: v[0] for m, v in both.items()}
    seeds_note = f"mean of seeds {SEEDS2} (benchmarks/path_tables.md: 10 seeds)"
    for m, st in t2.items():
        it, t, f = PAPER_T2[m]
        name = "GA-IPSO" if m == "gaipso" else "standard PSO"
        out.append(compare(f"table2.{m}.iterations", f"{name} iterations, delta = 0.5", it, np.mean(st.iterations),
                           "1", rel_tol=0.2, note=f"{seeds_note}; stop when the best G improves < 1 step over 50 "
                           "iterations (the paper's literal 'two successive iterations' stops at iteration 3; "
                           "windows 2-50 in benchmarks/path_tables.md)"))
        out.append(compare(f"table2.{m}.fitness", f"{name} best G, delta = 0.5", f, np.mean(st.fitness), "steps",
                           rel_tol=0.1, note=f"{seeds_note}; the swarm's G on its control polygon. The model's "
                           "singular set is never met, so phi = 0 and G = 0.5 psi; the paper's 132 needs phi = 90"))
        out.append(compare(f"table2.{m}.time", f"{name} CPU time, delta = 0.5", t, np.mean(st.cpu), "s",
                           rel_tol=0.5, note=f"{seeds_note}; {TIME_NOTE}"))
    out += _claim(both, seeds_note)
    for d in DELTAS:
        st = t2["gaipso"] if d == 0.5 else run_seeds(case, "gaipso", d, (0,))[0]
        it, _, f = PAPER_T1[d]
        n = seeds_note if d == 0.5 else "seed 0"
        out.append(compare(f"table1.delta_{_key(d)}.fitness", f"GA-IPSO best G at delta = {d:g}", f,
                           np.mean(st.fitness), "steps", rel_tol=0.1, note=f"{n}; output B-spline path G "
                           f"{np.mean(st.path_cost):.2f}"))
        out.append(compare(f"table1.delta_{_key(d)}.iterations", f"GA-IPSO iterations at delta = {d:g}", it,
                           np.mean(st.iterations), "1", rel_tol=0.2, note=n))
    opt = delta1_optimum(case)
    half = float(np.hypot(*(case.goal_xz - case.start_xz))) / 2
    bound = 2 * case.r * np.arcsin(half / case.r)
    out.append(compare("table1.delta_1.optimum_length", "certified shortest path around the safety disk",
                       PAPER_T1[1.0][2], opt.length / MM, "mm", rel_tol=0.01,
                       note=f"tangent-arc-tangent, certified {opt.certified}. With r = 430 mm and both ends outside, "
                       f"no convex cup can lengthen the 163.25 mm straight path beyond the arc through both ends, "
                       f"{bound / MM:.2f} mm; the paper's delta = 1 fitness 178 cannot be a shortest path "
                       "(and exceeds its own delta = 0.5 path of 174 mm, sec. 5.2)"))
    p = PlannerParams()
    out.append(compare("sec4.zeta_plus", "gain increase factor zeta+", 0.8, p.zeta_plus, "1", abs_tol=0.0,
                       note="printed 0.8 (with zeta- = 0.2) contradicts the stated 0 < zeta- < 1 < zeta+; ours "
                       "1/0.8 so one grow and one shrink cancel. Either way the gains do not adapt: successive "
                       "cosines agree in sign almost always, so ours sit at the 1.6 cap and the printed ones at 0"))
    printed = [full_run(case, READINGS["printed zeta (0.8, 0.2), Delta unbounded"], s, replace(p, max_iter=300))
               for s in SEEDS2]
    stops = [stop_window(r.history, p.stall_window) for r in printed]
    out.append(compare("sec4.zeta_printed.gaipso_iterations", "GA-IPSO iterations with the printed zeta (0.8, 0.2), "
                       "gains unbounded, delta = 0.5", PAPER_T2["gaipso"][0], float(np.mean(stops)), "1", rel_tol=0.2,
                       note=f"mean of seeds {SEEDS2}, 50-iteration window; best G "
                       f"{np.mean([r.history[k - 1] for r, k in zip(printed, stops, strict=True)]):.2f}. Every gain "
                       "shrinks to 0, so the swarm freezes and only crossover, mutation and the reduction move it; "
                       "still no fewer iterations than standard PSO (benchmarks/path_tables.md, Convergence)"))
    out.append(compare("sec4.zeta_minus", "gain decrease factor zeta-", 0.2, p.zeta_minus, "1", abs_tol=0.0,
                       note="printed 0.2; ours 0.8 (see sec4.zeta_plus)"))
    out.append(compare("sec4.tilt_step", "angle observer increment", 0.1, 0.1, "deg", abs_tol=0.0,
                       note=f"the paper names it nabla_2 and the 1 mm distance increment nabla_1 in sec. 4c, the "
                       f"other way round from secs. 3.2-3.3; ours {0.1 * DEG:.6f} rad"))
    return out
