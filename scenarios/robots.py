"""The robots a scenario may name, and the sections each one's rig plans from. A new robot is one
line here (and its rig's line in `bench.rigs.base.RIGS`)."""

from __future__ import annotations

#: scenario.robot -> the sections it needs
ROBOTS: dict[str, tuple[str, ...]] = {
    "arm": ("container", "path", "timing", "arm"),
    "upu": ("path_plan", "ladle"),
    "stage": ("container", "path", "timing"),
}
