"""`bench plan path SCENARIO`: plan the ladle's path with GA-IPSO (or PSO) and write path.json and
the plots.

SCENARIO is a scenario file with a [path_plan] section (keys in docs/path_planning.md; read with
getattr, so a section the loader does not have yet falls back to the paper's values), or one of the
built-in cases `paper` and `crossing`. Writes <out>/path.json (SI) and path_xz.png, tilt_z.png,
tilt_x.png; a progress bar on stderr.
"""

from __future__ import annotations

import json
import sys
from dataclasses import asdict, fields
from pathlib import Path as FsPath
from typing import Any

import numpy as np

from planner.path.layout import CROSSING_CASE, PAPER_CASE, PathCase, PlannerParams, catalogue_cup
from planner.path.optimum import shortest_around_cup
from planner.path.plan import plan
from robots.upu.singularity import UpuSingularSet

BUILTIN = {"paper": PAPER_CASE, "crossing": CROSSING_CASE}


class ProgressBar:
    """One stderr line redrawn in place: iteration out of the cap, and the best fitness so far;
    on a terminal only (into a file or a CI log nothing is drawn)."""

    def __init__(
        self, total: int, label: str = "GA-IPSO", width: int = 30, stream: Any = None
    ) -> None:
        # sys.stderr looked up now, not at import: a redirected stderr (pytest's capsys, a wrapper)
        # is honoured
        self.total, self.label, self.width, self.stream = total, label, width, stream or sys.stderr
        isatty = getattr(self.stream, "isatty", None)
        self.enabled = bool(isatty and isatty())

    def __call__(self, k: int, best: float) -> None:
        if not self.enabled:
            return
        if k % 5 and k != self.total:
            return
        n = int(self.width * k / self.total)
        self.stream.write(
            f"\r  {self.label} [{'#' * n}{'.' * (self.width - n)}] {k}/{self.total}  best G "
            f"{best:.2f}"
        )
        self.stream.flush()

    def close(self) -> None:
        if self.enabled:
            self.stream.write("\n")
            self.stream.flush()


def case_and_params(section: Any) -> tuple[PathCase, PlannerParams, str, int, Any]:
    """Case, parameters, method, seed and predicate from a [path_plan] section (SI), paper values
    for absent keys."""
    base = PAPER_CASE
    get = lambda key, default: getattr(section, key, default) if section is not None else default  # noqa: E731
    corner = get("cup_rim_corner", None)
    case = PathCase(
        "scenario",
        tuple(get("start", base.start)),
        tuple(get("goal", base.goal)),
        get("gamma0", base.gamma0),
        get("gamma_min", base.gamma_min),
        r=get("safety_distance", base.r),
        cup=catalogue_cup(tuple(corner)) if corner is not None else None,
    )
    names = {f.name for f in fields(PlannerParams)}
    params = PlannerParams(
        **{k: getattr(section, k) for k in names if section is not None and hasattr(section, k)}
    )
    return (
        case,
        params,
        get("method", "gaipso"),
        int(get("seed", 0)),
        UpuSingularSet(get("singular_band", None)).predicate,
    )


def run_path(args: Any) -> int:
    """The whole `plan path` stage; args has .scenario and .out (None:
    runs/<scenario>/plan-path/)."""
    name = str(args.scenario)
    if name in BUILTIN:
        case, params, method, seed, predicate = BUILTIN[name], PlannerParams(), "gaipso", 0, None
    else:
        import scenarios

        sc = scenarios.load(name)
        if sc.path_plan is None:
            from bench.cli import CliError

            raise CliError(
                f"scenario {sc.name!r} has no [path_plan] (robot {sc.meta.robot!r}): `plan path` "
                "plans the 4-UPU ladle's path; give a scenario with one (e.g. pouring) or a "
                f"built-in case ({', '.join(sorted(BUILTIN))})"
            )
        case, params, method, seed, predicate = case_and_params(sc.path_plan)
        name = sc.name
    out = FsPath(args.out) if args.out else FsPath("runs") / name / "plan-path"
    out.mkdir(parents=True, exist_ok=True)
    bar = ProgressBar(params.max_iter, "GA-IPSO" if method == "gaipso" else "PSO")
    res = plan(
        case, params, method, seed, predicate=predicate, progress=bar, mechanism=UpuSingularSet()
    )
    bar.close()
    opt = shortest_around_cup(case)
    doc = {
        "scenario": name,
        "method": method,
        "seed": seed,
        "iterations": res.swarm.iterations,
        "cpu_time_s": res.cpu_time,
        "swarm_fitness": res.swarm.best_cost,
        "optimum_delta1_length": opt.length,
        "optimum_certified": opt.certified,
        "case": {
            "start": list(case.start),
            "goal": list(case.goal),
            "gamma0": case.gamma0,
            "gamma_min": case.gamma_min,
            "r": case.r,
            "cup_vertices": case.cup.vertices.tolist(),
            "cup_source": case.cup.source,
        },
        "params": asdict(params),
        "path": res.path.as_dict(),
    }
    (out / "path.json").write_text(json.dumps(doc, indent=1), encoding="utf-8")
    from bench.record.path_plots import (
        plot_paths,
        plot_tilt,
    )  # matplotlib only for a plan with plots (1.8 s)

    label = [(f"{method}, delta = {params.delta:g}", res.path)]
    plot_paths(case, label, out / "path_xz.png", reference=opt.xz)
    plot_tilt(case, label, out / "tilt_z.png", "z")
    plot_tilt(case, label, out / "tilt_x.png", "x")
    p = res.path
    print(
        f"{name}: {method} {res.swarm.iterations} iterations, {res.cpu_time:.2f} s CPU; "
        f"path {p.length * 1e3:.2f} mm, "
        f"tilt change {p.tilt_steps:.0f} x 0.1 deg, G = {p.cost:.2f} (certified delta=1 optimum "
        f"{opt.length * 1e3:.2f} mm); min clearance {np.min(p.clearance) * 1e3:.2f} mm beyond r"
    )
    print(f"wrote {out}/")
    return 0 if not p.unrepaired.any() else 1
