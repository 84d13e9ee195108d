"""The scenario: every section of a file, typed and frozen, in SI units. Read once, used everywhere."""

from __future__ import annotations

from dataclasses import dataclass

from scenarios.sections.accept import Accept
from scenarios.sections.arm import Arm
from scenarios.sections.clock import Clock
from scenarios.sections.container import Container
from scenarios.sections.ladle_motion import LadleMotion
from scenarios.sections.liquid import Liquid, Sensors
from scenarios.sections.meta import Meta
from scenarios.sections.path_plan import PathPlan
from scenarios.sections.segments import SegmentPath
from scenarios.sections.timing import Timing

# TOML table name -> (section class, required). A new section is one class file plus one line here
# and one attribute on Scenario.
SECTIONS: dict[str, tuple[type, bool]] = {
    "scenario": (Meta, True),
    "bench": (Clock, False),
    "container": (Container, False),
    "path": (SegmentPath, False),
    "timing": (Timing, False),
    "arm": (Arm, False),
    "path_plan": (PathPlan, False),
    "liquid": (Liquid, False),
    "sensors": (Sensors, False),
    "ladle": (LadleMotion, False),
    "accept": (Accept, False),
}


@dataclass(frozen=True)
class Scenario:
    meta: Meta
    bench: Clock
    file: str
    sha256: str
    container: Container | None = None
    path: SegmentPath | None = None
    timing: Timing | None = None
    arm: Arm | None = None
    path_plan: PathPlan | None = None
    liquid: Liquid | None = None
    sensors: Sensors | None = None
    ladle: LadleMotion | None = None
    accept: Accept | None = None
    overrides: tuple[str, ...] = ()   # `--set section.key=VALUE` applied on top of the file

    @property
    def name(self) -> str:
        return self.meta.name
