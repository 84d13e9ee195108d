"""Benchmark: one whole-path min-time plan on one core (issue #16's goal: a smooth-path plan <= 1 s).

Run: .venv/bin/python benchmarks/timing_path.py [--repeat 5]. Pins the process to one CPU and BLAS to one thread
before numpy loads; plans each case once to warm up, then times `repeat` plans of: the water tank along the
GA-IPSO path (`water_tank_smooth`, the arm's axes included) and the ladle along it (`pouring`, tilt and legs). The
geometry and the IK samples are built once per case (they are the path's, not the plan's).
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
from pathlib import Path  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import scenarios  # noqa: E402
from bench.planning.timing_table import curve_case  # noqa: E402
from planner.min_time_phases import plan_curve  # noqa: E402

GOAL_S = 1.0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    worst = 0.0
    for name in ("water_tank_smooth", "pouring"):
        case, _, _ = curve_case(scenarios.load(name))
        plan_curve(case.params, case.geom, case.limits, case.axes)  # warm-up
        times = []
        for _ in range(args.repeat):
            t0 = time.perf_counter()
            plan = plan_curve(case.params, case.geom, case.limits, case.axes)
            times.append(time.perf_counter() - t0)
        med = statistics.median(times)
        worst = max(worst, med)
        print(f"{name}: motion {plan.duration:.3f} s, {plan.lp_solves} LPs, {plan.fixed_point_iterations} schedule "
              f"updates; planning time median {med:.3f} s, min {min(times):.3f} s, max {max(times):.3f} s over "
              f"{args.repeat} on one core (goal <= {GOAL_S} s)")
    return 0 if worst <= GOAL_S else 1


if __name__ == "__main__":
    sys.exit(main())
