"""What a run may be asked besides its scenario: the driver and its bus options, pacing, the rerun recording id.
Parameters of the call (`bench.run.pipeline.run_scenario`), validated here once, never carried by globals."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from drivers.registry import BACKENDS, DriverOptionError


@dataclass(frozen=True)
class RunOptions:
    driver: str = "sim"                 # a name of drivers.registry.BACKENDS
    channel: str | None = None          # CAN: vcan0, virtual, can0 (None: virtual)
    drives: str | None = None           # CAN: "local" (simulated drives on this run's plant) | "remote"
    hardware: bool = False              # CAN: allow a channel that may reach real drives
    inject: object | None = None        # CAN, local drives: a drivers.fault_injector.FaultSpec
    eds: Path | None = None             # CAN: the drives' EDS (a vendor's)
    realtime: bool = False              # pace the bench clock to the wall clock
    recording_id: str | None = None     # rerun recording id shared with a remote plant's recording

    def __post_init__(self) -> None:
        if self.driver not in BACKENDS:
            raise DriverOptionError(f"driver = {self.driver!r}: must be one of {sorted(BACKENDS)}")
        if self.drives not in (None, "local", "remote"):
            raise DriverOptionError(f"drives = {self.drives!r}: must be 'local' or 'remote'")

    @property
    def remote(self) -> bool:
        return self.driver == "can" and self.drives == "remote"

    def as_dict(self) -> dict:
        """For summary.json: what this run was asked (the inject spec by its label, paths as text)."""
        return {"driver": self.driver, "channel": self.channel, "drives": self.drives, "hardware": self.hardware,
                "inject": getattr(self.inject, "label", None), "eds": None if self.eds is None else str(self.eds),
                "realtime": self.realtime, "recording_id": self.recording_id}
