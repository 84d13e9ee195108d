"""The stage's mechanics: a carriage on a horizontal rail along world x, its deck carrying the water
tank.

Bench choices, not a datasheet (the paper has no stage): a linear-motor table of 0.5 m stroke, 1.0
m/s and 10 m/s^2, 200 N peak force, and a 2 kg aluminium carriage plate 250 x 200 x 15 mm whose deck
is 0.1 m above the floor. The tank with 100 mm of water weighs 2.07 kg, so 4.07 kg move: 10 m/s^2
asks 41 N, a fifth of the force.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class StageSpec:
    name: str = "linear_stage"
    joint: str = "rail"  # the URDF prismatic joint, and the drive's axis name
    lower: float = 0.0  # m: stroke, carriage position along world x
    upper: float = 0.5
    max_velocity: float = 1.0  # m/s
    max_acceleration: float = 10.0  # m/s^2
    max_force: float = 200.0  # N
    following_error_window: float = 1e-3  # m: CiA 402 0x6065
    carriage_mass: float = 2.0  # kg
    carriage_size: tuple[float, float, float] = (0.25, 0.20, 0.015)  # m: along x, y, z
    deck_height: float = 0.10  # m: the deck (the carriage's top face) above the floor
    base_mass: float = 20.0  # kg: the rail's bed (fixed: only for a valid URDF)

    def __post_init__(self) -> None:
        if not self.lower < self.upper:
            raise ValueError(f"StageSpec: lower = {self.lower} must be < upper = {self.upper} m")
        for field in (
            "max_velocity",
            "max_acceleration",
            "max_force",
            "following_error_window",
            "carriage_mass",
            "deck_height",
            "base_mass",
        ):
            v = getattr(self, field)
            if not (math.isfinite(v) and v > 0):
                raise ValueError(f"StageSpec.{field} = {v!r}: must be finite and > 0")

    def deck(self, q: np.ndarray | float) -> np.ndarray:
        """(..., 4, 4) world pose of the deck frame (the carriage's top face centre) at carriage
        position q."""
        q = np.asarray(q, dtype=float)
        out = np.broadcast_to(np.eye(4), (*q.shape, 4, 4)).copy()
        out[..., 0, 3] = q
        out[..., 2, 3] = self.deck_height
        return out


STAGE = StageSpec()
