"""The speed each physics engine gives, in one run: for each robot's shipped scenario, the run's
loop real-time factor (`bench run`'s loop: drives, world, liquid, sensors) in PyBullet and in
MuJoCo, and each engine's world alone on the same cycles (the plan's setpoints through `move_cycle`,
nothing riding on the world). Best of --repeat, engines alternated.

    .venv/bin/python benchmarks/physics_speed.py [--repeat 3]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import scenarios  # noqa: E402
from bench.rigs.base import rig_for  # noqa: E402
from bench.run.options import RunOptions  # noqa: E402
from bench.run.pipeline import run_scenario  # noqa: E402

SCENARIOS = ("water_tank", "pouring", "linear_stage")
ENGINES = ("pybullet", "mujoco")


def loop_seconds(name: str, engine: str) -> tuple[float, float]:
    """(loop wall time, simulated time) of one run of `name` in `engine`."""
    sc = scenarios.load(name, [f"bench.physics={engine}"])
    result = run_scenario(sc, RunOptions())
    return result.log.wall_time, float(result.log.t[-1])


def world_seconds(name: str, engine: str) -> float:
    """The world alone on the run's cycles: the plan's setpoints through `move_cycle`."""
    sc = scenarios.load(name)
    rig = rig_for(sc)
    plan = rig.plan()
    world = rig.robot.open_world(plan.q[0], sc.bench.physics_dt, engine)
    try:
        steps = sc.bench.steps_per_control
        t0 = time.perf_counter()
        for k in range(1, len(plan.q)):
            world.move_cycle(plan.q[k - 1], plan.q[k], steps)
        return time.perf_counter() - t0
    finally:
        world.close()


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    print(
        f"{'scenario':<14} {'engine':<9} {'loop s':>8} {'RTF':>7} {'world s':>8} {'world RTF':>10}"
    )
    for name in SCENARIOS:
        best: dict[str, list[float]] = {e: [float("inf"), float("inf"), 0.0] for e in ENGINES}
        for _ in range(args.repeat):
            for engine in ENGINES:
                loop, sim = loop_seconds(name, engine)
                world = world_seconds(name, engine)
                b = best[engine]
                b[0], b[1], b[2] = min(b[0], loop), min(b[1], world), sim
        for engine in ENGINES:
            loop, world, sim = best[engine]
            print(
                f"{name:<14} {engine:<9} {loop:8.3f} {sim / loop:7.1f} {world:8.3f} "
                f"{sim / world:10.1f}"
            )
        ratio = best["pybullet"][0] / best["mujoco"][0]
        print(f"{name:<14} loop RTF MuJoCo / PyBullet = {ratio:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
