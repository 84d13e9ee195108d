"""`bench run [SCENARIO]`: run one scenario through the bench (planner -> IK -> driver -> plant ->
recorder) into its own run folder `runs/<scenario>/<run id>/`, and end with the verdict of its
[accept] gates.

Exit codes: 0 every gate passed; 1 a gate failed or a fault stopped the run; 2 bad input (nothing is
run or written); 130 / 143 interrupted by SIGINT / SIGTERM (the drives quick-stopped; outputs
complete if the motion had started, nothing written if not).
"""

from __future__ import annotations

import argparse
import json
import signal
import sys
import time
from pathlib import Path

import scenarios
from bench.cli import CliError, scenario_args
from bench.cli.bus_args import add_bus_arguments
from bench.cli.paths import output_file, output_folder
from drivers.registry import BACKENDS


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "scenario",
        nargs="?",
        default="water_tank",
        help="scenario name shipped in scenarios/ (e.g. water_tank) or a path to a .toml file",
    )
    scenario_args.add_arguments(p)
    p.add_argument(
        "--driver",
        choices=sorted(BACKENDS),
        default="sim",
        help="drive layer: "
        + "; ".join(f"{n}: {b.help}" for n, b in BACKENDS.items())
        + " (default sim)",
    )
    add_bus_arguments(p)
    p.add_argument("--realtime", action="store_true", help="pace the bench clock to the wall clock")
    p.add_argument(
        "--hold",
        type=float,
        default=None,
        metavar="S",
        help="after enable, hold the actual position S seconds (0..60) before the motion, checking "
        "every axis stays at the stream's start (default 1 s with --hardware, else 0)",
    )
    p.add_argument(
        "--max-travel",
        action="append",
        default=[],
        metavar="[AXIS=]VALUE[unit]",
        help="refuse a plan that moves an axis further than this from its start (e.g. 10deg for "
        "every revolute axis, j1=5deg, leg1=20mm); repeatable",
    )
    p.add_argument("--spawn", action="store_true", help="open the rerun viewer (needs a display)")
    p.add_argument(
        "--no-plots",
        action="store_true",
        help="no PNG plots (the .rrd, CSV and summary.json are written; saves matplotlib's ~1.5 s)",
    )
    p.add_argument(
        "--keep-files",
        choices=("always", "failed"),
        default="always",
        help="failed: a run that passes writes summary.json (and its bus files) alone, no "
        "recording, URDF, CSV or plots (what a campaign's points use); default always",
    )
    p.add_argument(
        "--out",
        type=output_folder(),
        default="runs",
        help="root folder of run outputs (default runs/)",
    )
    p.add_argument(
        "--junit",
        type=output_file("JUnit XML report"),
        default=None,
        metavar="FILE",
        help="also write the verdict as JUnit XML for CI: a testcase per gate (not on exit 2)",
    )
    out = p.add_mutually_exclusive_group()
    out.add_argument("--quiet", action="store_true", help="print nothing but errors")
    out.add_argument(
        "--json", action="store_true", help="print the verdict as one JSON object on stdout"
    )


def run(args: argparse.Namespace) -> int:
    code, s, run_dir = execute(args, Say(args))
    if args.junit is not None:  # a refused input raised above: no report of a run not made
        _write_junit(args, code, s, run_dir)
    if args.spawn and code in (0, 1) and s is not None:
        _spawn_viewer(run_dir, s["recording"])
    return code


