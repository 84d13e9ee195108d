"""A campaign on Dask `distributed`: every point an ordinary run on a worker, each finished row kept
at once.

Why Dask: its `LocalCluster` starts worker processes on this machine with one call, the same
`Client` talks to a user's cluster (`--scheduler tcp://HOST:PORT`), futures complete in any order
(`as_completed`), and cancelling them on Ctrl-C is one call; Ray would need its own runtime daemon
for the same. The local cluster listens on random ports of the loopback address only, serves no
dashboard unless asked, runs one thread per worker process (a run owns its PyBullet client and its
plots), leaves Ctrl-C to the campaign's process, and is closed whatever happens.

Resumable: a row is keyed by the hash of the point's scenario (text and overrides), its run options,
the campaign's `plots` and `keep`, and the code version (`code_version`: a hash of the bench's
sources); a key already in `rows.jsonl` with a pass or fail is not run again (errors are, they may
be the machine's).

`keep`: every run writes its whole folder; as rows arrive, the folders of the runs the campaign does
not keep are pruned to their summary.json (`Keeper`).
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import logging
import math
import shutil
import signal
import threading
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

from bench.campaign.spec import Campaign, CampaignError, Point

PACKAGES = ("bench", "robots", "planner", "drivers", "scenarios")
SOURCE_SUFFIXES = (".py", ".toml", ".eds", ".urdf", ".xml", ".json")
ROWS = "rows.jsonl"
SUMMARY = "summary.json"  # what a run folder the campaign does not keep still holds
CONNECT_TIMEOUT_S = 5.0  # a user's scheduler that has not answered by then is named, not waited for
LOOPBACK_ANY_PORT = "127.0.0.1:0"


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

    parser = build_parser(["run"])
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
                    "keep": campaign.keep,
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
    # scheduler, workers (and dashboard, when asked): as used
    addresses: dict[str, list[str]] = dataclasses.field(default_factory=dict)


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


@contextmanager
def sigint_held() -> Iterator[list[int]]:
    """Ctrl-C held, not raised, inside the block (yields the signals that came). SIGINT is blocked
    in this thread too, so the threads and processes started inside inherit the block: the local
    cluster's worker processes never see a terminal's Ctrl-C (sent to the whole process group),
    which this process alone handles."""
    held: list[int] = []
    main = threading.current_thread() is threading.main_thread()
    old = signal.signal(signal.SIGINT, lambda signum, _frame: held.append(signum)) if main else None
    mask = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    try:
        yield held
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, mask)  # a held SIGINT is handled (recorded) here
        if old is not None:
            signal.signal(signal.SIGINT, old)


def local_cluster(workers: int, dashboard: bool = False):
    """Every listener on a random port of 127.0.0.1 (the scheduler's HTTP server too: Dask's
    default is the fixed port 8787, which a second cluster on the machine finds taken), a dashboard
    on it only with `dashboard`, one thread per worker process, quiet housekeeping (`QUIET_DASK`:
    the scheduler and the workers read it when they start), SIGINT blocked in the workers. A Ctrl-C
    during the start closes the cluster and raises KeyboardInterrupt."""
    from multiprocessing import resource_tracker

    import dask
    from distributed import LocalCluster

    # started first, unblocked: starting it later would unblock SIGINT in the thread that spawns
    # the workers (multiprocessing's resource tracker unblocks SIGINT after spawning its process)
    resource_tracker.ensure_running()
    with dask.config.set(QUIET_DASK), sigint_held() as held:
        cluster = LocalCluster(
            n_workers=workers,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address=None,  # LocalCluster's; the scheduler's own options below decide
            scheduler_kwargs={"dashboard_address": LOOPBACK_ANY_PORT, "dashboard": dashboard},
            silence_logs=logging.CRITICAL,  # a lost worker is its row's reason, not a traceback
        )
    if held:
        with sigint_held():
            cluster.close()
        raise KeyboardInterrupt
    return cluster


def connect(scheduler: str):
    """A Client of a user's scheduler, or a CampaignError naming it within CONNECT_TIMEOUT_S: a
    port nobody listens on, a host that does not answer, a listener that is not a Dask scheduler
    (Dask's own handshake would wait for such a one forever, or read its reply as a frame size)."""
    import socket

    from distributed import Client
    from distributed.comm.addressing import parse_address, parse_host_port

    protocol, where = parse_address(scheduler)
    if protocol in ("tcp", "tls"):
        try:
            socket.create_connection(parse_host_port(where), timeout=CONNECT_TIMEOUT_S).close()
        except (OSError, ValueError) as exc:
            why = getattr(exc, "strerror", None) or str(exc) or type(exc).__name__
            raise CampaignError(f"scheduler {scheduler}: nothing answers there ({why})") from None
    if protocol == "tcp":  # (tls: the handshake needs the user's certificates, which Client has)
        what = _identity(scheduler)
        if what != "Scheduler":
            raise CampaignError(f"scheduler {scheduler}: not a Dask scheduler ({what})")
    try:
        return Client(scheduler, timeout=CONNECT_TIMEOUT_S)
    except Exception as exc:  # noqa: BLE001 - whatever answered is named in one line
        raise CampaignError(f"scheduler {scheduler}: {type(exc).__name__}: {exc}") from None


def _identity(address: str) -> str:
    """`Scheduler` if a Dask scheduler answers at `address`, else what answered (or did not)."""
    import asyncio

    from distributed.core import rpc

    async def ask() -> str:
        async with rpc(address) as server:
            return str((await server.identity()).get("type"))

    try:
        kind = asyncio.run(asyncio.wait_for(ask(), CONNECT_TIMEOUT_S))
    except TimeoutError:
        return f"no Dask handshake within {CONNECT_TIMEOUT_S:g} s"
    except Exception as exc:  # noqa: BLE001 - a listener speaking another protocol
        return f"its answer is not Dask's: {type(exc).__name__}"
    return kind if kind == "Scheduler" else f"a Dask {kind} answers"


def _num(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def prune_run(run: str | None, root: Path) -> bool:
    """Remove everything of run folder `run` but its summary.json (only inside `root`, the
    campaign's run folders); True if anything went."""
    if not run:
        return False
    folder = Path(run)
    if not folder.is_dir() or not folder.resolve().is_relative_to(root.resolve()):
        return False
    gone = False
    for f in folder.iterdir():
        if f.name == SUMMARY:
            continue
        if f.is_dir() and not f.is_symlink():
            shutil.rmtree(f)
        else:
            f.unlink()
        gone = True
    return gone


class Keeper:
    """Which runs keep their whole folder under the campaign's `keep`; the others are pruned to
    their summary.json as their rows arrive. "all": every run; "failed": the runs with a `fail`
    row; "worst": for every gate the run with the smallest margin (as `results.summarise` orders
    them: ties to the lower index), a run losing its last gate to a worse one pruned then."""

    def __init__(self, keep: str, root: Path, rows: list[dict]) -> None:
        self.keep, self.root = keep, root
        self.worst: dict[str, tuple[float, int, str | None]] = {}  # gate -> (margin, index, run)
        for r in rows:
            self._see(r)

    def kept(self) -> set[str]:
        """The run folders kept by "worst"."""
        return {run for _, _, run in self.worst.values() if run}

    def add(self, row: dict) -> None:
        """A new row: prune its run if it is not kept, and what it displaced."""
        if self.keep == "all":
            return
        if self.keep == "failed":
            if row.get("status") != "fail":
                prune_run(row.get("run"), self.root)
            return
        before = self.kept()
        self._see(row)
        after = self.kept()
        for run in (before - after) | ({row.get("run")} - after):
            prune_run(run, self.root)

    def sweep(self, rows: list[dict]) -> None:
        """Every run not kept pruned (a row whose pruning a Ctrl-C cut short)."""
        if self.keep == "all":
            return
        kept = self.kept()
        for r in rows:
            if (r.get("status") != "fail") if self.keep == "failed" else (r.get("run") not in kept):
                prune_run(r.get("run"), self.root)

    def _see(self, row: dict) -> None:
        for g, v in (row.get("gates") or {}).items():
            if _num(v.get("value")) and _num(v.get("margin")):
                mine = (float(v["margin"]), int(row["index"]), row.get("run"))
                if g not in self.worst or mine[:2] < self.worst[g][:2]:
                    self.worst[g] = mine


def run_campaign(
    campaign: Campaign,
    folder: Path,
    *,
    workers: int = 2,
    scheduler: str | None = None,
    progress: bool = True,
    dashboard: bool = False,
    on_row: Callable[[dict], None] | None = None,
    on_start: Callable[[dict[str, list[str]]], None] | None = None,
) -> CampaignResult:
    """Run every point not already in `folder/rows.jsonl`; rows are appended as runs finish, the
    runs not kept pruned (`Keeper`). Nothing is written before the cluster is up (a campaign that
    cannot run, or a scheduler that does not answer, leaves no folder). Ctrl-C cancels what has
    not finished, keeps every finished row, and closes the cluster. `on_start` gets the addresses
    once connected (with `dashboard`, the dashboard's link)."""
    from distributed import Client, as_completed

    from bench.campaign.worker import run_point

    t0 = time.perf_counter()
    version = code_version()
    tasks = plan_tasks(campaign, version)  # a campaign that cannot run writes nothing
    done = {r["key"]: r for r in read_rows(folder) if r.get("status") in ("pass", "fail")}
    todo = [t for t in tasks if t.key not in done]
    cached = len(tasks) - len(todo)
    root = folder / "runs"
    keeper = Keeper(campaign.keep, root, [done[t.key] for t in tasks if t.key in done])
    interrupted = False
    ran = 0
    cluster = client = bar = None
    addresses: dict[str, list[str]] = {}
    try:
        if todo:
            if scheduler:
                client = connect(scheduler)
            else:
                cluster = local_cluster(workers, dashboard)
                client = Client(cluster)
            info = client.scheduler_info()
            addresses = {
                "scheduler": [client.scheduler.address],
                "workers": sorted(info["workers"]),
            }
            if dashboard:
                addresses["dashboard"] = [client.dashboard_link]
            if on_start is not None:
                on_start(addresses)
        folder.mkdir(parents=True, exist_ok=True)
        if campaign.file.resolve() != (folder / "campaign.toml").resolve():
            shutil.copyfile(campaign.file, folder / "campaign.toml")
        bar = _bar(len(tasks), cached, progress)
        if todo:
            futures = {
                client.submit(
                    run_point,
                    list(t.point.argv),
                    str(root.resolve()),
                    campaign.plots,
                    campaign.keep,
                    pure=False,
                    key=f"run-{t.key}",
                ): t
                for t in todo
            }
            with (folder / ROWS).open("a") as rows_file:

                def finished(fut) -> None:
                    nonlocal ran
                    t = futures[fut]
                    row = _row(t, fut, version)
                    rows_file.write(json.dumps(row) + "\n")
                    rows_file.flush()
                    done[t.key] = row
                    ran += 1
                    keeper.add(row)
                    bar.update(1)
                    if on_row is not None:
                        on_row(row)

                try:
                    for fut in as_completed(futures):
                        finished(fut)
                except KeyboardInterrupt:
                    interrupted = True
                    with sigint_held():  # the rows already finished are kept, then the rest go
                        for fut, t in futures.items():
                            if t.key not in done and fut.status == "finished":
                                finished(fut)
                        client.cancel([f for f, t in futures.items() if t.key not in done])
        if not interrupted:
            keeper.sweep([done[t.key] for t in tasks if t.key in done])
    except KeyboardInterrupt:
        interrupted = True
    finally:
        if bar is not None:
            bar.close()
        with sigint_held():
            if client is not None:
                client.close()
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
