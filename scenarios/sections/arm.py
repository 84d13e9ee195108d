"""[arm]: the 6-axis verification arm that carries the container."""

from __future__ import annotations

from dataclasses import dataclass

from scenarios.fields import Where, spec


@dataclass(frozen=True, kw_only=True)
class Arm:
    model: str = spec("ur5e", choices=("ur5e",), doc="arm model")
    ik_seed: tuple[float, ...] = spec(
        (0.0, -90.0, 90.0, -90.0, -90.0, 0.0),
        unit="deg",
        length=(6, 6),
        lo=-360.0,
        hi=360.0,
        doc="joint angles near the wanted IK branch (elbow up, wrist down)",
    )

    def check(self, where: Where) -> None:
        return None
