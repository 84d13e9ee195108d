"""Campaign cost and scaling, and what one `bench run water_tank` costs beyond its loop; all
measured in one run.

Targets:
- overhead: wall time of the 24-run example on 2 workers / (sum of the runs' loop times / 2) <= 1.5;
- a point after start-up: its wall time in the worker / its loop time <= 1.3 (the median over the
  rows; the whole campaign on a ready cluster, over its loops / workers, beside it);
- scaling: the same campaign on 2 workers vs 1 worker >= 1.7x;
- `bench run water_tank` (recording on): (wall - the unavoidable imports, timed here) / its loop
  time <= 2;
- memory per worker stated; with --soak N, an N-run random campaign (fill depth sampled) on 2
  workers reports each worker's resident memory after every 50 rows, so growth is visible.
Usage: .venv/bin/python benchmarks/campaign.py [--soak 1000] [--json FILE]
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "campaigns" / "water_tank_fill.toml"


def _wall(cmd: list[str]) -> float:
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, cwd=ROOT, capture_output=True)
    return time.perf_counter() - t0


def run_cost(repeat: int) -> dict:
    """The median of `repeat` shell runs, and of the import floors timed beside them."""
    py = sys.executable
    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        for name, extra in (("no_plots", ["--no-plots"]), ("with_plots", [])):
            walls, loops = [], []
            for _ in range(repeat):
                walls.append(
                    _wall([py, "-m", "bench", "run", "water_tank", "--out", tmp, "--quiet", *extra])
                )
                s = json.loads((Path(tmp) / "water_tank" / "latest" / "summary.json").read_text())
                loops.append(s["loop_wall_time_s"])
            out[name] = {"wall_s": statistics.median(walls), "loop_s": statistics.median(loops)}
    # the floors end as `bench` ends (bench.cli._exit_now: atexit, then no module teardown), so the
    # ratio compares like with like; the plain `python -c` floors (teardown included) are reported
    # beside them
    quick = "; import atexit, os; atexit._run_exitfuncs(); os._exit(0)"
    base = statistics.median(
        _wall([py, "-c", "import numpy, pybullet, scipy.linalg" + quick]) for _ in range(repeat)
    )
    rerun = statistics.median(_wall([py, "-c", "import rerun" + quick]) for _ in range(repeat))
    empty = statistics.median(_wall([py, "-c", "pass" + quick]) for _ in range(repeat))
    plain = statistics.median(
        _wall([py, "-c", "import numpy, pybullet, scipy.linalg, rerun"]) for _ in range(repeat)
    )
    floor = base + rerun - empty  # one interpreter start, both import sets
    for v in out.values():
        v["ratio"] = (v["wall_s"] - floor) / v["loop_s"]
    return {
        "python_numpy_pybullet_scipy_linalg_s": base,
        "rerun_s": rerun - empty,
        "interpreter_s": empty,
        "unavoidable_s": floor,
        "unavoidable_with_teardown_s": plain,
        **out,
    }


def _rss() -> float:
    import psutil

    return psutil.Process().memory_info().rss / 1e6


def campaign(workers: int, folder: Path, keep: str | None = None) -> dict:
    """The example on a fresh local cluster of `workers` (its start-up counted), the workers' RSS
    at the end; `keep` instead of the example's own."""
    import dataclasses

    from distributed import Client

    from bench.campaign import engine
    from bench.campaign.spec import load_campaign

    c = load_campaign(EXAMPLE)
    if keep is not None:
        c = dataclasses.replace(c, keep=keep)
    t0 = time.perf_counter()
    cluster = engine.local_cluster(workers)
    t_cluster = time.perf_counter() - t0
    try:
        with Client(cluster) as client:
            warm = max(client.run(_warm_up).values())  # each worker's imports, in parallel
        t_ready = time.perf_counter() - t0
        res = engine.run_campaign(c, folder, scheduler=cluster.scheduler_address, progress=False)
        with Client(cluster) as client:
            rss = client.run(_rss)
    finally:
        cluster.close()
    wall = time.perf_counter() - t0
    loops = sum(r.get("loop_s") or 0.0 for r in res.rows)
    ideal = loops / workers
    per_point = [r["wall_s"] / r["loop_s"] for r in res.rows if r.get("loop_s")]
    return {
        "workers": workers,
        "keep": c.keep,
        "runs": len(res.rows),
        "ran": res.ran,
        "wall_s": wall,
        "sum_loop_s": loops,
        "overhead": wall / ideal,
        "statuses": sorted({r["status"] for r in res.rows}),
        "cluster_start_s": t_cluster,
        "worker_imports_s": warm,
        "ready_s": t_ready,
        "overhead_floor": (t_ready + ideal) / ideal,
        "overhead_after_start": (wall - t_ready) / ideal,
        # run_campaign on the ready cluster (planning, every point, its rows): no start, no close
        "campaign_on_ready_cluster": res.wall_s / ideal,
        "point_cost_median": statistics.median(per_point),
        "worker_rss_mb": sorted(rss.values()),
    }


