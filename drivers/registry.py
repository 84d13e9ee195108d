"""The drivers by name (as python-can's `BACKENDS`): `open_driver(name, request)` imports the
backend on first use and returns it configured. Each entry declares the bus options it applies
(the CLI's flags come from here) and which of their values puts the drives, and so the plant, in
another process. An option that a backend cannot apply is refused by name (`DriverOptionError`),
never ignored."""

from __future__ import annotations

import importlib
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

from drivers.base import Driver, DriverError
from drivers.plant import JointPlant, LevelSource
from robots.axes import AxisLimits
from robots.seam import SetpointGuard


@dataclass(frozen=True)
class BusOption:
    """One option a backend applies: the `DriveRequest` / run-option field, its CLI flag and
    help."""

    field: str
    flag: str
    help: str
    metavar: str | None = None
    choices: tuple[str, ...] | None = None
    switch: bool = False  # given or not, no value
    shown: object = (
        None  # what the run's summary shows when it is not given (the backend's default)
    )
    parse: str | None = (
        None  # "module:function": the flag's text -> the value (ValueError naming the flag)
    )

    def value(self, text):
        """The option's value from its command-line text (None / False stay as they are)."""
        if self.parse is None or text in (None, False):
            return text
        module, _, func = self.parse.partition(":")
        return getattr(importlib.import_module(module), func)(text)


@dataclass(frozen=True)
class Backend:
    factory: str  # "module:function": DriveRequest -> Driver, not yet configured
    help: str
    options_module: str | None = (
        None  # module with OPTIONS (BusOption, ...) and prepare(values) -> values
    )
    remote_when: tuple[str, object] | None = (
        None  # (field, value): the drives are in another process
    )
    bus: bool = False  # what the master reads (positions, levels) was decoded off a bus
    report: str | None = None  # "module:function": Diagnostics -> the summary's bus keys
    campaign_args: tuple[
        str, ...
    ] = ()  # what a campaign's point adds to its `bench run` for this driver

    @property
    def options(self) -> tuple[BusOption, ...]:
        if self.options_module is None:
            return ()
        return importlib.import_module(self.options_module).OPTIONS

    def prepare(self, values: dict) -> dict:
        """The run's option values as this backend applies them (checked, defaults it implies
        filled in)."""
        for opt in self.options:
            v = values.get(opt.field)
            if opt.choices is not None and v is not None and v not in opt.choices:
                raise DriverOptionError(
                    f"{opt.flag} {v}: must be one of {', '.join(map(repr, opt.choices))}"
                )
        if self.options_module is None:
            return values
        return importlib.import_module(self.options_module).prepare(values)

    def run_report(self, diagnostics) -> dict:
        """The summary keys of this backend's own files (a bus log's dry-run report, the fault
        block)."""
        if self.report is None:
            return {}
        module, _, func = self.report.partition(":")
        return getattr(importlib.import_module(module), func)(diagnostics)

    def is_remote(self, values: Mapping) -> bool:
        return (
            self.remote_when is not None and values.get(self.remote_when[0]) == self.remote_when[1]
        )

    def shown(self, values: Mapping) -> dict:
        """Each of the backend's options as the summary shows it: the value given, else the
        default it means."""
        return {
            o.field: values.get(o.field) or o.shown for o in self.options if o.shown is not None
        }


#: name -> Backend; a new driver is one line here
BACKENDS: dict[str, Backend] = {
    "sim": Backend(
        "drivers.sim.driver:open_request", "the simulator: each axis servoed in the plant"
    ),
    "can": Backend(
        "drivers.can.setup:can_from_request",
        "CiA 402 drives over a CAN bus (SocketCAN, virtual)",
        options_module="drivers.can.options",
        remote_when=("drives", "remote"),
        bus=True,
        report="drivers.can.report:run_report",
        campaign_args=("--channel", "virtual"),
    ),
}


def bus_options() -> dict[str, BusOption]:
    """Every backend's options by field (a field two backends share is one option)."""
    out: dict[str, BusOption] = {}
    for backend in BACKENDS.values():
        for opt in backend.options:
            out.setdefault(opt.field, opt)
    return out


def takers(field: str) -> list[str]:
    """The backends that apply option `field`."""
    return [name for name, b in BACKENDS.items() if any(o.field == field for o in b.options)]


class DriverOptionError(DriverError, ValueError):
    """An option the chosen driver cannot apply, or a driver name not in the registry."""


def backend(name: str) -> Backend:
    if name not in BACKENDS:
        raise DriverOptionError(f"driver = {name!r}: must be one of {sorted(BACKENDS)}")
    return BACKENDS[name]


def refuse_foreign_options(name: str, values: Mapping) -> None:
    """Options given that driver `name` does not apply: one `DriverOptionError` naming each flag
    and value, and the drivers that take them."""
    own = {o.field for o in backend(name).options}
    given = [
        (o, values.get(o.field))
        for o in bus_options().values()
        if o.field not in own and values.get(o.field) not in (None, False, ())
    ]
    if not given:
        return
    texts = [
        o.flag
        if o.switch
        else f"{o.flag} {v if isinstance(v, str | Path) else getattr(v, 'label', v)}"
        for o, v in given
    ]
    wanted = sorted({t for o, _ in given for t in takers(o.field)})
    verb = "needs" if len(texts) == 1 else "need"
    raise DriverOptionError(
        f"{', '.join(texts)}: {verb} --driver {' or '.join(wanted)} (driver {name} takes "
        f"{'no bus option' if not own else 'other options'})"
    )


@dataclass(frozen=True)
class DriveRequest:
    axes: tuple[AxisLimits, ...]
    cycle_time: float  # s
    physics_dt: float  # s of the plant behind the drives
    plant: JointPlant | None = (
        None  # None: the drives are elsewhere (remote), the master has only the bus
    )
    levels: LevelSource | None = None  # the rig's level sensors (local plant)
    sensor_node: bool = False  # a level-sensor node is on the bus (remote drives)
    guard: SetpointGuard | None = None
    realtime: bool = False
    # bus options (None / False: not given); `BusOption.field` names these
    channel: str | None = None
    drives: str | None = None  # "local" | "remote"
    hardware: bool = False
    inject: object | None = None  # drivers.can.devices.injector.FaultSpec
    eds: Path | None = None
    log_dir: Path | None = None  # where the bus files go (bus.log, bus.dbc, bus.layout.json)
    survey: tuple[str, ...] | None = (
        None  # survey the drives before bring-up, accepting these kinds (None: no)
    )
    position_mode: str | None = None  # "csp" | "ip" | "auto" (None: the backend's default)
    scale: tuple | None = None  # ((axis or None, counts per unit), ...): drivers.can.options
    bus: object | None = None  # a ros2_canopen bus.yml, read: drivers.can.files.bus_yml.BusFile


def open_driver(name: str, request: DriveRequest) -> Driver:
    """The named driver for `request`, configured (its bring-up done)."""
    module, _, func = backend(name).factory.partition(":")
    driver = getattr(importlib.import_module(module), func)(request)
    try:
        driver.configure()
    except BaseException:
        driver.close()
        raise
    return driver


__all__ = [
    "BACKENDS",
    "Backend",
    "BusOption",
    "DriveRequest",
    "DriverOptionError",
    "backend",
    "bus_options",
    "open_driver",
    "refuse_foreign_options",
]
