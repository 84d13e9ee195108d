"""`bench drives`: simulated CiA 402 drives (and the level sensor) answering on a CAN channel, over
a plant.

With `--scenario` the plant is the scenario's own (`bench.plant.host`: the arm or the 4-UPU in the
physics world, the liquid riding on it); without, the ideal `ServoPlant` (`PLANT_FACTORY`) with flat
levels.
"""

from __future__ import annotations

import argparse
import os
import signal
import threading
import time
from collections.abc import Callable
from pathlib import Path

from bench.cli import CliError, scenario_args
from bench.cli.paths import input_file, output_file, output_folder
from drivers.can.cia402 import MODE_CHOICES


def _servo_plant(n_axes: int, physics_dt: float):
    from drivers.sim.servo_plant import ServoPlant

    return ServoPlant(n_axes, physics_dt)


class FlatLevels:
    """No liquid behind a ServoPlant: both levels read 0 m."""

    def levels(self) -> tuple[float, float]:
        return 0.0, 0.0


#: (n_axes, physics_dt) -> JointPlant; the lead swaps in the bench plant here
PLANT_FACTORY: Callable = _servo_plant
#: () -> LevelSource for the sensor node
LEVEL_SOURCE_FACTORY: Callable = FlatLevels


def parse_nodes(text: str) -> list[int]:
    """'1-6' or '1,2,5' or '1-3,7' -> node IDs; each in 1..127, no repeats."""
    ids: list[int] = []
    try:
        for part in text.split(","):
            lo, _, hi = part.strip().partition("-")
            ids += list(range(int(lo), int(hi or lo) + 1))
    except ValueError as exc:
        raise CliError(f"--nodes {text!r}: must be IDs or ranges like 1-6 or 1,2,5") from exc
    if not ids or len(set(ids)) != len(ids) or not all(1 <= i <= 127 for i in ids):
        raise CliError(f"--nodes {text!r}: must be distinct node IDs in 1..127")
    return ids


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--channel", default="vcan0", help="CAN channel (vcan0, or 'virtual')")
    p.add_argument(
        "--nodes",
        default=None,
        help="node IDs, e.g. 1-6 (default: one per axis of --scenario's robot, else 1-6)",
    )
    p.add_argument(
        "--sensor-id", type=int, default=0x20, help="node ID of the level sensor (0: none)"
    )
    p.add_argument(
        "--physics-dt",
        type=float,
        default=1e-3,
        help="plant step in s (the cycle must be a multiple)",
    )
    p.add_argument(
        "--duration", type=float, default=0.0, help="stop after this many s (0: until stopped)"
    )
    p.add_argument(
        "--exit-on-stop",
        action="store_true",
        help="exit once the master sent NMT stop to every node",
    )
    p.add_argument(
        "--scenario",
        default=None,
        help="host this scenario's plant (the robot's physics world, its liquid, its level "
        "sensors if any) instead of ideal servos",
    )
    p.add_argument(
        "--eds",
        type=input_file("EDS"),
        metavar="FILE",
        default=None,
        help="build the simulated drives from this EDS (a vendor's) instead of "
        "drivers/can/files/cia402_csp_drive.eds",
    )
    p.add_argument(
        "--bus",
        type=input_file("bus.yml"),
        metavar="FILE",
        default=None,
        help="with --scenario: a ros2_canopen bus.yml; the drives get its node IDs, files and "
        "scaling (hosting), or are surveyed against them (--survey); as `bench run --bus`",
    )
    scenario_args.add_arguments(p)  # --scenario: the same overrides as the master's `bench run`
    p.add_argument(
        "--survey",
        action="store_true",
        help="instead of hosting drives: read the drives on --channel (--nodes) by SDO, write "
        "nothing, and compare them with --scenario's robot axes and the expected EDS (--eds, "
        "default the shipped one); exit 1 on a mismatch",
    )
    p.add_argument(
        "--position-mode",
        choices=MODE_CHOICES,
        default="auto",
        help="--survey: the position mode the drives must offer (auto: csp or ip, as 0x6502 says)",
    )
    p.add_argument(
        "--json",
        type=output_file("survey JSON"),
        default=None,
        metavar="FILE",
        help="--survey: also write the survey as JSON here",
    )
    p.add_argument(
        "--out",
        type=output_folder(),
        default="runs",
        help="--scenario: where the plant's ground-truth recording goes",
    )
    p.add_argument(
        "--recording-id", default=None, help="--scenario: rerun recording id shared with the master"
    )


