"""The drivers by name (as python-can's `BACKENDS`): `open_driver(name, request)` imports the backend on first
use and returns it configured. A request states everything a run may ask of the drive layer; an option that a
backend cannot apply is refused by name (`DriverOptionError`), never ignored."""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from pathlib import Path

from drivers.base import Driver, DriverError
from drivers.plant import JointPlant, LevelSource
from robots.axes import AxisLimits
from robots.seam import SetpointGuard

#: name -> (module, class); each class has `from_request(DriveRequest) -> Driver` (not yet configured)
BACKENDS: dict[str, tuple[str, str]] = {
    "sim": ("drivers.sim", "SimDriver"),
    "can": ("drivers.can_driver", "CanDriver"),
}

#: the options only a bus applies, with the CLI flag that sets each
BUS_OPTIONS = {"channel": "--channel", "drives": "--drives", "hardware": "--hardware", "inject": "--inject",
               "eds": "--eds"}


class DriverOptionError(DriverError, ValueError):
    """An option the chosen driver cannot apply, or a driver name not in the registry."""


@dataclass(frozen=True)
class DriveRequest:
    axes: tuple[AxisLimits, ...]
    cycle_time: float                  # s
    physics_dt: float                  # s of the plant behind the drives
    plant: JointPlant | None = None    # None: the drives are elsewhere (remote), the master has only the bus
    levels: LevelSource | None = None  # the rig's level sensors (local plant)
    sensor_node: bool = False          # a level-sensor node is on the bus (remote drives)
    guard: SetpointGuard | None = None
    realtime: bool = False
    # bus options (None / False: not given)
    channel: str | None = None
    drives: str | None = None          # "local" | "remote"
    hardware: bool = False
    inject: object | None = None       # drivers.fault_injector.FaultSpec
    eds: Path | None = None
    log_dir: Path | None = None        # where the bus files go (bus.log, bus.dbc, bus.layout.json)
    survey: tuple[str, ...] | None = None  # survey the drives before bring-up, accepting these kinds (None: no)

    def given_bus_options(self) -> list[str]:
        return [flag for name, flag in BUS_OPTIONS.items() if getattr(self, name) not in (None, False)]


def driver_class(name: str) -> type[Driver]:
    if name not in BACKENDS:
        raise DriverOptionError(f"driver = {name!r}: must be one of {sorted(BACKENDS)}")
    module, cls = BACKENDS[name]
    return getattr(importlib.import_module(module), cls)


def open_driver(name: str, request: DriveRequest) -> Driver:
    """The named driver for `request`, configured (its bring-up done)."""
    driver = driver_class(name).from_request(request)
    try:
        driver.configure()
    except BaseException:
        driver.close()
        raise
    return driver


__all__ = ["BACKENDS", "DriveRequest", "DriverOptionError", "driver_class", "open_driver"]
