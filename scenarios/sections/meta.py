"""[scenario]: what the run is and how long it lasts."""

from __future__ import annotations

from dataclasses import dataclass

from scenarios.fields import Where, spec
from scenarios.robots import ROBOTS


@dataclass(frozen=True, kw_only=True)
class Meta:
    name: str = spec(doc="scenario name; the run folder is runs/<name>/")
    robot: str = spec(choices=tuple(ROBOTS), doc="which robot carries the liquid")
    duration: float = spec(
        unit="s",
        lo=0.0,
        hi=600.0,
        lo_open=True,
        doc="simulated time of the run, motion plus free sloshing after arrival",
    )
    description: str = spec("", doc="one line for reports")

    def check(self, where: Where) -> None:
        if not self.name or not self.name.replace("_", "").replace("-", "").isalnum():
            raise where.fail("name", self.name, "1", "must be a non-empty [A-Za-z0-9_-] word")
