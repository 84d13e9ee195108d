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
    realtime: bool = False              # pace the bench clock to the wall clock (always, on a real channel)
    recording_id: str | None = None     # rerun recording id shared with a remote plant's recording
    hold: float | None = None           # s holding the enabled position before the motion (None: 1 s with hardware)
    max_travel: tuple[str, ...] = ()    # caps on each axis's travel from the start (drivers.start_check)
    accept_survey: tuple[str, ...] = ()  # CAN with hardware: drive-survey mismatch kinds accepted (drivers.can.survey)

    def __post_init__(self) -> None:
        if self.driver not in BACKENDS:
            raise DriverOptionError(f"driver = {self.driver!r}: must be one of {sorted(BACKENDS)}")
        if self.drives not in (None, "local", "remote"):
            raise DriverOptionError(f"drives = {self.drives!r}: must be 'local' or 'remote'")
        if self.hardware and self.channel is not None and not self.realtime:
            from drivers.can.channel import is_virtual_channel

            if not is_virtual_channel(self.channel):   # real drives interpolate on their own clock: pace SYNC
                object.__setattr__(self, "realtime", True)
        if self.accept_survey and not self.hardware:
            raise DriverOptionError(f"accept-survey {','.join(self.accept_survey)}: needs --hardware (the survey runs "
                                    "before enabling hardware)")
        if self.accept_survey:
            from drivers.can.survey import check_kinds

            try:
                check_kinds(self.accept_survey)
            except ValueError as exc:
                raise DriverOptionError(str(exc).lstrip("-")) from None
        if self.hold is not None and not (0.0 <= self.hold <= 60.0):
            raise DriverOptionError(f"hold = {self.hold} s: must be in [0, 60] s")

    @property
    def hold_s(self) -> float:
        from drivers.start_check import HARDWARE_HOLD_S

        return self.hold if self.hold is not None else (HARDWARE_HOLD_S if self.hardware else 0.0)

    @property
    def survey(self) -> tuple[str, ...] | None:
        """Real drives (--hardware) are surveyed before bring-up; the kinds accepted, or None: no survey."""
        return self.accept_survey if self.hardware else None

    @property
    def remote(self) -> bool:
        return self.driver == "can" and self.drives == "remote"

    def as_dict(self) -> dict:
        """For summary.json: what this run was asked (the inject spec by its label, paths as text)."""
        return {"driver": self.driver, "channel": self.channel, "drives": self.drives, "hardware": self.hardware,
                "inject": getattr(self.inject, "label", None), "eds": None if self.eds is None else str(self.eds),
                "realtime": self.realtime, "recording_id": self.recording_id, "hold_s": self.hold_s,
                "max_travel": list(self.max_travel), "accept_survey": list(self.accept_survey)}
