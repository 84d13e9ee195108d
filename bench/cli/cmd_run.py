"""`bench run [SCENARIO]`: run one scenario through the bench (planner -> IK -> driver -> plant -> recorder)."""

from __future__ import annotations

import argparse
import json
import signal
import sys
import tempfile
import time
from pathlib import Path

import scenarios
from bench.cli import CliError

NAME = "run"
HELP = "run a scenario headless and write the recording, plots and summary under runs/<scenario>/"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("scenario", nargs="?", default="water_tank",
                   help="scenario name shipped in scenarios/ (e.g. water_tank) or a path to a .toml file")
    p.add_argument("--driver", choices=["sim", "can"], default="sim", help="drive layer (default sim)")
    p.add_argument("--channel", default="virtual", help="CAN channel for --driver can (vcan0 or virtual)")
    p.add_argument("--drives", choices=["local", "remote"], default="local",
                   help="--driver can: 'local' starts the simulated CiA 402 drives on this run's plant; 'remote' "
                        "drives whatever answers on --channel (bench drives --scenario in another process, or "
                        "real drives) and records only what crosses the bus")
    p.add_argument("--recording-id", default=None,
                   help="rerun recording id, shared with `bench drives --scenario` so both sides merge")
    p.add_argument("--hardware", action="store_true",
                   help="allow a CAN channel that is neither vcan* nor virtual (real drives may move)")
    p.add_argument("--inject", metavar="FAULT[:PARAM]", default=None,
                   help="--driver can: inject a bus fault between the drives and the master (drop:0.01, delay:5, "
                        "duplicate:0.1, reorder, heartbeat:NODE, emcy:NODE, error:N, busoff); see docs/faults.md")
    p.add_argument("--eds", metavar="FILE", default=None,
                   help="--driver can: the drives' EDS (a vendor's); the master's object dictionaries, and with "
                        "--drives local the simulated drives', come from it (default drivers/cia402_csp_drive.eds)")
    p.add_argument("--realtime", action="store_true", help="pace the bench clock to the wall clock")
    p.add_argument("--spawn", action="store_true", help="open the rerun viewer where there is a display")
    p.add_argument("--out", default="runs", help="root folder of run outputs (default runs/)")


def run(args: argparse.Namespace) -> int:
    from bench.arm_run import run_arm_scenario
    from bench.drive_setup import injecting, using_eds
    from bench.run_outputs import write_run
    from bench.signals import hold_signals
    from drivers.fault_injector import FaultSpecError, parse_fault

    t0 = time.perf_counter()
    try:
        spec = parse_fault(args.inject) if args.inject is not None else None
    except FaultSpecError as exc:
        raise CliError(str(exc)) from None
    if spec is not None and args.driver != "can":
        raise CliError(f"--inject {args.inject}: needs --driver can (faults are injected on the CAN bus)")
    _check_eds(args, spec)
    sc = scenarios.load(args.scenario)
    extra: dict = {}
    if args.driver == "can" and args.drives == "remote":
        if spec is not None:
            raise CliError(f"--inject {args.inject}: needs --drives local (the injector sits in front of them)")
        return _run_remote(sc, args)
    if args.driver == "can":
        if sc.meta.robot != "arm":
            raise CliError(f"--driver can: not built yet for scenario.robot = {sc.meta.robot!r} (arm only)")
        extra = {"driver": "can", "channel": args.channel, "hardware": args.hardware,
                 "log_dir": Path(tempfile.mkdtemp(prefix="pourbench-bus-"))}
    if sc.meta.robot == "upu":
        from bench.upu_outputs import write_upu_run
        from bench.upu_run import run_upu_scenario

        run_scenario, write = run_upu_scenario, write_upu_run
    else:
        run_scenario, write = run_arm_scenario, write_run
    received: list[int] = []
    with injecting(spec), using_eds(args.eds):
        result, code = _guarded(sc, lambda: run_scenario(sc, realtime=args.realtime, held_signals=received, **extra))
    if result is None:
        return code
    with hold_signals(received):          # the outputs are written whole, whatever arrives now
        run_dir = write(result, Path(args.out), time.perf_counter() - t0)
    s = json.loads((run_dir / "summary.json").read_text())
    print(f"{sc.name}: {s['cycles']} cycles, {s['duration_s']:.2f} s simulated in {s['loop_wall_time_s']:.2f} s "
          f"(x{s['real_time_factor']:.3g} real time); peak container tracking error "
          f"{s['peak_container_error_m'] * 1e3:.3f} mm")
    print(f"wrote {run_dir}/")
    code = _signal_exit(sc, result.log, received, s["duration_s"])
    if code is not None:
        return code
    if args.spawn:
        _spawn_viewer(run_dir)
    if s["faults"]:
        print(f"faults: {'; '.join(s['faults'])}")
        if s.get("fault") and s["fault"].get("detected"):
            f = s["fault"]
            print(f"bench run: {sc.name}: injected {f['fault']} at SYNC {f['injected']['sync']}, detected at SYNC "
                  f"{f['detected']['sync']}: {f['detected']['reason']}; drives quick-stopped", file=sys.stderr)
        return 1
    return 0


