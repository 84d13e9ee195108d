"""`bench review LOG`: a bus log from a run (the bench's or a real rig's) into a run folder with a
rerun recording, plots and a summary; with --scenario the plan and its simulated run beside it on
one timeline.

Exit 0: the whole log was reviewed. Exit 1: the folder is written but the review is incomplete (a
cut file, a node that never answered, a gap in the level CSV): the warnings say what. Exit 2: no
review (one line why)."""

from __future__ import annotations

import argparse
from pathlib import Path

from bench.cli import CliError, scenario_args
from bench.cli.paths import input_file, output_folder


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "log",
        nargs="?",
        help="bus log, or a CAN run's folder (its bus.log), runs/<scenario> or latest",
    )
    p.add_argument(
        "--live",
        metavar="CHANNEL",
        default=None,
        help="instead of LOG: listen on CHANNEL (the bridge `bench drives` serves, "
        "ws://127.0.0.1:PORT, or a SocketCAN channel; nothing is sent) until the master stops "
        "the drives, --duration or Ctrl-C, then review what crossed (the log stays in "
        "OUT/bus-live/)",
    )
    p.add_argument(
        "--duration",
        type=float,
        default=None,
        metavar="S",
        help="--live: stop listening after S s (default: at the master's NMT stop)",
    )
    p.add_argument(
        "--scenario",
        default=None,
        help="the scenario the log ran: its robot, and its plan and simulated run beside the log",
    )
    scenario_args.add_arguments(p)
    src = p.add_mutually_exclusive_group()
    src.add_argument(
        "--layout",
        type=input_file("layout JSON"),
        default=None,
        help="bus layout JSON (default: LOG's stem + .layout.json)",
    )
    src.add_argument(
        "--dbc",
        type=input_file("DBC"),
        metavar="FILE",
        default=None,
        help="the PDO layout and scaling from a DBC",
    )
    src.add_argument(
        "--eds",
        type=input_file("EDS"),
        metavar="FILE",
        default=None,
        help="the PDO mapping and position scaling from the drives' EDS defaults (with --nodes)",
    )
    p.add_argument(
        "--nodes",
        type=int,
        nargs="+",
        default=None,
        metavar="ID",
        help="with --eds: the drives' node ids in axis order",
    )
    p.add_argument(
        "--levels",
        type=input_file("levels CSV"),
        metavar="CSV",
        default=None,
        help="level sensors from a DAQ CSV (time, dp1, dp2; units in the header or the flags "
        "below); replaces the bus sensor node's",
    )
    p.add_argument("--levels-time-unit", default=None, choices=("s", "ms", "us"))
    p.add_argument("--levels-unit", default=None, choices=("m", "mm", "um"))
    p.add_argument(
        "--levels-offset",
        type=float,
        default=0.0,
        metavar="S",
        help="s added to the CSV's time (t = 0 at the log's first SYNC unless both are wall-clock "
        "times)",
    )
    p.add_argument(
        "--offset",
        type=float,
        default=0.0,
        metavar="S",
        help="the plan's t = 0 this many s after the log's first enabled cycle (e.g. a --hold)",
    )
    p.add_argument(
        "--out",
        type=output_folder(),
        default="runs",
        help="root of the run folders (default runs/)",
    )


def run(args: argparse.Namespace) -> int:
    import scenarios
    from bench.cli.paths import bus_log_path
    from bench.review.bus_review import LogReviewError
    from bench.review.levels_csv import LevelsCsvError, read_levels_csv
    from bench.review.log_review import ReviewRequest, write_review

    if args.nodes and not args.eds:
        raise CliError("--nodes: only with --eds (a layout file or DBC names the nodes itself)")
    if scenario_args.given(args) and not args.scenario:
        raise CliError("--set / --speed-scale: only with --scenario")
    if (args.log is None) == (args.live is None):
        raise CliError("give a LOG to review, or --live CHANNEL to listen on, one of them")
    if args.duration is not None and not (args.live and args.duration > 0):
        raise CliError(f"--duration {args.duration:g}: only with --live, and > 0 s")
    if args.live and not (args.layout or args.dbc or args.eds):
        raise CliError(
            "--live: needs --dbc, --layout or --eds with --nodes (a live bus has no layout file "
            "beside it)"
        )
    sc = scenarios.load(args.scenario, scenario_args.overrides(args)) if args.scenario else None
    log = _listen(args, sc) if args.live else bus_log_path(args.log)
    try:
        levels = (
            None
            if args.levels is None
            else read_levels_csv(args.levels, args.levels_time_unit, args.levels_unit)
        )
        req = ReviewRequest(
            log=log,
            scenario=sc,
            layout=_opt(args.layout),
            dbc=_opt(args.dbc),
            eds=_opt(args.eds),
            nodes=tuple(args.nodes or ()),
            levels=levels,
            levels_offset=args.levels_offset,
            offset=args.offset,
        )
        run_dir, doc = write_review(req, Path(args.out))
    except (LogReviewError, LevelsCsvError) as exc:
        raise CliError(str(exc)) from None
    _print(doc, run_dir)
    return 1 if doc["warnings"] else 0


