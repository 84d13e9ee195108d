"""Tables 1-2 of the paper for our planner, the optimum ratios, the model's singular margin over the
workspace, Figs. 8-10 analogues, and the convergence study (ablation, readings, stop rules, common
targets). Writes benchmarks/path_tables.md, path_results.json and benchmarks/figures/path_*.png.

    OMP_NUM_THREADS=1 .venv/bin/python benchmarks/path_tables.py [--seeds 10] [--workers 2]
"""

from __future__ import annotations

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")

import argparse  # noqa: E402
import json  # noqa: E402
import time  # noqa: E402
from dataclasses import asdict, replace  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

from bench.record.path_plots import plot_paths, plot_tilt  # noqa: E402
from planner.studies.convergence import (  # noqa: E402
    ABLATION,
    READINGS,
    Job,
    apply_rule,
    first_reach,
    improvements,
    run_jobs,
    stop_rules,
    stop_window,
)
from planner.studies.path_cases import DELTAS, delta1_optimum, lattice_for, run_seeds  # noqa: E402
from robots.upu.singularity import UpuSingularSet  # noqa: E402

UPU = UpuSingularSet()  # the model's singular set, for the cases without a synthetic band
from planner.path.layout import CROSSING_CASE, DEG, MM, PAPER_CASE, PlannerParams  # noqa: E402

HERE = Path(__file__).resolve().parent
PAPER_T1 = {
    1.0: (553, 1182, 178),
    0.8: (488, 1022, 149),
    0.5: (413, 926, 132),
    0.2: (387, 774, 110),
    0.0: (321, 664, 80),
}
PAPER_T2 = {"pso": (791, 1673, 141), "gaipso": (413, 926, 132)}


def ms(st, name: str, fmt: str = ".1f") -> str:
    m, s = st.mean_sd(name)
    return f"{m:{fmt}} ± {s:{fmt}}"


def model_margin_min() -> float:
    """Smallest 4-UPU singularity margin over the paper's workspace at gamma <= 20 deg, 1 mm x
    0.5 deg grid."""
    from robots.upu.singularity import singularity_margin as model_margin

    ox = np.arange(-150, -49) * MM
    oz = np.arange(-825, -424) * MM
    g = np.arange(-28, 62.01, 0.5) * DEG
    return float(min(np.min(model_margin(ox[:, None], oz[None, :], gi)) for gi in g))


def _reach(runs, target: float) -> tuple[str, list[int | None]]:
    r = [first_reach(x.history, target) for x in runs]
    ok = [v for v in r if v is not None]
    never = len(r) - len(ok)
    text = "never" if not ok else f"{np.mean(ok):.1f}" + (f" ({never} never)" if never else "")
    return text, r


