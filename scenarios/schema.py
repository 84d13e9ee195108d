"""The scenario: every section of a file, typed and frozen, in SI units. Read once, used
everywhere."""

from __future__ import annotations

import importlib
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:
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

# TOML table name -> (module, section class, required). A new section is one class file plus one
# line here and one attribute on Scenario.
_TABLES: dict[str, tuple[str, str, bool]] = {
    "scenario": ("scenarios.sections.meta", "Meta", True),
    "bench": ("scenarios.sections.clock", "Clock", False),
    "container": ("scenarios.sections.container", "Container", False),
    "path": ("scenarios.sections.segments", "SegmentPath", False),
    "timing": ("scenarios.sections.timing", "Timing", False),
    "arm": ("scenarios.sections.arm", "Arm", False),
    "path_plan": ("scenarios.sections.path_plan", "PathPlan", False),
    "liquid": ("scenarios.sections.liquid", "Liquid", False),
    "sensors": ("scenarios.sections.liquid", "Sensors", False),
    "ladle": ("scenarios.sections.ladle_motion", "LadleMotion", False),
    "accept": ("scenarios.sections.accept", "Accept", False),
}


class _Sections(Mapping[str, tuple[type, bool]]):
    """Table -> (section class, required), each class imported when first asked for: a run reads
    only the sections its file has (and those built with defaults)."""

    def __getitem__(self, table: str) -> tuple[type, bool]:
        module, cls, required = _TABLES[table]
        return getattr(importlib.import_module(module), cls), required

    def __iter__(self) -> Iterator[str]:
        return iter(_TABLES)

    def __len__(self) -> int:
        return len(_TABLES)

    def required(self, table: str) -> bool:
        return _TABLES[table][2]


SECTIONS = _Sections()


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
    overrides: tuple[str, ...] = ()  # `--set section.key=VALUE` applied on top of the file

    @property
    def name(self) -> str:
        return self.meta.name
