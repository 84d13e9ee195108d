"""Real-time factor of the water_tank run with recording on, on one core, and its peak memory.

Targets: real-time factor >= 50x, peak resident memory <= 500 MB. Three figures, measured in one run
(best of --repeat): the loop alone (physics 1 kHz + liquid plant + sensors + driver), the loop plus
the rerun recording, and everything `bench run` does (plan, loop, recording, CSV, PNG plots,
summary). Two floors, from the same run, say what any design of this loop must spend: the PyBullet
world alone (the same cycles through `ArmWorld.move_cycle` and one container read per cycle, at the
scenario's 1 kHz physics, no driver, no liquid, no sensors, no records) and the recording alone;
their sum bounds the real-time factor with recording from above, whatever the rest costs. Usage:
.venv/bin/python benchmarks/bench_rtf.py [--repeat N]
"""

from __future__ import annotations

import argparse
import os
import resource
import tempfile
import time
from pathlib import Path


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--scenario", default="water_tank")
    args = ap.parse_args()
    os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})  # one core
    import scenarios
    from bench.rigs.arm.rig import CAMERA
    from bench.rigs.tank.recording import record_tank_run
    from bench.run.folder import staged_run_folder
    from bench.run.outputs import write_outputs
    from bench.run.pipeline import run_scenario

    sc = scenarios.load(args.scenario)
    best = {
        "loop": float("inf"),
        "loop+rrd": float("inf"),
        "all": float("inf"),
        "world": float("inf"),
        "rrd": float("inf"),
    }
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(args.repeat):
            t0 = time.perf_counter()
            whole = run_scenario(sc)
            result = whole.record
            t1 = time.perf_counter()
            urdf = Path(tmp) / "arm.urdf"
            urdf.write_text(result.urdf_text)
            record_tank_run(result, Path(tmp) / f"r{i}.rrd", urdf, CAMERA)
            t2 = time.perf_counter()
            with staged_run_folder(Path(tmp), sc.name, f"rtf-{i}") as (stage, stamp):
                write_outputs(whole, stage, stamp, t1 - t0)
            t3 = time.perf_counter()
            best["loop"] = min(best["loop"], result.log.wall_time)
            best["loop+rrd"] = min(best["loop+rrd"], result.log.wall_time + (t2 - t1))
            best["all"] = min(best["all"], (t1 - t0) + (t3 - t2))
            best["rrd"] = min(best["rrd"], t2 - t1)
            best["world"] = min(best["world"], world_alone(result, urdf))
    sim = float(result.log.t[-1])
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    print(
        f"scenario {sc.name}: {sim:.2f} s simulated, {len(result.log.t)} cycles, best of "
        f"{args.repeat}, one core"
    )
    print(f"real-time factor, loop only:                     {sim / best['loop']:6.1f}x")
    print(
        f"real-time factor, loop + rerun recording:        {sim / best['loop+rrd']:6.1f}x (goal "
        ">= 50x)"
    )
    print(f"real-time factor, all of bench run (with plots): {sim / best['all']:6.1f}x")
    print(f"peak resident memory: {peak_mb:.0f} MB (goal <= 500 MB)")
    floor = best["world"] + best["rrd"]
    print(
        f"floor: PyBullet world alone {best['world'] * 1e3:.1f} ms ({sim / best['world']:.1f}x), "
        f"recording alone {best['rrd'] * 1e3:.1f} ms; with recording at most {sim / floor:.1f}x "
        "whatever the rest costs"
    )
    print(
        f"the world alone is {best['world'] / best['loop']:.0%} of the loop; the loop + recording "
        f"spend {best['loop+rrd'] * 1e3:.1f} ms, the 50x goal allows {sim / 50 * 1e3:.1f} ms"
    )


def world_alone(result, urdf: Path) -> float:
    """Wall time (s) of the run's cycles through the PyBullet world and nothing else: the same
    setpoints, the same `move_cycle` per cycle, one container read per cycle (what the liquid
    plant needs)."""
    from bench.plant.container_motion import CycleMotion
    from robots.arm.world import ArmWorld

    q = result.plan.q
    world = ArmWorld(urdf, q[0], result.scenario.bench.physics_dt)
    try:
        motion = CycleMotion(world.link_reader("container"))
        steps = result.scenario.bench.steps_per_control
        span = steps * world.physics_dt
        t0 = time.perf_counter()
        for k in range(1, len(q)):
            world.move_cycle(q[k - 1], q[k], steps)
            motion.update(span)
        return time.perf_counter() - t0
    finally:
        world.close()


if __name__ == "__main__":
    main()
