"""Replication of the paper's path planning (secs. 3-4, Tables 1-2) by our GA-IPSO and standard PSO.

Computed quickly on the paper's case (its start, goal, gamma0, r = 430 mm, our catalogue-cup layout
and the 4-UPU model's singular set, which this path never meets): seeds 0-1 for every entry.
benchmarks/path_tables.md has the 10-seed tables. Fitness is eq. 17 in steps (1 mm, 0.1 deg). Each
swarm entry is pinned to two standard errors over its seeds: the runs are bit-for-bit reproducible,
but another random stream moves them that much.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from bench.replication import Entry, Pin, compare, count, cpu_time, exact, given, seeded
from planner.path.layout import DEG, MM, PAPER_CASE, TILT_STEP, PlannerParams
from planner.studies.convergence import (
    READINGS,
    first_reach,
    full_run,
    improvements,
    stop_each,
    stop_window,
)
from planner.studies.path_cases import DELTAS, delta1_optimum, run_seeds
from robots.upu.singularity import UpuSingularSet

UPU = UpuSingularSet()  # the paper's case has no synthetic band: the model's singular set

PAPER_T1 = {
    1.0: (553, 1182, 178),
    0.8: (488, 1022, 149),
    0.5: (413, 926, 132),
    0.2: (387, 774, 110),
    0.0: (321, 664, 80),
}
PAPER_T2 = {"pso": (791, 1673, 141), "gaipso": (413, 926, 132)}
SEEDS = (0, 1)
TIME_NOTE = (
    "CPU seconds of one run, ours numpy on one core, the paper's MATLAB cputime on a Xeon E5 2.10 "
    "GHz: not expected to agree (ours: <= 1 s a run)"
)
SEEDS_NOTE = f"mean of seeds {SEEDS} (benchmarks/path_tables.md: 10 seeds)"


def _key(d: float) -> str:
    return f"{d:g}"


def _pin(values, resolution: float):
    return seeded(values, SEEDS, resolution)


def _claim(both: dict) -> list[Entry]:
    """Table 2's claim that GA-IPSO needs fewer iterations than standard PSO, with a better
    fitness."""
    (ps, pr), (gs, gr) = both["pso"], both["gaipso"]
    it_p, it_g = np.mean(ps.iterations), np.mean(gs.iterations)
    reach = [first_reach(g.swarm.history, p.swarm.best_cost) for g, p in zip(gr, pr, strict=True)]
    lit = {m: [stop_each(r.swarm.history, 2) for r in runs] for m, (_, runs) in both.items()}
    imp = [improvements(g.swarm) for g in gr]
    ratio_i = [g / p for g, p in zip(gs.iterations, ps.iterations, strict=True)]
    ratio_f = [g / p for g, p in zip(gs.fitness, ps.fitness, strict=True)]
    ref = "benchmarks/path_tables.md, Convergence"
    return [
        compare(
            "table2.iteration_ratio",
            "GA-IPSO / standard PSO iterations to termination, delta = 0.5",
            413 / 791,
            it_g / it_p,
            "1",
            rel_tol=0.2,
            pin=_pin(ratio_i, 0.01),
            note=f"{SEEDS_NOTE}; ours {it_g:.1f} / {it_p:.1f} with the 50-iteration window. No "
            "stop-rule reading gives GA-IPSO fewer iterations with a no worse fitness (11 "
            f"readings, 10 seeds: {ref}): PSO stalls first, at a worse G",
        ),
        compare(
            "table2.fitness_ratio",
            "GA-IPSO / standard PSO best G at termination, delta = 0.5",
            132 / 141,
            np.mean(gs.fitness) / np.mean(ps.fitness),
            "1",
            rel_tol=0.05,
            pin=_pin(ratio_f, 1e-3),
            note=f"{SEEDS_NOTE}. Agrees, but the gap is the 1 mm staircase of 180 rounded control "
            "points, which GA-IPSO's reduction to 60 removes: output B-spline path G ratio "
            f"{np.mean(gs.path_cost) / np.mean(ps.path_cost):.4f}",
        ),
        compare(
            "table2.gaipso.iterations_literal_rule",
            "GA-IPSO iterations, stop when the best improves < 1 in "
            "each of two successive iterations (sec. 4c read literally)",
            413,
            float(np.mean(lit["gaipso"])),
            "1",
            rel_tol=0.2,
            pin=_pin(lit["gaipso"], 1.0),
            note=f"{SEEDS_NOTE}; standard PSO {np.mean(lit['pso']):.1f} (paper 791): both stop at "
            "once",
        ),
        compare(
            "table2.gaipso.iterations_to_pso_fitness",
            "GA-IPSO iterations to first reach standard PSO's final best G (same seed)",
            None,
            float(np.mean(reach)),
            "1",
            pin=_pin(reach, 1.0),
            note=f"{SEEDS_NOTE}; standard PSO needed {it_p:.1f} iterations to stop there. The "
            "paper prints no such "
            f"measure; this is the reading under which GA-IPSO is faster ({ref})",
        ),
        compare(
            "sec3.gaipso.best_improvements_by_moves",
            "GA-IPSO global-best improvements not at a reduction step",
            None,
            float(sum(b for _, b in imp)),
            "1",
            pin=count("an integer count over the seeded runs: exact"),
            note=f"{SEEDS_NOTE}, of {sum(a for a, _ in imp)} improvements: all the gain is from "
            "deleting control points (eq. 16); IPSO gains and the GA alone end worse than "
            f"standard PSO (ablation in {ref})",
        ),
    ]


def _table1(t1: dict, opt_mm: float) -> list[Entry]:
    """Table 1 per delta (iterations, CPU time, fitness), its trend, and the delta = 1 optimum
    beside it."""
    out: list[Entry] = []
    for d in DELTAS:
        st = t1[d]
        it, t, f = PAPER_T1[d]
        out.append(
            compare(
                f"table1.delta_{_key(d)}.fitness",
                f"GA-IPSO best G at delta = {d:g}",
                f,
                np.mean(st.fitness),
                "steps",
                rel_tol=0.1,
                pin=_pin(st.fitness, 0.01),
                note=f"{SEEDS_NOTE}; the swarm's G on its rounded control polygon, the paper's "
                f"measure; output B-spline path G {np.mean(st.path_cost):.2f}",
            )
        )
        out.append(
            compare(
                f"table1.delta_{_key(d)}.iterations",
                f"GA-IPSO iterations at delta = {d:g}",
                it,
                np.mean(st.iterations),
                "1",
                rel_tol=0.2,
                pin=_pin(st.iterations, 1.0),
                note=SEEDS_NOTE,
            )
        )
        out.append(
            compare(
                f"table1.delta_{_key(d)}.time",
                f"GA-IPSO CPU time at delta = {d:g}",
                t,
                np.mean(st.cpu),
                "s",
                rel_tol=0.5,
                pin=cpu_time(),
                note=f"{SEEDS_NOTE}; {TIME_NOTE}",
            )
        )
    claim = (
        "'with the decrease of delta, the number of iterations, calculation time and fitness are "
        "significantly improved' (sec. 4)"
    )
    for k, (name, col) in enumerate(
        (("iterations", "iterations"), ("time", "cpu"), ("fitness", "fitness"))
    ):
        paper = [PAPER_T1[d][k] for d in DELTAS]
        ours = [float(np.mean(getattr(t1[d], col))) for d in DELTAS]
        falls = sum(b < a for a, b in zip(ours, ours[1:], strict=False))
        extra = ""
        if name == "fitness":
            extra = (
                "; by construction here: the model's singular set is never met, the path never "
                "tilts, so G = delta x length and falls with delta whatever the swarm does"
            )
        quantity = f"steps of delta = 1 -> 0.8 -> 0.5 -> 0.2 -> 0 where the mean {name} falls"
        note = (
            f"{claim}; paper {' > '.join(f'{v:g}' for v in paper)}, ours "
            f"{', '.join(f'{v:.4g}' for v in ours)}"
        )
        if (
            name == "time"
        ):  # CPU seconds of a shared machine: their order is not reproducible, so not judged
            out.append(
                compare(
                    f"table1.trend.{name}",
                    quantity,
                    None,
                    float(falls),
                    "of 4",
                    pin=Pin(
                        abs=4.0, basis="the order of CPU times on a shared machine: not pinned"
                    ),
                    note=f"{note}. Not judged: neighbouring times differ by less than the "
                    "run-to-run spread of CPU time under load (two runs here swapped delta = 0.8 "
                    "and 0.5); the paper's times follow its iterations (1.9-2.3 s each), and ours "
                    "follow our iterations, whose trend is table1.trend.iterations",
                )
            )
            continue
        out.append(
            compare(
                f"table1.trend.{name}",
                quantity,
                4,
                float(falls),
                "of 4",
                abs_tol=0,
                pin=count("an integer count of falls between seeded means"),
                note=note + extra,
            )
        )
    f1 = float(np.mean(t1[1.0].fitness))
    out.append(
        compare(
            "table1.delta_1.optimum_length",
            "certified shortest path around the safety disk",
            None,
            opt_mm,
            "mm",
            pin=exact("tangent-arc-tangent in closed form"),
            note="a lower bound on every path's length, so on the delta = 1 fitness (the length "
            "of the rounded control polygon in 1 mm steps): the paper's 178 is "
            f"{100 * (178 / opt_mm - 1):.1f} % above it, our swarm's {f1:.1f} "
            f"(table1.delta_1.fitness, the same measure) {100 * (f1 / opt_mm - 1):.1f} %. 178 is a "
            "possible fitness, not a shortest path; that it exceeds the 0.174 m of the paper's "
            "delta = 0.5 path (sec. 5.2) compares a polygon with a fitted curve",
        )
    )
    return out


def entries() -> list[Entry]:
    out: list[Entry] = []
    case = PAPER_CASE
    both = {m: run_seeds(case, m, 0.5, SEEDS, mechanism=UPU) for m in ("pso", "gaipso")}
    t2 = {m: v[0] for m, v in both.items()}
    for m, st in t2.items():
        it, t, f = PAPER_T2[m]
        name = "GA-IPSO" if m == "gaipso" else "standard PSO"
        out.append(
            compare(
                f"table2.{m}.iterations",
                f"{name} iterations, delta = 0.5",
                it,
                np.mean(st.iterations),
                "1",
                rel_tol=0.2,
                pin=_pin(st.iterations, 1.0),
                note=f"{SEEDS_NOTE}; stop when the best G improves < 1 step over 50 "
                "iterations (the paper's literal 'two successive iterations' stops at iteration 3; "
                "windows 2-50 in benchmarks/path_tables.md)",
            )
        )
        out.append(
            compare(
                f"table2.{m}.fitness",
                f"{name} best G, delta = 0.5",
                f,
                np.mean(st.fitness),
                "steps",
                rel_tol=0.1,
                pin=_pin(st.fitness, 0.01),
                note=f"{SEEDS_NOTE}; the swarm's G on its control polygon. The model's "
                "singular set is never met, so phi = 0 and G = 0.5 psi; the paper's 132 needs phi "
                "= 90",
            )
        )
        out.append(
            compare(
                f"table2.{m}.time",
                f"{name} CPU time, delta = 0.5",
                t,
                np.mean(st.cpu),
                "s",
                rel_tol=0.5,
                pin=cpu_time(),
                note=f"{SEEDS_NOTE}; {TIME_NOTE}",
            )
        )
    out += _claim(both)
    t1 = {
        d: t2["gaipso"] if d == 0.5 else run_seeds(case, "gaipso", d, SEEDS, mechanism=UPU)[0]
        for d in DELTAS
    }
    out += _table1(t1, delta1_optimum(case).length / MM)
    p = PlannerParams()
    out.append(
        given(
            "sec4.zeta_plus",
            "gain increase factor zeta+",
            0.8,
            p.zeta_plus,
            "1",
            pin=exact(),
            note="printed 0.8 (with zeta- = 0.2) contradicts the stated 0 < zeta- < 1 < zeta+; "
            "ours 1/0.8 so one grow and one shrink cancel. Either way the gains do not adapt: "
            "successive cosines agree in sign almost always, so ours sit at the 1.6 cap and the "
            "printed ones at 0 (sec4.zeta_printed.gaipso_iterations runs the printed pair)",
        )
    )
    printed = [
        full_run(
            case,
            READINGS["printed zeta (0.8, 0.2), Delta unbounded"],
            s,
            replace(p, max_iter=300),
            mechanism=UPU,
        )
        for s in SEEDS
    ]
    stops = [stop_window(r.history, p.stall_window) for r in printed]
    out.append(
        compare(
            "sec4.zeta_printed.gaipso_iterations",
            "GA-IPSO iterations with the printed zeta (0.8, 0.2), gains unbounded, delta = 0.5",
            PAPER_T2["gaipso"][0],
            float(np.mean(stops)),
            "1",
            rel_tol=0.2,
            pin=_pin(stops, 1.0),
            note=f"{SEEDS_NOTE}, 50-iteration window; best G "
            f"{np.mean([r.history[k - 1] for r, k in zip(printed, stops, strict=True)]):.2f}. "
            "Every gain shrinks to 0, so the swarm freezes and only crossover, mutation and the "
            "reduction move it; still no fewer iterations than standard PSO "
            "(benchmarks/path_tables.md, Convergence)",
        )
    )
    out.append(
        given(
            "sec4.zeta_minus",
            "gain decrease factor zeta-",
            0.2,
            p.zeta_minus,
            "1",
            pin=exact(),
            note="printed 0.2; ours 0.8 (see sec4.zeta_plus)",
        )
    )
    out.append(
        given(
            "sec4.tilt_step",
            "angle observer increment",
            0.1,
            TILT_STEP / DEG,
            "deg",
            pin=exact(),
            note="taken as printed; the paper names it nabla_2 and the 1 mm distance increment "
            f"nabla_1 in sec. 4c, the other way round from secs. 3.2-3.3; ours {TILT_STEP:.6f} rad",
        )
    )
    return out
