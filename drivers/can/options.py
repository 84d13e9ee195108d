"""The CAN backend's bus options, as its registry entry declares them
(`drivers.registry.Backend`): the CLI's flags and help, and what a run's values imply (a real
channel paces SYNC, a survey needs real drives). Light on purpose: the CLI reads it to build its
parser, python-can and canopen are imported only by a run."""

from __future__ import annotations

import math

from drivers.can.cia402 import MODE_CHOICES
from drivers.registry import BusOption, DriverOptionError

OPTIONS: tuple[BusOption, ...] = (
    BusOption(
        "channel",
        "--channel",
        "CAN channel for --driver can (vcan0, or virtual: the default)",
        shown="virtual",
    ),
    BusOption(
        "drives",
        "--drives",
        "--driver can: 'local' starts the simulated CiA 402 drives on this run's "
        "plant; 'remote' drives whatever answers on --channel (bench drives --scenario in another "
        "process, or real drives) and records only what crosses the bus (default local)",
        choices=("local", "remote"),
        shown="local",
    ),
    BusOption(
        "recording_id",
        "--recording-id",
        "--driver can: rerun recording id, shared with `bench drives "
        "--scenario` so both sides merge",
    ),
    BusOption(
        "hardware",
        "--hardware",
        "--driver can: allow a CAN channel that is neither vcan* nor virtual "
        "(real drives may move)",
        switch=True,
    ),
    BusOption(
        "inject",
        "--inject",
        "--driver can: inject a bus fault between the drives and the master (drop:0.01, delay:5, "
        "duplicate:0.1, reorder, heartbeat:NODE, emcy:NODE, error:N, busoff); see docs/faults.md",
        metavar="FAULT[:PARAM]",
        parse="drivers.can.devices.injector:parse_fault",
    ),
    BusOption(
        "eds",
        "--eds",
        "--driver can: the drives' EDS (a vendor's); the master's object dictionaries, "
        "and with --drives local the simulated drives', come from it (default "
        "drivers/can/files/cia402_csp_drive.eds)",
        metavar="FILE",
        parse="pathlib:Path",
    ),
    BusOption(
        "bus",
        "--bus",
        "--driver can: a ros2_canopen bus.yml: the master's node ID and SYNC period, per device "
        "its node ID, EDS/DCF, SDO list, RPDO/TPDO mappings and position mode; devices map to "
        "the robot's axes by name, else in file order (docs/bus_yml.md)",
        metavar="FILE",
        parse="pathlib:Path",
    ),
    BusOption(
        "position_mode",
        "--position-mode",
        "--driver can: the position mode the drives stream in: csp (cyclic synchronous position), "
        "ip (interpolated position, linear), or auto: the first of those each drive's 0x6502 "
        "offers (default auto)",
        choices=MODE_CHOICES,
        shown="auto",
    ),
    BusOption(
        "scale",
        "--scale",
        "--driver can: counts per unit (rad or m) of the drives' positions, in place of the "
        "scaling 0x608F/0x6091/0x6092 the drive or its file gives: COUNTS for every axis, or "
        "AXIS=COUNTS[,AXIS=COUNTS...]; the simulated drives count with it too",
        metavar="[AXIS=]COUNTS[,...]",
        parse="drivers.can.options:scale_spec",
    ),
    BusOption(
        "accept_survey",
        "--accept-survey",
        "--hardware: drive-survey mismatches to accept (e.g. software_limits), or 'all'; the "
        "survey runs before bring-up and refuses to enable otherwise (bench drives --survey)",
        metavar="KIND[,KIND...]",
        parse="drivers.can.options:survey_kinds",
    ),
)


def scale_spec(text: str) -> tuple[tuple[str | None, float], ...]:
    """`--scale` as (axis or None for every axis, counts per unit) pairs; the axes are checked
    against the robot's when the drives are set up (`axis_scales`)."""
    out: list[tuple[str | None, float]] = []
    for part in (p.strip() for p in text.split(",")):
        axis, sep, value = part.rpartition("=")
        try:
            cpu = float(value)
        except ValueError:
            cpu = math.nan
        if not part or not math.isfinite(cpu) or cpu <= 0 or (sep and not axis.strip()):
            raise ValueError(
                f"--scale {text!r}: must be COUNTS or AXIS=COUNTS[,AXIS=COUNTS...], counts per "
                "unit > 0"
            )
        out.append((axis.strip() or None, cpu))
    return tuple(out)