def _bus_plan(args: argparse.Namespace, sc, axes, sensor_id: int | None):
    """`--bus` read and resolved against the scenario's robot and cycle (None without it)."""
    if args.bus is None:
        return None
    from drivers.can.files.bus_plan import plan_bus
    from drivers.can.files.bus_yml import BusFileError, load_bus_file
    from drivers.can.files.eds import EdsError

    for flag, value in (("--nodes", args.nodes), ("--eds", args.eds)):
        if value is not None:
            raise CliError(f"{flag}: --bus {args.bus} gives the drives' node IDs and files")
    try:
        return plan_bus(
            load_bus_file(args.bus),
            axes,
            sc.bench.control_period,
            asked_mode=args.position_mode,
            sensor_id=sensor_id,
            simulated=not args.survey,
        )
    except (BusFileError, EdsError) as exc:
        raise CliError(f"--bus {exc}") from None


def run(args: argparse.Namespace) -> int:
    from drivers.can.bus.channel import ChannelError, open_bus
    from drivers.can.devices.rack import run_drive_rack

    if args.bus is not None and not args.scenario:
        raise CliError("--bus: needs --scenario (the robot whose axes the devices drive)")
    if args.survey:
        return _survey(args)
    if args.json:
        raise CliError("--json: applies to --survey only")
    if scenario_args.given(args) and not args.scenario:
        raise CliError(
            "--set / --speed-scale: need --scenario (they change the scenario whose plant is "
            "hosted)"
        )
    nodes = parse_nodes(args.nodes or "1-6")
    if not 0 <= args.sensor_id <= 127 or args.sensor_id in nodes:
        raise CliError(
            f"--sensor-id {args.sensor_id}: must be 0 (none) or an ID in 1..127 not in --nodes"
        )
    if not args.physics_dt > 0:
        raise CliError(f"--physics-dt {args.physics_dt}: must be > 0 s")
    if args.eds is not None:
        from drivers.can.files.eds import EdsError, check_eds

        try:
            check_eds(args.eds, simulated=True)
        except EdsError as exc:
            raise CliError(str(exc)) from None
    from drivers.can.bus.bridge import Bridge, is_bridge

    bridge, channel = None, args.channel
    try:
        if is_bridge(args.channel):  # serve this process's bus to masters in other processes
            bridge = Bridge(args.channel)
            channel = bridge.url
        bus = open_bus(bridge.local_channel if bridge is not None else args.channel)
    except ChannelError as exc:
        if bridge is not None:
            bridge.close()
        raise CliError(str(exc)) from exc

    def release(linger: float = 0.0) -> None:
        """The bus, and the bridge serving it (its clients given `linger` s to leave)."""
        bus.shutdown()
        if bridge is not None:
            bridge.close(linger)

    stop = threading.Event()
    if threading.current_thread() is threading.main_thread():  # a test may run this in a thread
        for sig in (signal.SIGINT, signal.SIGTERM):
            signal.signal(sig, lambda *_: stop.set())
    host = plan = None
    files, units, scales = args.eds, None, None
    if args.scenario:
        import scenarios
        from bench.plant.host import scenario_plant
        from bench.rigs.base import rig_for

        try:
            sc = scenarios.load(args.scenario, scenario_args.overrides(args))
            axes = rig_for(sc).robot.axes
            plan = _bus_plan(args, sc, axes, args.sensor_id or None)
            host, n_axes = scenario_plant(sc)
        except (scenarios.ScenarioError, ValueError) as exc:
            release()
            raise CliError(str(exc)) from None
        except CliError:
            release()
            raise
        units = [a.unit for a in axes]
        if plan is not None:
            nodes, files, scales = plan.node_ids, plan.dcfs, plan.scales
        elif args.nodes is None:
            nodes = list(range(1, n_axes + 1))
        if len(nodes) != n_axes:
            host.close()
            release()
            raise CliError(
                f"--nodes {args.nodes}: scenario {args.scenario!r} has {n_axes} axes, give "
                f"{n_axes} node IDs"
            )
        plant, levels = host.world, (host.levels if args.sensor_id else None)
    else:
        plant = PLANT_FACTORY(len(nodes), args.physics_dt)
        levels = LEVEL_SOURCE_FACTORY() if args.sensor_id else None
    rack = run_drive_rack(bus, nodes, plant, levels, args.sensor_id or 0x20, files, units, scales)
    print(
        f"bench drives: nodes {nodes}"
        + (f" and sensor {args.sensor_id}" if levels else "")
        + f" ready on {channel}",
        flush=True,
    )
    if bridge is not None and not bridge.address.loopback:
        print(
            f"bench drives: WARNING: the bridge listens on {bridge.address.host}: anyone who "
            "reaches it can command the simulated drives and read the whole bus",
            flush=True,
        )
    if args.channel == "virtual":
        print(
            "bench drives: 'virtual' is this process's own bus, no other process reaches it; "
            "serve it with --channel ws://127.0.0.1:PORT",
            flush=True,
        )
    for text in sorted({a.text for d in rack.drives for a in d.assumptions}):
        print(f"bench drives: the simulated drives assume {text}", flush=True)
    for note in () if plan is None else plan.notes:
        print(f"bench drives: {args.bus}: {note}", flush=True)
    started = time.monotonic()
    was_running = False
    try:
        while not stop.wait(0.05):
            if args.duration and time.monotonic() - started > args.duration:
                break
            was_running = was_running or rack.sync_count > 0
            if args.exit_on_stop and was_running and rack.all_stopped:
                break
    finally:
        rack.close()
        release(linger=2.0)  # the master that stopped the drives leaves first
        if host is not None:
            stamp = time.strftime(
                "%Y%m%dT%H%M%SZ", time.gmtime()
            )  # the plant's own folder beside the runs
            truth = host.write_truth(
                Path(args.out) / host.scenario.name / f"plant-{stamp}", args.recording_id
            )
            host.close()
            if truth is not None:
                print(
                    f"bench drives: plant ground truth in {truth} (numbers: "
                    f"{truth.with_name('plant-summary.json')})",
                    flush=True,
                )
    print(
        f"bench drives: {rack.sync_count} SYNCs handled"
        + (f"; errors: {rack.errors}" if rack.errors else ""),
        flush=True,
    )
    return 1 if rack.errors else 0


