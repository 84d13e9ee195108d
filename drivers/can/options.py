"""The CAN backend's bus options, as its registry entry declares them
(`drivers.registry.Backend`): the CLI's flags and help, and what a run's values imply (a real
channel paces SYNC, a survey needs real drives). Light on purpose: the CLI reads it to build its
parser, python-can and canopen are imported only by a run."""

from __future__ import annotations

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
        "accept_survey",
        "--accept-survey",
        "--hardware: drive-survey mismatches to accept (e.g. software_limits), or 'all'; the "
        "survey runs before bring-up and refuses to enable otherwise (bench drives --survey)",
        metavar="KIND[,KIND...]",
        parse="drivers.can.options:survey_kinds",
    ),
)


def survey_kinds(text: str) -> tuple[str, ...]:
    """`--accept-survey KIND[,KIND...]` as its kinds."""
    return tuple(k.strip() for k in text.split(",") if k.strip())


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
        from drivers.can.files.eds import EdsError, check_eds

        try:
            check_eds(out["eds"], simulated=not remote)
        except EdsError as exc:  # its message starts with the file: say which option gave it
            raise DriverOptionError(f"--eds {exc}") from None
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
