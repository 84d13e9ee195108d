"""Analytic UR5e IK throughput: poses solved per second (all eight solutions each), vectorised, on
one core.

Run: ``.venv/bin/python benchmarks/arm_ik.py [--batch N] [--repeats R]``. Goal: >= 50 000 poses/s.
The process is pinned to one CPU and numpy's thread pools to one thread before numpy is imported.
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = "1"

import argparse  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

from robots.arm.kinematics import ArmKinematics  # noqa: E402

GOAL = 50_000


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--batch", type=int, default=20_000, help="poses per vectorised call")
    ap.add_argument("--repeats", type=int, default=7, help="timed calls; the best is reported")
    args = ap.parse_args()
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})

    kin = ArmKinematics()
    rng = np.random.default_rng(0)
    poses = kin.fk(rng.uniform(kin.lower, kin.upper, size=(args.batch, 6)))
    kin.ik_all(poses[:100])  # warm up
    best = float("inf")
    for _ in range(args.repeats):
        t0 = time.perf_counter()
        q, valid = kin.ik_all(poses)
        best = min(best, time.perf_counter() - t0)
    err = (
        np.abs(kin.fk(np.where(valid[..., None], q, 0.0)) - poses[:, None])
        .max(axis=(-1, -2))[valid]
        .max()
    )
    rate = args.batch / best
    print(
        f"analytic IK, {args.batch} poses per call, 1 core: {rate:,.0f} poses/s "
        f"({8 * rate:,.0f} candidate solutions/s, {valid.mean() * 8:.2f} valid per pose), "
        f"max |FK(IK) - T| = {err:.1e}; goal >= {GOAL:,}: {'met' if rate >= GOAL else 'NOT met'}"
    )
    return 0 if rate >= GOAL else 1


if __name__ == "__main__":
    raise SystemExit(main())