def _check_eds(args: argparse.Namespace, spec) -> None:
    """--eds: refused unless the run is over CAN, and checked whole before anything is planned or started."""
    if args.eds is None:
        return
    from drivers.eds_check import EdsError, check_eds

    if args.driver != "can":
        raise CliError(f"--eds {args.eds}: needs --driver can (the EDS describes the CAN drives)")
    if spec is not None:
        raise CliError(f"--eds {args.eds}: not built yet with --inject (the injector's drives use the shipped EDS)")
    try:   # local drives are built from it as well, so their defaults must be usable too
        check_eds(args.eds, simulated=args.drives == "local")
    except EdsError as exc:
        raise CliError(str(exc)) from None


def _signal_exit(sc, log, received: list[int], t: float) -> int | None:
    """The exit code of a run a signal stopped (in the loop, or while the outputs were written), else None."""
    from bench.signals import EXIT_CODES

    signum = log.interrupted or (received[0] if received else None)
    if signum is None:
        return None
    print(f"bench run: {sc.name}: stopped by {signal.Signals(signum).name} at t = {t:.3f} s; "
          "drives quick-stopped, outputs complete", file=sys.stderr)
    return EXIT_CODES[signum]


def _guarded(sc, body):
    """Run `body()` with SIGINT/SIGTERM interrupting it. Returns (result, None), or (None, exit code) when a
    signal came before the motion started (nothing to keep); the models' named errors become one CLI line."""
    from bench.signals import EXIT_CODES, RunInterrupted, interrupt_on_signals
    from drivers.base import DriverError
    from robots.errors import KinematicsError

    try:
        with interrupt_on_signals():
            return body(), None
    except RunInterrupted as exc:
        print(f"bench run: {sc.name}: {exc} before the motion started; nothing written", file=sys.stderr)
        return None, EXIT_CODES[exc.signum]
    except (KinematicsError, DriverError, ValueError) as exc:
        # the planners and models name the parameter and its range in a ValueError: one line, no traceback
        raise CliError(f"{sc.file}: {exc}") from None


def _run_remote(sc, args: argparse.Namespace) -> int:
    """Master only: plan, IK, check, and the bus; the plant is in another process (or is real hardware)."""
    from bench.remote_run import run_master, write_master_run
    from bench.signals import hold_signals

    if sc.meta.robot != "arm":
        raise CliError(f"--drives remote: not built yet for scenario.robot = {sc.meta.robot!r} (arm only)")
    log_dir = Path(tempfile.mkdtemp(prefix="pourbench-bus-"))
    run, code = _guarded(sc, lambda: run_master(sc, args.channel, log_dir, hardware=args.hardware,
                                                realtime=args.realtime, eds=args.eds))
    if run is None:
        return code
    received: list[int] = []
    with hold_signals(received):
        run_dir = write_master_run(run, Path(args.out), args.recording_id)
    s = json.loads((run_dir / "summary.json").read_text())
    print(f"{sc.name}: {s['cycles']} cycles over {args.channel} (remote drives), final container error "
          f"{s['final_container_error_m'] * 1e3:.3f} mm; formula 38 from the bus peaks at "
          f"{s['slosh_from_bus_rad']['formula38_peak']:.3f} rad")
    print(f"wrote {run_dir}/")
    code = _signal_exit(sc, run.log, received, s["duration_s"])
    if code is not None:
        return code
    return 1 if s["faults"] else 0


def _spawn_viewer(run_dir: Path) -> None:
    """Open the run's recording in the viewer that comes with rerun-sdk (needs a display)."""
    import subprocess

    from bench.viewer import rerun_executable

    summary = json.loads((run_dir / "summary.json").read_text())
    subprocess.Popen([rerun_executable(), str(run_dir / summary["recording"])], start_new_session=True)
