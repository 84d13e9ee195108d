"""The liquid plant: an independent model of the water in the bench's container (see
docs/liquid_plant.md)."""

from bench.plant.liquid.base import G0, LiquidModel, LiquidState, container_inputs
from bench.plant.liquid.damping import (
    DAMPING_LAWS,
    boundary_layer_damping,
    damping_ratio,
    empirical_damping,
    interior_damping,
)
from bench.plant.liquid.modes import CylinderModes
from bench.plant.liquid.multimode import MultiModeSlosh

__all__ = [
    "DAMPING_LAWS",
    "G0",
    "CylinderModes",
    "LiquidModel",
    "LiquidState",
    "MultiModeSlosh",
    "boundary_layer_damping",
    "container_inputs",
    "damping_ratio",
    "empirical_damping",
    "interior_damping",
]
