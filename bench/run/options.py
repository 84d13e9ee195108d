"""What a run may be asked besides its scenario: the driver and its bus options, pacing, the
rerun recording id. Parameters of the call (`bench.run.pipeline.run_scenario`), validated here
once, never carried by globals."""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from drivers.base import AxisLimits
from drivers.registry import DriverOptionError, backend, refuse_foreign_options
from drivers.start_check import HARDWARE_HOLD_S, StartCheck
from scenarios.fields import UNIT_TO_SI


@dataclass(frozen=True)
class RunOptions:
    driver: str = "sim"  # a name of drivers.registry.BACKENDS
    # the bus options (drivers.registry.BusOption.field): the backends that take each say what it
    # means
    channel: str | None = None  # vcan0, virtual, can0
    drives: str | None = None  # "local" (simulated drives on this run's plant) | "remote"
    hardware: bool = False  # allow a channel that may reach real drives
    inject: object | None = None  # a drivers.can.devices.injector.FaultSpec
    eds: Path | None = None  # the drives' EDS (a vendor's)
    realtime: bool = False  # pace the bench clock to the wall clock (always, on a real channel)
    recording_id: str | None = None  # rerun recording id shared with a remote plant's recording
    hold: float | None = (
        None  # s holding the enabled position before the motion (None: 1 s with hardware)
    )
    max_travel: tuple[
        str, ...
    ] = ()  # caps on each axis's travel from the start (drivers.start_check)
    accept_survey: tuple[str, ...] = ()  # with hardware: drive-survey mismatch kinds accepted
    position_mode: str | None = None  # csp | ip | auto (the drives' 0x6502)
    scale: tuple | None = None  # --scale: (axis or None, counts per unit) pairs
    bus: object | None = None  # --bus: a bus.yml path, read by the backend (BusFile)
    start_check: StartCheck = field(
        init=False, repr=False, compare=False
    )  # the loop's, with this run's hold

    def __post_init__(self) -> None:
        values = {f: getattr(self, f) for f in self.__dataclass_fields__ if f != "start_check"}
        refuse_foreign_options(self.driver, values)  # an unknown driver too: named here
        for name, value in backend(self.driver).prepare(values).items():
            if value != values[name]:
                object.__setattr__(self, name, value)
        try:  # the hold's range is StartCheck's own
            object.__setattr__(self, "start_check", StartCheck(hold_s=self.hold_s))
        except ValueError as exc:
            raise DriverOptionError(f"--{exc}") from None

    @property
    def hold_s(self) -> float:
        return self.hold if self.hold is not None else (HARDWARE_HOLD_S if self.hardware else 0.0)

    @property
    def survey(self) -> tuple[str, ...] | None:
        """Real drives (--hardware) are surveyed before bring-up; the kinds accepted, or None: no
        survey."""
        return self.accept_survey if self.hardware else None

    @property
    def remote(self) -> bool:
        """The drives, and so the plant, are in another process (the backend's registry entry
        says when)."""
        return backend(self.driver).is_remote(self.as_dict())

    def shown(self) -> dict:
        """The driver's own options as the summary shows them (what an option not given means)."""
        return backend(self.driver).shown(self.as_dict())

    def as_dict(self) -> dict:
        """For summary.json: what this run was asked (the inject spec by its label, paths as
        text)."""
        return {
            "driver": self.driver,
            "channel": self.channel,
            "drives": self.drives,
            "hardware": self.hardware,
            "inject": getattr(self.inject, "label", None),
            "eds": None if self.eds is None else str(self.eds),
            "realtime": self.realtime,
            "recording_id": self.recording_id,
            "hold_s": self.hold_s,
            "max_travel": list(self.max_travel),
            "accept_survey": list(self.accept_survey),
            "position_mode": self.position_mode,
            "scale": None if self.scale is None else [list(s) for s in self.scale],
            "bus": None if self.bus is None else str(getattr(self.bus, "path", self.bus)),
        }


_ONE = re.compile(
    r"^\s*(?:(?P<axis>[A-Za-z_][A-Za-z0-9_]*)\s*=\s*)?(?P<value>[-+]?(?:\d+\.?\d*|\.\d+)"
    r"(?:[eE][-+]?\d+)?)\s*(?P<unit>[A-Za-z]+)?\s*$"
)
#: the units a travel cap may be written in: those of `scenarios.fields.UNIT_TO_SI` measuring an
#: axis (rad, m)
_UNIT = {u: si for u, si in UNIT_TO_SI.items() if si[0] in ("rad", "m")}


def max_travel_caps(texts: Sequence[str], axes: Sequence[AxisLimits]) -> np.ndarray:
    """`--max-travel` values -> a cap per axis (inf where none). `AXIS=VALUE[unit]` caps one
    axis; a bare `VALUE[unit]` caps every axis of that unit (deg/rad: revolute, mm/m: linear; no
    unit: the axis's own)."""
    caps = np.full(len(axes), np.inf)
    names = [a.name for a in axes]
    for text in texts:
        m = _ONE.match(text)
        if m is None or (m["unit"] is not None and m["unit"] not in _UNIT):
            raise ValueError(
                f"--max-travel {text!r}: must be VALUE[{'|'.join(_UNIT)}] or AXIS=VALUE[unit], "
                f"axes {', '.join(names)}"
            )
        value, unit, axis = float(m["value"]), m["unit"], m["axis"]
        if not value > 0:
            raise ValueError(f"--max-travel {text!r}: must be > 0")
        targets = [names.index(axis)] if axis in names else None
        if axis is not None and targets is None:
            raise ValueError(
                f"--max-travel {text!r}: unknown axis {axis!r}; axes are {', '.join(names)}"
            )
        if targets is None:
            targets = [j for j, a in enumerate(axes) if unit is None or _UNIT[unit][0] == a.unit]
            if not targets:
                raise ValueError(
                    f"--max-travel {text!r}: no axis in {unit} (the axes are in "
                    f"{sorted({a.unit for a in axes})[0]})"
                )
        for j in targets:
            if unit is not None and _UNIT[unit][0] != axes[j].unit:
                raise ValueError(
                    f"--max-travel {text!r}: axis {names[j]} is in {axes[j].unit}, not {unit}"
                )
            caps[j] = value * (_UNIT[unit][1] if unit else 1.0)
    return caps