def convergence(seeds: tuple[int, ...], workers: int, lattice: float) -> tuple[list[str], dict]:
    """The convergence study: ablation, readings of the paper, stop-rule sensitivity and common
    fitness targets, paper case, delta = 0.5; every run to 1000 iterations, stop rules applied to
    its record afterwards (exact)."""
    base = PlannerParams()
    jobs = {name: Job(v) for name, v in ABLATION.items()}
    jobs |= {name: Job(v) for name, v in READINGS.items()}
    sched = {
        f"GA-IPSO, reduce every {e} iterations": Job(
            ABLATION["IPSO + GA + reduction = GA-IPSO"], replace(base, reduce_every=e)
        )
        for e in (1, 2, 10)
    }
    jobs |= sched
    jobs["PSO with n = 60 control points from the start"] = Job(None, n=60)
    runs = run_jobs(PAPER_CASE, jobs, seeds, workers, mechanism=UPU)
    pso_runs, ga_runs = runs["PSO (eqs. 9-12)"], runs["IPSO + GA + reduction = GA-IPSO"]
    w50 = lambda r: stop_window(r.history, base.stall_window)  # noqa: E731
    pso_final = float(np.mean(apply_rule(pso_runs, w50).fitness))
    targets = {
        "PSO's final (W = 50)": pso_final,
        "1.05 x lattice": 1.05 * lattice,
        "1.01 x lattice": 1.01 * lattice,
    }
    out: dict = {"pso_final_mean": pso_final, "lattice": lattice, "targets": targets, "rows": {}}
    head = (
        "| variant | best G at 1000 | stop W = 50: iterations / G | "
        + " | ".join(f"first reach {k} = {v:.2f}" for k, v in targets.items())
        + " | best improvements (of them not at a reduction step) |"
    )
    md = [
        "## Convergence (does GA-IPSO need fewer iterations than PSO?)",
        "",
        f"Case `paper`, delta = 0.5, seeds {seeds[0]}..{seeds[-1]}, mean over seeds. Every run "
        "goes to 1000 iterations and each stop rule is applied to its record afterwards: exact, "
        "since a stop rule only reads the history (the stopped run is the full run cut short). "
        "'first reach' = the first iteration whose best G is <= the target (lattice optimum G = "
        f"{lattice:.3f}, an upper bound; mean over the seeds that reach it).",
        "",
        "### Ablation (components added one at a time; our parameters, zeta = 1.25 / 0.8)",
        "",
        head,
        "|---|---|---|---|---|---|---|",
    ]

    def row(name: str) -> str:
        rs = runs[name]
        st = apply_rule(rs, w50)
        reach = {k: _reach(rs, t) for k, t in targets.items()}
        imp = [improvements(r) for r in rs]
        out["rows"][name] = {
            "final": [r.history[-1] for r in rs],
            "stop50_iterations": st.iterations,
            "stop50_fitness": st.fitness,
            "reach": {k: v[1] for k, v in reach.items()},
            "improvements": imp,
        }
        i, f = st.mean()
        return (
            f"| {name} | {np.mean([r.history[-1] for r in rs]):.2f} | {i:.1f} / {f:.2f} | "
            + " | ".join(v[0] for v in reach.values())
            + f" | {np.mean([a for a, _ in imp]):.1f} ({np.mean([b for _, b in imp]):.1f}) |"
        )

    md += [row(n) for n in ABLATION]
    md += [
        "",
        "### Other readings of the paper (GA-IPSO with one thing changed)",
        "",
        head,
        "|---|---|---|---|---|---|---|",
    ]
    md += [row(n) for n in READINGS]
    md += [
        "",
        "### Our unspecified choices (the reduction schedule; standard PSO's dimension)",
        "",
        head,
        "|---|---|---|---|---|---|---|",
    ]
    md += [row(n) for n in (*sched, "PSO with n = 60 control points from the start")]
    rules = stop_rules()
    md += [
        "",
        "### Stop-rule readings: iterations / best G at the stop (both methods under the same "
        "rule)",
        "",
        "| rule | standard PSO | GA-IPSO | GA-IPSO fewer iterations (seeds fewer / equal / more) "
        "| G no worse |",
        "|---|---|---|---|---|",
    ]
    out["stop_rules"] = {}
    for name, rule in rules.items():
        a, b = apply_rule(pso_runs, rule), apply_rule(ga_runs, rule)
        (ia, fa), (ib, fb) = a.mean(), b.mean()
        d = np.sign(np.asarray(b.iterations) - np.asarray(a.iterations))
        out["stop_rules"][name] = {
            "pso": {"iterations": a.iterations, "fitness": a.fitness},
            "gaipso": {"iterations": b.iterations, "fitness": b.fitness},
        }
        md.append(
            f"| {name} | {ia:.1f} / {fa:.2f} | {ib:.1f} / {fb:.2f} | {'yes' if ib < ia else 'NO'} "
            f"({int(np.sum(d < 0))} / {int(np.sum(d == 0))} / {int(np.sum(d > 0))}) | "
            f"{'yes' if fb <= fa else 'NO'} |"
        )
    rows = out["rows"]
    fewer = [
        n
        for n, v in out["stop_rules"].items()
        if np.mean(v["gaipso"]["iterations"]) < np.mean(v["pso"]["iterations"])
        and np.mean(v["gaipso"]["fitness"]) <= np.mean(v["pso"]["fitness"])
    ]
    imp = rows["IPSO + GA + reduction = GA-IPSO"]["improvements"]
    t0 = next(iter(targets))
    ga_reach = [v for v in rows["IPSO + GA + reduction = GA-IPSO"]["reach"][t0] if v is not None]

    def fin(name: str) -> float:
        return float(np.mean(rows[name]["final"]))

    first_g60 = np.mean(
        [r.history[0] for r in runs["PSO with n = 60 control points from the start"]]
    )

    def reach_txt(name: str, key: str) -> str:
        return _reach(runs[name], targets[key])[0]

    d1 = np.sign(
        np.asarray(rows["GA-IPSO, reduce every 1 iterations"]["stop50_iterations"])
        - np.asarray(rows["PSO (eqs. 9-12)"]["stop50_iterations"])
    )
    r1 = (int(np.sum(d1 < 0)), int(np.sum(d1 == 0)), int(np.sum(d1 > 0)))
    n60 = [r.n_history.index(60) + 1 for r in ga_runs if 60 in r.n_history]
    same = [
        n
        for n, v in out["stop_rules"].items()
        if v["gaipso"]["iterations"] == v["pso"]["iterations"]
    ]
    md += [
        "",
        "### What this says",
        "",
        f"- Iterations to termination: under {len(fewer)} of the {len(rules)} stop-rule readings "
        "does GA-IPSO stop in fewer iterations (mean) with a best G no worse"
        + (f" ({', '.join(fewer)})" if fewer else "")
        + f". Under {len(same)} readings both stop at the same iteration on every seed (the short "
        "windows and the literal 'two successive iterations': within the first few iterations, "
        "long before either converges); under the others GA-IPSO stops later. The paper's 413 vs "
        "791 is not reproduced on any reading: a stall rule rewards the method that stalls, and "
        "standard PSO stalls first, at a worse G.",
        f"- Iterations to a common target: GA-IPSO first reaches PSO's final G ({pso_final:.2f}) "
        f"after {np.mean(ga_reach):.1f} iterations; PSO itself first reaches that mean after "
        f"{reach_txt('PSO (eqs. 9-12)', t0)} within 1000. Within 5 % of the lattice optimum: "
        f"GA-IPSO {reach_txt('IPSO + GA + reduction = GA-IPSO', '1.05 x lattice')}, PSO "
        f"{reach_txt('PSO (eqs. 9-12)', '1.05 x lattice')}.",
        f"- Which component does it: the random dimensionality reduction. {sum(b for _, b in imp)} "
        f"of GA-IPSO's {sum(a for a, _ in imp)} improvements of the global best (all seeds) came "
        "from the swarm's moves; the rest happened at a reduction step (deleting points of the "
        "best). Without the reduction, best G at 1000 iterations: IPSO "
        f"{fin('IPSO (eqs. 13-16 gains)'):.2f}, IPSO + GA {fin('IPSO + GA'):.2f}, PSO + GA "
        f"{fin('PSO + GA'):.2f}, against standard PSO {fin('PSO (eqs. 9-12)'):.2f}: the adaptive "
        "gains and the GA each make the swarm worse on this problem (180 rounded points on a 163 "
        "mm path are a 1 mm staircase; a move either rounds back or lengthens it). PSO + "
        f"reduction alone: {fin('PSO + reduction'):.2f} at 1000, first reach of PSO's final G "
        f"after {reach_txt('PSO + reduction', t0)} iterations (GA-IPSO {np.mean(ga_reach):.1f}).",
        "- The reduction is also what costs GA-IPSO iterations to termination: its best keeps "
        "improving by >= 1 step per 50 iterations until n reaches 60 (iteration "
        f"{min(n60)}..{max(n60)} with our schedule, one block of <= 10 points every 5 iterations), "
        "then it stalls. The paper gives no schedule; with one block every iteration GA-IPSO "
        "stops after "
        f"{np.mean(rows['GA-IPSO, reduce every 1 iterations']['stop50_iterations']):.1f} "
        f"iterations (PSO {np.mean(rows['PSO (eqs. 9-12)']['stop50_iterations']):.1f}; per seed "
        f"GA-IPSO fewer / equal / more: {r1[0]} / {r1[1]} / {r1[2]}): the termination count is set "
        "by that unstated schedule, not by the optimiser's search, so we report it and do not "
        "pick it.",
        "- The fitness gap is the staircase too: standard PSO on 60 control points from the start "
        f"has best G {first_g60:.2f} after one iteration, better than either method on 180; the "
        "output B-spline paths of both methods have nearly the same G (Table 2, path G).",
        "",
    ]
    return md, out


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument(
        "--workers",
        type=int,
        default=1,
        help="processes for the convergence section (no CPU times)",
    )
    args = ap.parse_args()
    seeds = tuple(range(args.seeds))
    t_start = time.time()
    out: dict = {"seeds": list(seeds), "cases": {}}
    md = [
        "# Path planning: Tables 1-2, optimum ratios, figures",
        "",
        "Generated by `OMP_NUM_THREADS=1 .venv/bin/python benchmarks/path_tables.py --seeds "
        f"{len(seeds)}` (one core). Mean ± sd over seeds "
        + f"{seeds[0]}..{seeds[-1]}. Fitness = the swarm's best G (eq. 17 on "
        "the control polygon, steps of 1 mm and 0.1 deg); path G = eq. 17 on the output B-spline "
        "path. CPU = process time of the swarm. See docs/path_planning.md for every choice.",
        "",
    ]
    margin = model_margin_min()
    md += [
        "4-UPU model (robots.upu): smallest singularity margin over the whole workspace (1 mm x "
        f"0.5 deg grid, all of gamma in [-28, 62] deg) = **{margin:.3f}** > band 0.1, so no start, "
        "goal or gamma0 inside the workspace meets the model's singular set; the crossing case "
        "uses a synthetic plane of deflection.",
        "",
    ]
    out["model_margin_min"] = margin
    for case in (PAPER_CASE, CROSSING_CASE):
        c: dict = {"table1": {}, "table2": {}}
        opt1 = delta1_optimum(case)
        c["optimum_delta1_length_mm"] = opt1.length / MM
        c["optimum_delta1_certified"] = opt1.certified
        md += [
            f"## Case `{case.name}`",
            "",
            f"start {np.round(case.start_xz / MM, 1).tolist()} mm, goal "
            f"{np.round(case.goal_xz / MM, 1).tolist()} mm, gamma0 {case.gamma0 / DEG:.1f} deg, "
            f"cup rim corner {np.round(case.cup.vertices[0] / MM).tolist()} mm, r "
            f"{case.r / MM:.0f} mm; singular set: "
            + (
                "4-UPU model band 0.1"
                if case.band is None
                else f"plane band, half width {case.band.half_width / DEG:.1f} deg"
            ),
            "",
            "### Table 1 (GA-IPSO, 40 particles)",
            "",
            "| delta | iterations | CPU (s) | fitness | path G | path length (mm) | tilt steps "
            "| paper it / s / fitness |",
            "|---|---|---|---|---|---|---|---|",
        ]
        runs_by_delta = {}
        for d in DELTAS:
            st, runs = run_seeds(case, "gaipso", d, seeds, mechanism=UPU)
            runs_by_delta[d] = runs
            c["table1"][str(d)] = asdict(st)
            pi, pt, pf = PAPER_T1[d]
            md.append(
                f"| {d:g} | {ms(st, 'iterations')} | {ms(st, 'cpu', '.3f')} | "
                f"{ms(st, 'fitness', '.2f')} | {ms(st, 'path_cost', '.2f')} | "
                f"{np.mean(st.length) / MM:.2f} | {ms(st, 'tilt_steps')} | {pi} / {pt} / {pf} |"
            )
        pso_st, pso_runs = run_seeds(case, "pso", 0.5, seeds, mechanism=UPU)
        ga_st, ga_runs = run_seeds(case, "gaipso", 0.5, seeds, mechanism=UPU)
        reach = [
            next((i + 1 for i, h in enumerate(g.swarm.history) if h <= q.swarm.best_cost), None)
            for g, q in zip(ga_runs, pso_runs, strict=True)
        ]
        c["table2"] = {"pso": asdict(pso_st), "gaipso": asdict(ga_st)}
        md += [
            "",
            "### Table 2 (delta = 0.5)",
            "",
            "| method | iterations | CPU (s) | fitness | path G | paper it / s / fitness |",
            "|---|---|---|---|---|---|",
        ]
        for name, st in (("Standard PSO", pso_st), ("GA-IPSO", ga_st)):
            pi, pt, pf = PAPER_T2["pso" if name.startswith("Standard") else "gaipso"]
            md.append(
                f"| {name} | {ms(st, 'iterations')} | {ms(st, 'cpu', '.3f')} | "
                f"{ms(st, 'fitness', '.2f')} | {ms(st, 'path_cost', '.2f')} | {pi} / {pt} / {pf} |"
            )
        fewer = np.mean(ga_st.iterations) < np.mean(pso_st.iterations)
        no_worse = np.mean(ga_st.fitness) <= np.mean(pso_st.fitness)
        no_worse_path = np.mean(ga_st.path_cost) <= np.mean(pso_st.path_cost)
        t0 = time.time()
        lat = lattice_for(case, 0.5, UPU)
        t_lat = time.time() - t0
        phi_min = lattice_for(case, 0.0, UPU).tilt_steps
        lower = (
            0.5 * opt1.length / MM + 0.5 * phi_min
        )  # each term at its own minimum: a lower bound
        g1 = np.asarray(c["table1"]["1.0"]["path_cost"])
        f1 = np.asarray(c["table1"]["1.0"]["fitness"])
        g5 = np.asarray(ga_st.path_cost)
        f5 = np.asarray(ga_st.fitness)
        L1 = opt1.length / MM
        c.update(
            lattice_delta05=lat.cost,
            lattice_nodes=lat.nodes,
            lattice_seconds=t_lat,
            lower_delta05=lower,
            phi_min=phi_min,
            ratio_delta1_path=(g1 / L1).tolist(),
            ratio_delta1_fitness=(f1 / L1).tolist(),
            ratio_delta05_path=(g5 / lat.cost).tolist(),
            ratio_delta05_fitness=(f5 / lat.cost).tolist(),
            ratio_delta05_path_lower=(g5 / lower).tolist(),
            gaipso_iterations_to_pso_final=reach,
        )
        md += [
            "",
            "### Against the optima",
            "",
            f"- delta = 1: certified tangent-arc-tangent length **{opt1.length / MM:.3f} mm** "
            f"(certified: {opt1.certified}; straight "
            f"{np.hypot(*(case.goal_xz - case.start_xz)) / MM:.3f} mm). GA-IPSO path G / optimum = "
            f"{g1.mean() / (opt1.length / MM):.4f} (max {g1.max() / (opt1.length / MM):.4f}); "
            f"swarm fitness / optimum = {f1.mean() / (opt1.length / MM):.4f}. Goal <= 1.01: "
            f"{'met' if g1.max() / (opt1.length / MM) <= 1.01 else 'NOT met'} (path G).",
            f"- delta = 0.5: lattice optimum G = **{lat.cost:.3f}** ({lat.nodes} nodes, "
            f"{t_lat:.1f} s; length {lat.length / MM:.3f} mm, {lat.tilt_steps:.0f} tilt steps). "
            f"GA-IPSO path G / lattice = {g5.mean() / lat.cost:.4f} (range "
            f"{g5.min() / lat.cost:.4f}..{g5.max() / lat.cost:.4f}); swarm fitness / lattice = "
            f"{f5.mean() / lat.cost:.4f}. The lattice overstates lengths (<= 1.31 %), so it is an "
            f"upper bound; a lower bound is 0.5 L*(delta=1) + 0.5 phi_min = **{lower:.3f}** "
            f"(phi_min = {phi_min:.0f} steps, lattice at delta = 0): GA-IPSO path G / lower bound "
            f"= {g5.mean() / lower:.4f} (max {g5.max() / lower:.4f}).",
            f"- Goals: GA-IPSO fewer iterations than PSO: {'yes' if fewer else 'NO'}; fitness no "
            f"worse: {'yes' if no_worse else 'NO'} (path G no worse: "
            f"{'yes' if no_worse_path else 'NO'}); one GA-IPSO run <= 1 s CPU: max "
            f"{max(max(v['cpu']) for v in c['table1'].values()):.3f} s. PSO stops earlier because "
            "its 180 rounded control points freeze in a staircase; GA-IPSO reaches PSO's final "
            f"fitness (same seed) after {np.mean([r for r in reach if r is not None]):.1f} "
            f"iterations on average ({sum(r is None for r in reach)} seeds never).",
            "",
        ]
        figs = HERE / "figures"
        figs.mkdir(exist_ok=True)
        labelled = [(f"delta = {d:g}", runs_by_delta[d][0].path) for d in DELTAS]
        plot_paths(case, labelled, figs / f"path_{case.name}_fig8.png", reference=opt1.xz)
        plot_tilt(case, labelled, figs / f"path_{case.name}_fig9_tilt_z.png", "z")
        plot_tilt(case, labelled, figs / f"path_{case.name}_fig10_tilt_x.png", "x")
        md += [
            f"![paths](figures/path_{case.name}_fig8.png) ![tilt "
            f"z](figures/path_{case.name}_fig9_tilt_z.png) "
            f"![tilt x](figures/path_{case.name}_fig10_tilt_x.png)",
            "",
        ]
        out["cases"][case.name] = c
    conv_md, out["convergence"] = convergence(
        seeds, args.workers, out["cases"]["paper"]["lattice_delta05"]
    )
    md += conv_md
    md += ["", f"Total benchmark wall time {time.time() - t_start:.0f} s.", ""]
    (HERE / "path_tables.md").write_text("\n".join(md), encoding="utf-8")
    (HERE / "path_results.json").write_text(json.dumps(out, indent=1), encoding="utf-8")
    print("\n".join(md))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
