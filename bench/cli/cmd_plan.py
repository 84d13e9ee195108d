"""`bench plan path|timing SCENARIO`: run one planner stage alone and write its outputs."""

from __future__ import annotations

import argparse
import json
import math
import time
from pathlib import Path

from bench.cli import CliError

NAME = "plan"
HELP = "run the path planner (GA-IPSO) or the timing planner on a scenario and write its plots"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("stage", choices=["path", "timing"], help="which planner stage")
    p.add_argument("scenario", help="scenario name (e.g. water_tank) or path to a .toml file")
    p.add_argument("--out", default=None, help="output folder (default runs/<scenario>/plan-<stage>/)")
    p.add_argument("--phi-max", type=float, default=0.08, help="timing: slosh limit while moving, rad")
    p.add_argument("--phi-res", type=float, default=None, help="timing: residual slosh limit, rad (default phi-max)")


def _clean(x):
    """JSON without NaN: None where a value does not exist."""
    if isinstance(x, float):
        return None if math.isnan(x) else x
    if isinstance(x, dict):
        return {k: _clean(v) for k, v in x.items()}
    if isinstance(x, list | tuple):
        return [_clean(v) for v in x]
    return x


def run_timing(args: argparse.Namespace) -> int:
    import scenarios
    from bench.record.timing_plots import write_all
    from planner.min_time import plan_min_time
    from planner.timing_study import StudyConfig, comparison, experiment_53, table_markdown

    sc = scenarios.load(args.scenario)
    if sc.path is None or sc.timing is None:
        raise CliError(f"scenario {sc.name!r} has no [path] or [timing] section (`plan timing` times the arm's "
                       "segment path, e.g. water_tank)")
    if not (0.0 < args.phi_max <= 1.0):
        raise CliError(f"--phi-max = {args.phi_max}: must be in (0, 1] rad")
    out = Path(args.out or f"runs/{sc.name}/plan-timing")
    cfg = StudyConfig.from_scenario(sc, args.phi_max, args.phi_res)
    t0 = time.perf_counter()
    plan = plan_min_time(cfg.params, cfg.lengths, cfg.angles, cfg.limits)
    plan_s = time.perf_counter() - t0
    rows = comparison(cfg)
    by = {r.name: r for r in rows}
    ours = by["ours (min-time)"].duration
    ratios = {"ours_over_paper_piecewise_searched": ours / by["paper-piecewise"].duration,
              "ours_over_paper_piecewise_stated": ours / by["paper-piecewise (stated accelerations)"].duration,
              "ours_over_paper_2_91_s": ours / 2.91,
              "ours_over_ruckig_zv": ours / by["ruckig+zv"].duration,
              "ours_over_slosh_lower_bound": ours / by["slosh lower bound"].duration,
              "slosh_lower_bound_over_paper_piecewise_searched": by["slosh lower bound"].duration
              / by["paper-piecewise"].duration}
    doc = {"scenario": sc.name, "model": {"omega_n": cfg.params.omega_n, "zeta": cfg.params.zeta,
                                          "pendulum_length": cfg.params.length, "reading": "consistent eq. 19"},
           "limits": vars(cfg.limits), "table": [r.as_dict() for r in rows], "ratios": ratios,
           "min_time_plan": {"segment_durations": [p.duration for p in plan.profiles], "duration": plan.duration,
                             "lower_bound": plan.lower_bound, "gap": plan.gap, "lp_solves": plan.lp_solves,
                             "corner_residual": plan.corner_residual, "plan_seconds": plan_s},
           "experiment_53": experiment_53(cfg)}
    out.mkdir(parents=True, exist_ok=True)
    (out / "timing.json").write_text(json.dumps(_clean(doc), indent=2) + "\n")
    table = table_markdown(rows, cfg)
    (out / "table.md").write_text(table)
    pngs = write_all(out, rows, cfg.limits.phi_max)
    print(table)
    print("ratios: " + ", ".join(f"{k} = {v:.3f}" for k, v in ratios.items()))
    print(f"wrote {out / 'timing.json'}, {out / 'table.md'}, " + ", ".join(str(p) for p in pngs))
    return 0


def run(args: argparse.Namespace) -> int:
    if args.stage == "timing":
        return run_timing(args)
    from bench.planning.path_case import run_path

    return run_path(args)
