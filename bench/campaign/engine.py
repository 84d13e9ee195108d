"""A campaign on Dask `distributed`: every point an ordinary run on a worker, each finished row kept
at once.

Why Dask: its `LocalCluster` starts worker processes on this machine with one call, the same
`Client` talks to a user's cluster (`--scheduler tcp://HOST:PORT`), futures complete in any order
(`as_completed`), and cancelling them on Ctrl-C is one call; Ray would need its own runtime daemon
for the same. The local cluster listens on the loopback address only, with no dashboard, one thread
per worker process (a run owns its PyBullet client and its plots), and is closed whatever happens.

Resumable: a row is keyed by the hash of the point's scenario (text and overrides), its run options
and the code version (`code_version`: a hash of the bench's sources); a key already in `rows.jsonl`
with a pass or fail is not run again (errors are, they may be the machine's).
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import shutil
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from bench.campaign.spec import Campaign, CampaignError, Point

PACKAGES = ("bench", "robots", "planner", "drivers", "scenarios")
SOURCE_SUFFIXES = (".py", ".toml", ".eds", ".urdf", ".xml", ".json")
ROWS = "rows.jsonl"


def code_version(root: Path | None = None) -> str:
    """SHA-256 (16 hex digits) of every source file of the bench's packages, by path and content."""
    root = root or Path(__file__).resolve().parents[2]
    h = hashlib.sha256()
    for pkg in PACKAGES:
        for f in sorted((root / pkg).rglob("*")):
            if f.suffix in SOURCE_SUFFIXES and f.is_file() and "__pycache__" not in f.parts:
                h.update(str(f.relative_to(root)).encode() + b"\0" + f.read_bytes() + b"\0")
    return h.hexdigest()[:16]


@dataclass(frozen=True)
class Task:
    point: Point
    key: str
    seeds: dict[str, int]


def plan_tasks(campaign: Campaign, version: str) -> list[Task]:
    """Every point checked as `bench run` would check it (arguments, scenario keys, units,
    ranges), keyed."""
    import scenarios
    from bench.cli import build_parser
    from bench.cli.scenario_args import overrides
    from scenarios import ScenarioError

    parser = build_parser()
    tasks = []
    for p in campaign.points:
        try:
            args = parser.parse_args(["run", *p.argv])
        except SystemExit:
            raise CampaignError(
                f"{campaign.file}: point {p.index} {p.values}: bench run refuses its arguments "
                f"{' '.join(p.argv)}"
            ) from None
        try:
            sc = scenarios.load(args.scenario, overrides(args))
        except ScenarioError as exc:
            raise CampaignError(f"{campaign.file}: point {p.index} {p.values}: {exc}") from None
        options = {
            k: v for k, v in vars(args).items() if k not in ("scenario", "overrides", "_run", "out")
        }
        key = hashlib.sha256(
            json.dumps(
                {
                    "scenario": sc.sha256,
                    "options": options,
                    "plots": campaign.plots,
                    "code": version,
                },
                sort_keys=True,
                default=str,
            ).encode()
        ).hexdigest()[:16]
        tasks.append(Task(p, key, _seeds(sc)))
    return tasks


def _seeds(sc) -> dict[str, int]:
    out = {}
    for f in dataclasses.fields(sc):
        section = getattr(sc, f.name)
        if dataclasses.is_dataclass(section):
            for g in dataclasses.fields(section):
                if g.name == "seed":
                    out[f"{f.name}.seed"] = getattr(section, g.name)
    return out


def read_rows(folder: Path) -> list[dict]:
    path = folder / ROWS
    if not path.is_file():
        return []
    rows = []
    for line in path.read_text().splitlines():
        try:
            rows.append(json.loads(line))
        except json.JSONDecodeError:
            continue  # a line cut by a kill: that run is simply run again
    return rows


@dataclass
class CampaignResult:
    folder: Path
    rows: list[dict]
    ran: int
    cached: int
    interrupted: bool
    wall_s: float
    workers: int
    addresses: dict[str, list[str]] = dataclasses.field(
        default_factory=dict
    )  # scheduler, workers: as used


