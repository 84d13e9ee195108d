"""Benchmark: min-time planning time on one core.

Default: one slosh-constrained plan of the water-tank path segment by segment (target <= 0.5 s; the
LTV planner with its eq.-18 check takes ~0.17 s, see docs/slosh_and_timing.md sec. 5). `--path`: one
whole-path plan of the water tank along the GA-IPSO path (`water_tank_smooth`, the arm's axes
included) and of the ladle along it (`pouring`, tilt and legs) (target <= 1 s; sec. 6); their
geometry and IK samples are built once per case (they are the path's, not the plan's).

Run: .venv/bin/python benchmarks/timing.py [--path] [--repeat 5]. Pins the process to one CPU and
BLAS to one thread before numpy loads, plans once to warm up (imports, first-call caches), then
times `repeat` plans.
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = "1"
if hasattr(os, "sched_setaffinity"):
    os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})

import argparse  # noqa: E402
import statistics  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from collections.abc import Callable  # noqa: E402
from pathlib import Path  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import scenarios  # noqa: E402

SEGMENT_GOAL_S = 0.5
PATH_GOAL_S = 1.0


def timed(plan: Callable, repeat: int):
    """(the last plan, its median, min and max wall time) over `repeat` calls after one warm-up
    call."""
    plan()
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = plan()
        times.append(time.perf_counter() - t0)
    return out, statistics.median(times), min(times), max(times)


def segment(name: str, repeat: int) -> float:
    from planner.min_time.polyline import plan_min_time
    from planner.studies.timing import StudyConfig

    cfg = StudyConfig.from_scenario(scenarios.load(name))
    plan, med, lo, hi = timed(
        lambda: plan_min_time(cfg.params, cfg.lengths, cfg.angles, cfg.limits), repeat
    )
    print(
        f"min-time plan of {name}: motion {plan.duration:.3f} s, {plan.lp_solves} LPs; planning "
        f"time median {med:.3f} s, min {lo:.3f} s, max {hi:.3f} s over {repeat} (goal <= "
        f"{SEGMENT_GOAL_S} s)"
    )
    return med / SEGMENT_GOAL_S


def whole_path(repeat: int) -> float:
    from bench.rigs.base import rig_for
    from planner.min_time.phases import plan_curve

    worst = 0.0
    for name in ("water_tank_smooth", "pouring"):
        case, _ = rig_for(scenarios.load(name)).curve_case()
        plan, med, lo, hi = timed(
            lambda c=case: plan_curve(c.params, c.geom, c.limits, c.axes), repeat
        )
        worst = max(worst, med / PATH_GOAL_S)
        print(
            f"{name}: motion {plan.duration:.3f} s, {plan.lp_solves} LPs, "
            f"{plan.fixed_point_iterations} schedule updates; planning time median {med:.3f} s, "
            f"min {lo:.3f} s, max {hi:.3f} s over {repeat} on one core (goal <= {PATH_GOAL_S} s)"
        )
    return worst


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--scenario", default="water_tank", help="the segment planner's scenario")
    ap.add_argument(
        "--path",
        action="store_true",
        help="time the whole-path planner on the curved paths instead",
    )
    args = ap.parse_args()
    ratio = whole_path(args.repeat) if args.path else segment(args.scenario, args.repeat)
    return 0 if ratio <= 1.0 else 1


if __name__ == "__main__":
    sys.exit(main())
