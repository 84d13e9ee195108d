"""`bench plan path|timing SCENARIO`: run one planner stage alone and write its outputs."""

from __future__ import annotations

import argparse
import json
import math
import time
from pathlib import Path

from bench.cli import CliError
from bench.cli.paths import output_folder


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("stage", choices=["path", "timing"], help="which planner stage")
    p.add_argument(
        "scenario",
        nargs="?",
        default=None,
        help="scenario name (e.g. water_tank) or path to a .toml file; `plan timing` without one: "
        "the table over water_tank, water_tank_arcs, water_tank_smooth and pouring",
    )
    p.add_argument(
        "--out",
        type=output_folder(),
        default=None,
        help="output folder (default runs/<scenario>/plan-<stage>/)",
    )
    p.add_argument(
        "--phi-max",
        type=float,
        default=None,
        help="timing: slosh limit while moving, rad (default: the scenario's, 0.08)",
    )
    p.add_argument(
        "--phi-res",
        type=float,
        default=None,
        help="timing: residual slosh limit, rad (default: --phi-max if given, else the scenario's)",
    )


def _clean(x):
    """JSON without NaN: None where a value does not exist."""
    if isinstance(x, float):
        return None if math.isnan(x) else x
    if isinstance(x, dict):
        return {k: _clean(v) for k, v in x.items()}
    if isinstance(x, list | tuple):
        return [_clean(v) for v in x]
    return x


def _limit_overrides(args: argparse.Namespace) -> dict[str, float]:
    """--phi-max / --phi-res as scenario keys (checked here; the scenario's own range check runs
    on load)."""
    out = {}
    for flag, key, val in (
        ("--phi-max", "phi_max", args.phi_max),
        ("--phi-res", "phi_res", args.phi_res),
    ):
        if val is not None:
            if not (0.0 < val <= 1.0):
                raise CliError(f"{flag} = {val}: must be in (0, 1] rad")
            out[key] = val
    if "phi_max" in out and "phi_res" not in out:
        out["phi_res"] = out["phi_max"]
    return out


def run_table(args: argparse.Namespace, names: tuple[tuple[str, str], ...] | None = None) -> int:
    """The four-case table (or one curved case): rows, ratios and the figures read from them,
    written and printed."""
    from bench.planning.timing_table import CASES, figures, markdown, ratios, table

    names = names or CASES
    rows = table(names, _limit_overrides(args))
    out = Path(
        args.out
        or ("runs/plan-timing" if len(names) > 1 else f"runs/{Path(names[0][1]).stem}/plan-timing")
    )
    out.mkdir(parents=True, exist_ok=True)
    doc = {
        "cases": [n for _, n in names],
        "rows": [r.as_dict() for r in rows],
        "ratios": ratios(rows),
        "figures": figures(rows),
    }
    (out / "timing.json").write_text(json.dumps(_clean(doc), indent=2) + "\n")
    text = markdown(rows)
    (out / "table.md").write_text(text)
    print(text)
    for f in doc["figures"]:
        print(f"{f['what']} = {f['value']:.3f}" + (f" {f['unit']}" if f["unit"] else ""))
    print(f"wrote {out / 'timing.json'}, {out / 'table.md'}")
    return 0


def run_timing(args: argparse.Namespace) -> int:
    import scenarios
    from bench.record.timing_plots import write_all
    from bench.rigs.base import rig_for
    from planner.min_time.polyline import plan_min_time
    from planner.paper.corrected import WATER_TANK_LENGTHS
    from planner.studies.timing import StudyConfig, comparison, experiment_53, table_markdown

    if args.scenario is None:
        return run_table(args)
    sc = scenarios.load(args.scenario)
    if rig_for(sc).timed_as_curve:
        from bench.planning.timing_table import CASES

        label = next((case for case, name in CASES if name == sc.name), sc.name)
        return run_table(args, ((label, args.scenario),))
    if sc.path is None or sc.timing is None:
        raise CliError(
            f"scenario {sc.name!r} has no [path] or [timing] section (`plan timing` times the "
            "arm's segment path, e.g. water_tank)"
        )
    lim = _limit_overrides(args)
    phi_max = lim.get("phi_max", sc.timing.phi_max)
    phi_res = lim.get("phi_res", sc.timing.phi_res)
    out = Path(args.out or f"runs/{sc.name}/plan-timing")
    cfg = StudyConfig.from_scenario(sc, phi_max, phi_res)
    t0 = time.perf_counter()
    plan = plan_min_time(cfg.params, cfg.lengths, cfg.angles, cfg.limits)
    plan_s = time.perf_counter() - t0
    rows = comparison(cfg)
    by = {r.name: r for r in rows}
    ours = by["ours (min-time)"].duration
    ratios = {
        "ours_over_paper_piecewise_searched": ours / by["paper-piecewise"].duration,
        "ours_over_paper_piecewise_stated": ours
        / by["paper-piecewise (stated accelerations)"].duration,
        "ours_over_ruckig_zv": ours / by["ruckig+zv"].duration,
        "ours_over_slosh_lower_bound": ours / by["slosh lower bound"].duration,
        "slosh_lower_bound_over_paper_piecewise_searched": by["slosh lower bound"].duration
        / by["paper-piecewise"].duration,
    }
    if cfg.lengths == WATER_TANK_LENGTHS:  # the paper reports 2.91 s of motion on its own path only
        ratios["ours_over_paper_2_91_s"] = ours / 2.91
    doc = {
        "scenario": sc.name,
        "model": {
            "omega_n": cfg.params.omega_n,
            "zeta": cfg.params.zeta,
            "pendulum_length": cfg.params.length,
            "reading": "consistent eq. 19",
        },
        "limits": vars(cfg.limits),
        "table": [r.as_dict() for r in rows],
        "ratios": ratios,
        "min_time_plan": {
            "segment_durations": [p.duration for p in plan.profiles],
            "duration": plan.duration,
            "lower_bound": plan.lower_bound,
            "gap": plan.gap,
            "lp_solves": plan.lp_solves,
            "corner_residual": plan.corner_residual,
            "plan_seconds": plan_s,
        },
        "experiment_53": experiment_53(cfg) if cfg.lengths == WATER_TANK_LENGTHS else None,
    }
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
    if args.scenario is None:
        raise CliError(
            "plan path: needs a scenario (e.g. pouring) or a built-in case (paper, crossing)"
        )
    from bench.planning.path_case import run_path

    return run_path(args)