def _listen(args: argparse.Namespace, sc) -> Path:
    """The live capture's log (`drivers.can.tools.live_capture`), on the SYNC clock where the
    planned cycle is known."""
    import time

    from drivers.can.tools.live_capture import LiveCaptureError, capture

    stamp = time.strftime("%Y%m%dT%H%M%SZ", time.gmtime())
    path = Path(args.out) / "bus-live" / stamp / "bus.log"
    cycle = _planned_cycle(args, sc)
    try:
        got = capture(args.live, path, args.duration, lambda line: print(line, flush=True), cycle)
    except LiveCaptureError as exc:
        raise CliError(str(exc)) from None
    print(
        f"bench review --live: {got.frames} frames, {got.syncs} SYNCs captured in {got.path} "
        f"(ended by {got.ended_by})",
        flush=True,
    )
    if not got.syncs:
        raise CliError(f"--live {args.live}: no SYNC crossed the bus; nothing to review")
    note = None if cycle is None else got.clock_note(cycle)
    if note:
        print(f"bench review --live: {note}", flush=True)
    return got.path


def _planned_cycle(args: argparse.Namespace, sc) -> float | None:
    """The bus's planned cycle: the scenario's control period, else the layout's or the DBC's."""
    if sc is not None:
        return sc.bench.control_period
    if args.layout:
        from drivers.can.pdo.layout import BusLayout

        return BusLayout.load(args.layout).cycle_time
    if args.dbc:
        from drivers.can.files.dbc_import import layout_from_dbc

        return layout_from_dbc(args.dbc).cycle_time
    return None


def _opt(v: str | None) -> Path | None:
    return None if v is None else Path(v)


def _print(doc: dict, run_dir: Path) -> None:
    print(
        f"{doc['log']}: {doc['frames']} frames, {doc['cycles']} SYNC cycles over "
        f"{doc['duration_s']:.3f} s "
        f"({doc['clock']} clock), robot {doc['robot']} ({doc['scenario']})"
    )
    for a in doc["assumed"]:
        print(f"assumed: {a}")
    changes: dict[tuple, list[int]] = {}
    for e in doc["states"]:
        if e["from"] is not None:  # the same change of several drives at one instant is one line
            changes.setdefault((e["time_s"], e["from"], e["to"], e["statusword"]), []).append(
                e["node"]
            )
    for (t, before, after, sw), nodes in changes.items():
        print(
            f"t = {t:8.4f} s  node{'s' if len(nodes) > 1 else ''} {', '.join(map(str, nodes))}: "
            f"{before} -> {after} ({sw})"
        )
    for e in doc["emcy"]:
        print(f"t = {e['time_s']:8.4f} s  node {e['node']}: EMCY {e['code']} {e['meaning']}")
    beside = doc.get("beside")
    if beside:
        print(
            f"beside the simulated run ({beside['cycles_compared']} cycles, plan t = 0 at "
            f"{beside['offset_s']:.4f} s):"
        )
        for name, d in beside["axes"].items():
            if d["max_abs"] is not None:
                print(
                    f"  {name:<22} measured - simulated: max {d['max_abs']:.4g} {d['unit']}, "
                    f"rms {d['rms']:.4g} {d['unit']}"
                )
        for name, d in (beside.get("slosh") or {}).items():
            if name != "residual_oscillation":
                print(
                    f"  slosh {name:<16} peak measured {d['measured']['peak']:.4g} rad, simulated "
                    f"{d['simulated']['peak']:.4g} rad"
                )
    for w in doc["warnings"]:
        print(f"WARNING: {w}")
    print(f"wrote {run_dir}/")