def execute(args: argparse.Namespace, say: Say) -> tuple[int, dict | None, Path | None]:
    """The run of `args` into its folder: (exit code, the summary, the run folder); no summary or
    folder when the run stopped before its motion. A campaign's worker calls this with the parsed
    `bench run` arguments."""
    from bench.run.folder import run_id, staged_run_folder
    from bench.run.options import RunOptions
    from bench.run.outputs import write_outputs
    from bench.run.pipeline import run_scenario
    from bench.run.signals import hold_signals
    from drivers.registry import DriverOptionError

    t0 = time.perf_counter()
    _refuse_foreign_bus_options(args)
    if args.spawn:
        if args.keep_files != "always":
            raise CliError("--spawn needs the recording: not with --keep-files failed")
        _check_display()
    out_root = args.out  # a folder, checked when parsed (bench.cli.paths)
    # the driver's own options are parsed and checked by its registry entry, before any planning
    try:
        opts = RunOptions(
            driver=args.driver,
            **bus_values(args),
            realtime=args.realtime,
            hold=args.hold,
            max_travel=tuple(args.max_travel),
        )
    except (DriverOptionError, ValueError) as exc:
        raise CliError(str(exc)) from None
    if opts.remote and args.keep_files != "always":
        raise CliError(
            "--keep-files failed: a master-only run (--drives remote) writes its recording as it "
            "summarises it; not with --drives remote"
        )
    sc = scenarios.load(args.scenario, scenario_args.overrides(args))
    rid = run_id({"scenario": sc.sha256, "options": opts.as_dict()})
    received: list[int] = []
    try:
        with staged_run_folder(out_root, sc.name, rid) as (stage, rid):
            say.stage(f"{sc.name}: planning")
            folder = f"{out_root}/{sc.name}/{rid}/"

            def started() -> None:  # the plan passed its checks: now it runs
                say.stage(f"{sc.name}: running ({opts.driver} driver) into {folder}")

            result, code = _guarded(
                sc,
                lambda: run_scenario(sc, opts, stage, held_signals=received, on_start=started),
            )
            if result is None:
                raise _NothingToKeep(code)
            with hold_signals(received):  # the outputs are written whole, whatever arrives now
                say.stage(f"{sc.name}: writing the recording, plots and summary")
                s = write_outputs(
                    result,
                    stage,
                    rid,
                    time.perf_counter() - t0,
                    plots=not args.no_plots,
                    keep_files=args.keep_files,
                )
    except _NothingToKeep as stop:
        return stop.code, None, None
    run_dir = out_root / sc.name / rid
    code = _exit_code(sc, s, result.log, received)
    say.done(sc, s, run_dir, code)
    return code, s, run_dir


def bus_values(args: argparse.Namespace) -> dict:
    """The bus options given, each from its flag's text (`BusOption.value`: an EDS path, a fault
    spec, ...)."""
    from drivers.registry import bus_options

    given = {opt: getattr(args, opt.field) for opt in bus_options().values()}
    return {opt.field: opt.value(text) for opt, text in given.items() if text not in (None, False)}


class Say:
    """What the run prints: a summary line and the verdict table; --quiet nothing; --json one
    object."""

    def __init__(self, args: argparse.Namespace) -> None:
        self.quiet, self.json = args.quiet, args.json

    def stage(self, line: str) -> None:
        """A plain line per stage on stdout (stderr carries only what went wrong)."""
        if not (self.quiet or self.json):
            print(line, flush=True)

    def done(self, sc, s: dict, run_dir: Path, code: int) -> None:
        from bench.run.verdict import GateRow, table

        if self.json:
            print(
                json.dumps(
                    {
                        "scenario": sc.name,
                        "run": str(run_dir),
                        "exit_code": code,
                        "verdict": s["verdict"],
                        "faults": s["faults"],
                        "interrupted_by": s.get("interrupted_by"),
                    }
                )
            )
            return
        if self.quiet:
            return
        _print_summary(sc, s)
        rows = [
            GateRow(**{k: v for k, v in g.items() if k != "margin"}) for g in s["verdict"]["gates"]
        ]
        print(table(rows))
        print(f"wrote {run_dir}/")


def _exit_code(sc, s: dict, log, received: list[int]) -> int:
    """130/143 for a signal, 1 for a fault or a failed gate, else 0; the reason goes to stderr in
    one line."""
    code = _signal_exit(sc, log, received, s["duration_s"])
    if code is not None:
        return code
    if s["faults"]:
        f = s.get("fault")
        if f and f.get("detected"):
            print(
                f"bench run: {sc.name}: injected {f['fault']} at SYNC {f['injected']['sync']}, "
                "detected at SYNC "
                f"{f['detected']['sync']}: {f['detected']['reason']}; drives quick-stopped",
                file=sys.stderr,
            )
        else:
            print(
                f"bench run: {sc.name}: fault: {s['faults'][0]}; drives quick-stopped",
                file=sys.stderr,
            )
        return 1
    if not s["verdict"]["passed"]:
        failed = [g["gate"] for g in s["verdict"]["gates"] if not g["passed"]]
        print(f"bench run: {sc.name}: gates failed: {', '.join(failed)}", file=sys.stderr)
        return 1
    return 0


class _NothingToKeep(Exception):
    """A run stopped before its motion started: the staged folder is dropped, the exit code kept."""

    def __init__(self, code: int) -> None:
        self.code = code