def axis_scales(spec, axes) -> list[float | None]:
    """Per axis, the counts per unit `--scale` gives it (None: the drive's own scaling)."""
    names = [a.name for a in axes]
    scales: list[float | None] = [None] * len(axes)
    for axis, cpu in spec or ():
        if axis is None:
            scales = [cpu] * len(axes)
        elif axis in names:
            scales[names.index(axis)] = cpu
        else:
            raise DriverOptionError(
                f"--scale {axis}={cpu:g}: unknown axis {axis!r}; axes are {', '.join(names)}"
            )
    return scales


def survey_kinds(text: str) -> tuple[str, ...]:
    """`--accept-survey KIND[,KIND...]` as its kinds."""
    return tuple(k.strip() for k in text.split(",") if k.strip())


def _bus_file(values: dict, remote: bool):
    """`--bus` read and checked whole (its devices' files too), and the options it replaces
    refused by name."""
    from drivers.can.files.bus_yml import BusFile, BusFileError, load_bus_file
    from drivers.can.files.eds import EdsError, check_eds

    if isinstance(values["bus"], BusFile):
        return values["bus"]
    for flag, field in (("--eds", "eds"), ("--scale", "scale")):
        if values.get(field) is not None:
            raise DriverOptionError(
                f"{flag}: --bus {values['bus']} gives the drives' "
                + ("files (dcf)" if field == "eds" else "scaling (scale_pos_to_dev)")
                + "; give one of them"
            )
    try:
        bus = load_bus_file(values["bus"])
    except BusFileError as exc:
        raise DriverOptionError(f"--bus {exc}") from None
    checked = set()
    for d in bus.devices:
        if d.dcf not in checked:
            checked.add(d.dcf)
            try:
                check_eds(d.dcf, simulated=not remote)
            except EdsError as exc:
                raise DriverOptionError(f"--bus {bus.path}: device {d.name}.dcf: {exc}") from None
    return bus


def prepare(values: dict) -> dict:
    """What the options mean together, checked before anything is planned or started: real drives
    interpolate on their own clock, so `--hardware` on a real channel paces SYNC to the wall
    clock; a survey (`--accept-survey`) reads real drives, so it needs `--hardware`; the injector
    sits in front of simulated drives (`--drives local`); `--eds` is read whole (local drives are
    built from it too)."""
    out = dict(values)
    inject, remote = out.get("inject"), out.get("drives") == "remote"
    if inject is not None and remote:
        raise DriverOptionError(
            f"--inject {getattr(inject, 'label', inject)}: needs --drives local (the injector "
            "sits in front of the drives)"
        )
    if out.get("eds") is not None:
        from drivers.can.files.eds import EdsError, check_eds, file_modes, load_eds

        try:
            check_eds(out["eds"], simulated=not remote)
        except EdsError as exc:  # its message starts with the file: say which option gave it
            raise DriverOptionError(f"--eds {exc}") from None
        asked = out.get("position_mode")
        # simulated drives offer what their file says (real ones: their 0x6502, at bring-up)
        offered = (
            [] if remote else [m.name for m in file_modes(load_eds(out["eds"], 1, simulated=True))]
        )
        if not remote and asked not in (None, "auto") and asked not in offered:
            raise DriverOptionError(
                f"--position-mode {asked}: the drives of --eds {out['eds']} stream in "
                f"{', '.join(offered)} only"
            )
    if out.get("bus") is not None:
        out["bus"] = _bus_file(out, remote)
    channel = out.get("channel")
    if out.get("hardware") and channel is not None and not out.get("realtime"):
        from drivers.can.bus.channel import is_virtual_channel

        if not is_virtual_channel(channel):
            out["realtime"] = True
    kinds = out.get("accept_survey") or ()
    if kinds and not out.get("hardware"):
        raise DriverOptionError(
            f"--accept-survey {','.join(kinds)}: needs --hardware (the survey runs before "
            "enabling hardware)"
        )
    if kinds:
        from drivers.can.master.survey import check_kinds

        try:
            check_kinds(kinds)
        except ValueError as exc:
            raise DriverOptionError(str(exc)) from None
    return out