# Dask's housekeeping, slowed down for a cluster whose every process runs on the campaign's own
# cores: the event loops' 20 ms tick, the 100 ms worker memory monitor and the 0.5 s system monitor
# of every scheduler, nanny and worker woke ~150 times a second together. On this 2-core machine
# that made a run on 2 workers 10 % slower than on 1 (per-run wall median 0.267 s against 0.244 s;
# with these, 0.244 against 0.242 s: `python benchmarks/campaign.py`). The memory limit is still
# enforced, within seconds instead of 0.1 s.
QUIET_DASK = {
    "distributed.admin.tick.interval": "200ms",
    "distributed.admin.system-monitor.interval": "5s",
    "distributed.worker.memory.monitor-interval": "5s",
    "distributed.nanny.pre-spawn-environ": {
        "OMP_NUM_THREADS": 1,
        "MKL_NUM_THREADS": 1,
        "OPENBLAS_NUM_THREADS": 1,
    },
}


def local_cluster(workers: int):
    """Loopback only, no dashboard, one thread per worker process, quiet housekeeping
    (`QUIET_DASK`: the scheduler and the workers read it when they start)."""
    import dask
    from distributed import LocalCluster

    with dask.config.set(QUIET_DASK):
        return LocalCluster(
            n_workers=workers,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address=None,
            silence_logs=40,
        )


def run_campaign(
    campaign: Campaign,
    folder: Path,
    *,
    workers: int = 2,
    scheduler: str | None = None,
    progress: bool = True,
    on_row: Callable[[dict], None] | None = None,
) -> CampaignResult:
    """Run every point not already in `folder/rows.jsonl`; rows are appended as runs finish.
    Ctrl-C cancels what has not finished, keeps every finished row, and closes the cluster."""
    from distributed import Client, as_completed

    from bench.campaign.worker import run_point

    t0 = time.perf_counter()
    version = code_version()
    tasks = plan_tasks(campaign, version)  # a campaign that cannot run writes nothing
    folder.mkdir(parents=True, exist_ok=True)
    if campaign.file.resolve() != (folder / "campaign.toml").resolve():
        shutil.copyfile(campaign.file, folder / "campaign.toml")
    done = {r["key"]: r for r in read_rows(folder) if r.get("status") in ("pass", "fail")}
    todo = [t for t in tasks if t.key not in done]
    cached = len(tasks) - len(todo)
    out_root = str((folder / "runs").resolve())
    interrupted = False
    ran = 0
    cluster = None
    addresses: dict[str, list[str]] = {}
    bar = _bar(len(tasks), cached, progress)
    try:
        if todo:
            cluster = None if scheduler else local_cluster(workers)
            with Client(scheduler or cluster) as client:
                info = client.scheduler_info()
                addresses = {
                    "scheduler": [client.scheduler.address],
                    "workers": sorted(info["workers"]),
                }
                futures = {
                    client.submit(
                        run_point,
                        list(t.point.argv),
                        out_root,
                        campaign.plots,
                        pure=False,
                        key=f"run-{t.key}",
                    ): t
                    for t in todo
                }
                try:
                    with (folder / ROWS).open("a") as rows_file:
                        for fut in as_completed(futures):
                            t = futures[fut]
                            row = _row(t, fut, version)
                            rows_file.write(json.dumps(row) + "\n")
                            rows_file.flush()
                            done[t.key] = row
                            ran += 1
                            bar.update(1)
                            if on_row is not None:
                                on_row(row)
                except KeyboardInterrupt:
                    interrupted = True
                    client.cancel(list(futures))
    except KeyboardInterrupt:
        interrupted = True
    finally:
        bar.close()
        if cluster is not None:
            cluster.close()
    keys = [t.key for t in tasks]
    rows = [done[k] for k in keys if k in done]
    return CampaignResult(
        folder, rows, ran, cached, interrupted, time.perf_counter() - t0, workers, addresses
    )


def _row(task: Task, fut, version: str) -> dict:
    try:
        got = fut.result()
    except Exception as exc:  # noqa: BLE001 - a worker lost, a task cancelled: a row with its reason
        got = {"status": "error", "reason": f"{type(exc).__name__}: {exc}"}
    return {
        "key": task.key,
        "index": task.point.index,
        "values": task.point.values,
        "si": task.point.si,
        "seeds": task.seeds,
        "code_version": version,
        **got,
    }


def _bar(total: int, initial: int, show: bool):
    from tqdm import tqdm

    return tqdm(total=total, initial=initial, unit="run", disable=not show, desc="campaign")