def _survey(args: argparse.Namespace) -> int:
    """`bench drives --survey`: the table, the JSON, exit 0 (all match) or 1 (a mismatch)."""
    import json

    import scenarios
    from bench.rigs.base import rig_for
    from drivers.can.bus.channel import ChannelError
    from drivers.can.master.survey import KINDS, survey_channel

    if not args.scenario:
        raise CliError("--survey: needs --scenario (the robot whose axes the drives must match)")
    sc = scenarios.load(args.scenario, scenario_args.overrides(args))
    axes = rig_for(sc).robot.axes
    plan = _bus_plan(args, sc, axes, None)
    nodes = parse_nodes(args.nodes) if args.nodes else list(range(1, len(axes) + 1))
    files, scales = (args.eds, None) if plan is None else (plan.dcfs, plan.scales)
    if plan is not None:
        nodes = plan.node_ids
    if len(nodes) != len(axes):
        raise CliError(
            f"--nodes {args.nodes}: scenario {args.scenario!r} has {len(axes)} axes, give "
            f"{len(axes)} node IDs"
        )
    from drivers.can.files.eds import EdsError

    channel, rack = args.channel, None
    try:
        if channel == "virtual":
            # python-can's virtual bus lives in one process: the only drives on it are the ones
            # this process starts, the simulated twins of the file ('virtual:NAME' is surveyed as
            # it is: drives this process started on it, if any)
            from drivers.can.bus.channel import open_bus
            from drivers.can.devices.rack import run_drive_rack

            channel = f"virtual:survey-{os.getpid()}"
            bus = open_bus(channel)
            try:
                rack = run_drive_rack(
                    bus,
                    nodes,
                    PLANT_FACTORY(len(nodes), args.physics_dt),
                    None,
                    0x20,
                    files,
                    [a.unit for a in axes],
                    scales,
                )
            except BaseException:
                bus.shutdown()
                raise
            print(
                f"bench drives --survey: 'virtual' is this process's own bus; surveying the "
                f"simulated drives of {args.bus or args.eds or 'the shipped EDS'} on it",
                flush=True,
            )
        survey = survey_channel(
            channel, nodes, axes, eds=files, mode=args.position_mode, scales=scales
        )
    except (ChannelError, EdsError, ValueError) as exc:
        raise CliError(str(exc)) from None
    finally:
        if rack is not None:
            rack.close()
            bus.shutdown()
    print(survey.table())
    for m in survey.mismatches:
        print(f"node {m.node} ({m.axis}) {m.kind}: {m.text}")
    notes = sorted({note for n in survey.nodes for note in n.notes})
    if notes:  # the same on every node of one file: once
        print(f"not read (the file lacks them; the master does without): {'; '.join(notes)}")
    if rack is not None:
        assumed = sorted({a.text for d in rack.drives for a in d.assumptions})
        if assumed:
            print(f"the simulated drives assume: {'; '.join(assumed)}")
    if args.json:
        Path(args.json).write_text(json.dumps(survey.as_dict(), indent=2) + "\n")
    kinds = sorted({m.kind for m in survey.mismatches})
    if kinds:
        print(
            f"{len(survey.mismatches)} mismatch(es) of kinds {', '.join(kinds)} "
            f"({'; '.join(KINDS[k] for k in kinds)})"
        )
        return 1
    print(f"all {len(nodes)} drives match the robot's axes and the expected dictionary")
    return 0
