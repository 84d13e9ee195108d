"""[container]: the sensorised cylindrical water container on the arm's flange."""

from __future__ import annotations

from dataclasses import dataclass

from scenarios.fields import Where, spec


@dataclass(frozen=True, kw_only=True)
class Container:
    inner_radius: float = spec(unit="m", lo=0.01, hi=0.25, doc="inner radius R")
    inner_height: float = spec(unit="m", lo=0.02, hi=0.5, doc="inner height (bottom to rim)")
    wall_thickness: float = spec(
        0.003, unit="m", lo=0.0005, hi=0.02, doc="wall and bottom thickness"
    )
    fill_depth: float = spec(
        unit="m", lo=0.0, lo_open=True, doc="still-water depth h, in (0, inner_height)"
    )
    sensor_spacing: float = spec(
        unit="m",
        lo=0.0,
        lo_open=True,
        doc="Bp: distance between the two level sensors on a diameter",
    )

    def check(self, where: Where) -> None:
        if not self.fill_depth < self.inner_height:
            raise where.fail(
                "fill_depth",
                self.fill_depth,
                "m",
                f"must be in (0, container.inner_height = {self.inner_height:g} m)",
            )
        if not self.sensor_spacing < 2.0 * self.inner_radius:
            raise where.fail(
                "sensor_spacing",
                self.sensor_spacing,
                "m",
                f"must be in (0, 2*container.inner_radius = {2 * self.inner_radius:g} m)",
            )
