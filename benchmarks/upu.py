"""4-UPU benchmarks: vectorised IK throughput, singularity measure on a 100^3 grid, FK, strokes,
PyBullet path.

Run: `.venv/bin/python benchmarks/upu.py` (one core: BLAS threads are pinned to 1 before numpy
loads). Targets: IK >= 1e6 poses/s; singularity measure over 100 x 100 x 100 (ox, oz, gamma) <= 2 s.
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import json  # noqa: E402
import time  # noqa: E402
from collections.abc import Callable  # noqa: E402

import numpy as np  # noqa: E402

from robots.upu.geometry import WORKSPACE  # noqa: E402
from robots.upu.kinematics import forward_kinematics, inverse_kinematics  # noqa: E402
from robots.upu.screws import constraint_rank  # noqa: E402
from robots.upu.singularity import singularity_function, singularity_margin  # noqa: E402
from robots.upu.survey import workspace_grid  # noqa: E402


def best_of(fn: Callable[[], object], repeat: int = 5) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def random_poses(n: int, seed: int = 0) -> np.ndarray:
    lo = np.array([WORKSPACE[k].lo for k in WORKSPACE.fields])
    hi = np.array([WORKSPACE[k].hi for k in WORKSPACE.fields])
    return lo + (hi - lo) * np.random.default_rng(seed).random((n, 4))


def main() -> dict:
    out: dict = {}
    q = random_poses(1_000_000)
    t = best_of(lambda: inverse_kinematics(q))
    out["ik_poses_per_s"] = len(q) / t
    a = inverse_kinematics(q[:100_000])
    t = best_of(lambda: forward_kinematics(a), 3)
    out["fk_poses_per_s"] = len(a) / t

    def singular_grid() -> None:
        ox, oz, g = workspace_grid(100)
        singularity_function(ox, oz, g)
        singularity_margin(ox, oz, g)

    out["singularity_100cubed_s"] = best_of(singular_grid)
    ox, oz, g = workspace_grid(50)
    pose = np.stack([ox, np.zeros_like(ox), oz, g], axis=-1).reshape(-1, 4)
    out["screw_rank_50cubed_s"] = best_of(lambda: constraint_rank(pose), 2)

    grid = np.stack(
        np.meshgrid(*[np.linspace(*WORKSPACE[k], 21) for k in WORKSPACE.fields], indexing="ij"),
        axis=-1,
    ).reshape(-1, 4)
    act = inverse_kinematics(grid, limits=False)
    out["workspace_actuator_range"] = {
        "min": act.min(axis=0).round(4).tolist(),
        "max": act.max(axis=0).round(4).tolist(),
    }

    from robots.upu.sim_checks import track_path

    t0 = time.perf_counter()
    tr = track_path(10.0, every=5)
    out["pybullet_10s_path"] = {
        "wall_s": time.perf_counter() - t0,
        "steps": tr.steps,
        "position_mm": tr.position * 1e3,
        "gamma_deg": float(np.degrees(tr.gamma)),
        "off_axis_deg": float(np.degrees(tr.off_axis)),
        "loop_position_mm": tr.loop_position * 1e3,
        "loop_rotation_deg": float(np.degrees(tr.loop_rotation)),
    }
    return out


if __name__ == "__main__":
    print(json.dumps(main(), indent=2))