def _print_summary(sc, s: dict) -> None:
    """One line from the summary the outputs returned (nothing is re-read)."""
    where = f" over {s['channel']} ({s['drives']} drives)" if s.get("channel") is not None else ""
    if "peak_container_error_m" in s:
        what = (
            f"peak {s['review']['carried_frame']} tracking error "
            f"{s['peak_container_error_m'] * 1e3:.3f} mm"
        )
    else:
        what = (
            f"final {s['review']['carried_frame']} error "
            f"{s['final_carried_frame_error_m'] * 1e3:.3f} mm"
        )
        if s.get("slosh_from_bus_rad"):
            what += (
                "; formula 38 from the bus peaks at "
                f"{s['slosh_from_bus_rad']['formula38_peak']:.3f} rad"
            )
    paced = s.get("options", {}).get("realtime")
    rtf = (
        f" (x{s['real_time_factor']:.3g} real time)"
        if s.get("real_time_factor") and not paced
        else ""
    )
    scaled = (
        f" at speed scale {s['speed_scale']:g} (motion {s['planned_motion_s']:.2f} s)"
        if s.get("speed_scale", 1.0) != 1.0
        else ""
    )
    print(
        f"{sc.name}: {s['cycles']} cycles{where}{scaled}, {s['duration_s']:.2f} s simulated in "
        f"{s['loop_wall_time_s']:.2f} s{rtf}; {what}"
    )


def _refuse_foreign_bus_options(args: argparse.Namespace) -> None:
    """Bus options the chosen driver does not apply: exit 2 naming them (the registry says who
    takes each)."""
    from drivers.registry import DriverOptionError, refuse_foreign_options

    try:
        refuse_foreign_options(args.driver, vars(args))
    except DriverOptionError as exc:
        raise CliError(str(exc)) from None


def _check_display() -> None:
    import os

    if not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        raise CliError(
            "--spawn: no display (DISPLAY / WAYLAND_DISPLAY unset); open the .rrd elsewhere, or "
            "render pictures headless with `bench view`"
        )


def _signal_exit(sc, log, received: list[int], t: float) -> int | None:
    """The exit code of a run a signal stopped (in the loop, or while the outputs were written),
    else None."""
    from bench.run.signals import EXIT_CODES

    signum = log.interrupted or (received[0] if received else None)
    if signum is None:
        return None
    print(
        f"bench run: {sc.name}: stopped by {signal.Signals(signum).name} at t = {t:.3f} s; "
        "drives quick-stopped, outputs complete",
        file=sys.stderr,
    )
    return EXIT_CODES[signum]


def _guarded(sc, body):
    """Run `body()` with SIGINT/SIGTERM interrupting it. Returns (result, None), or (None, exit
    code) when a signal came before the motion started (nothing to keep); the models' named
    errors become one CLI line."""
    from bench.run.signals import EXIT_CODES, RunInterrupted, interrupt_on_signals
    from drivers.base import DriverError
    from robots.errors import KinematicsError

    try:
        with interrupt_on_signals():
            return body(), None
    except RunInterrupted as exc:
        print(
            f"bench run: {sc.name}: {exc} before the motion started; nothing written",
            file=sys.stderr,
        )
        return None, EXIT_CODES[exc.signum]
    except DriverError as exc:  # the drives or the bus refused: the message names the option
        raise CliError(str(exc)) from None
    except (KinematicsError, ValueError) as exc:
        # the planners and models name the parameter and its range in a ValueError: one line, no
        # traceback
        raise CliError(f"{sc.file}: {exc}") from None


def _spawn_viewer(run_dir: Path, recording: str) -> None:
    """Open the run's recording in the viewer that comes with rerun-sdk (needs a display)."""
    import subprocess

    from bench.review.viewer import rerun_executable

    subprocess.Popen([rerun_executable(), str(run_dir / recording)], start_new_session=True)


def _write_junit(args: argparse.Namespace, code: int, s: dict | None, run_dir: Path | None) -> None:
    """--junit FILE (bench.run.junit); a run stopped before its motion has no summary, so its
    scenario's name is read again."""
    from bench.run.junit import write_run

    name = s["scenario"] if s else scenarios.load(args.scenario, scenario_args.overrides(args)).name
    write_run(args.junit, name, code, s, run_dir)