def _warm_up() -> float:
    """What a worker imports for its first water_tank run, timed in the worker."""
    t0 = time.perf_counter()
    import bench.cli.cmd_run  # noqa: F401
    import bench.rigs.tank.outputs  # noqa: F401
    import bench.rigs.tank.rig  # noqa: F401
    import bench.run.outputs  # noqa: F401
    import bench.run.pipeline  # noqa: F401
    import planner.min_time.polyline  # noqa: F401
    import robots.physics.pybullet.quiet  # noqa: F401  (PyBullet without its banner)

    return time.perf_counter() - t0


def memory_soak(n: int, folder: Path) -> dict:
    """N random fill depths on 2 workers; each worker's RSS (MB) sampled through Dask every 50
    rows."""
    from distributed import Client

    from bench.campaign import engine
    from bench.campaign.spec import load_campaign

    spec = folder / "soak.toml"
    spec.write_text(
        f'[campaign]\nname = "soak"\nscenario = "water_tank"\nseed = 7\n\n[axes]\n'
        f'"container.fill_depth" = {{ low = "50mm", high = "150mm", samples = {n} }}\n'
    )
    c = load_campaign(spec)
    samples: list[dict] = []
    cluster = engine.local_cluster(2)
    client = Client(cluster)

    count = [0]

    def on_row(_row: dict) -> None:
        count[0] += 1
        if count[0] == 1 or count[0] % 50 == 0:
            samples.append({"rows": count[0], "rss_mb": client.run(_rss)})

    try:
        res = engine.run_campaign(
            c, folder / "soak", scheduler=cluster.scheduler_address, progress=True, on_row=on_row
        )
    finally:
        client.close()
        cluster.close()
    first = {w: v for w, v in samples[1]["rss_mb"].items()} if len(samples) > 1 else {}
    last = samples[-1]["rss_mb"] if samples else {}
    return {
        "runs": len(res.rows),
        "wall_s": res.wall_s,
        "samples": samples,
        "growth_mb": {w: last[w] - first[w] for w in first if w in last},
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument(
        "--soak", type=int, default=0, help="also run an N-run random campaign and sample memory"
    )
    ap.add_argument("--json", default=None)
    args = ap.parse_args()
    out: dict = {"run_cost": run_cost(args.repeat)}
    with tempfile.TemporaryDirectory() as tmp:
        out["campaign_2_workers"] = campaign(2, Path(tmp) / "w2")
        out["campaign_1_worker"] = campaign(1, Path(tmp) / "w1")
        # the default keep: a passing point writes its summary alone
        out["campaign_2_workers_keep_failed"] = campaign(2, Path(tmp) / "w2f", keep="failed")
        out["scaling"] = out["campaign_1_worker"]["wall_s"] / out["campaign_2_workers"]["wall_s"]
        if args.soak:
            out["soak"] = memory_soak(args.soak, Path(tmp))
    rc = out["run_cost"]
    print(
        f"bench run water_tank: wall {rc['no_plots']['wall_s']:.2f} s (--no-plots), "
        f"{rc['with_plots']['wall_s']:.2f} s (plots); unavoidable imports "
        f"{rc['unavoidable_s']:.2f} s; "
        f"loop {rc['no_plots']['loop_s']:.2f} s; ratio {rc['no_plots']['ratio']:.2f} (--no-plots), "
        f"{rc['with_plots']['ratio']:.2f} (plots)   [goal <= 2]"
    )
    for k in ("campaign_2_workers", "campaign_1_worker", "campaign_2_workers_keep_failed"):
        c = out[k]
        print(
            f"{c['runs']} runs on {c['workers']} worker(s), keep = {c['keep']}: "
            f"{c['wall_s']:.1f} s, sum of loops "
            f"{c['sum_loop_s']:.1f} s, overhead {c['overhead']:.2f}   [goal <= 1.5 on 2 workers]; "
            f"cluster start {c['cluster_start_s']:.1f} s + worker imports "
            f"{c['worker_imports_s']:.1f} s alone give {c['overhead_floor']:.2f}, after them "
            f"{c['overhead_after_start']:.2f} ({c['campaign_on_ready_cluster']:.2f} without the "
            f"close); a point {c['point_cost_median']:.2f}x its loop (median)   [goal <= 1.3]; "
            f"worker RSS {', '.join(f'{m:.0f}' for m in c['worker_rss_mb'])} MB"
        )
    print(f"scaling 2 vs 1 worker: {out['scaling']:.2f}x   [goal >= 1.7x]")
    if "soak" in out:
        s = out["soak"]
        print(
            f"soak: {s['runs']} runs in {s['wall_s']:.0f} s; worker RSS growth after the first 50 "
            f"rows: { {w.split(':')[-1]: round(g, 1) for w, g in s['growth_mb'].items()} } MB"
        )
    if args.json:
        Path(args.json).write_text(json.dumps(out, indent=2) + "\n")


if __name__ == "__main__":
    main()
