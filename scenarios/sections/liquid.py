"""[liquid] and [sensors]: the bench's liquid plant and its two level sensors
(bench/plant/liquid/, bench/plant/level_sensors.py)."""

from __future__ import annotations

from dataclasses import dataclass

from scenarios.fields import Where, spec


@dataclass(frozen=True, kw_only=True)
class Liquid:
    n_modes: int = spec(
        3, lo=1, hi=50, doc="antisymmetric modes per horizontal direction (xi_1m roots of J1')"
    )
    kinematic_viscosity: float = spec(
        1.0e-6, unit="m^2/s", lo=1e-8, hi=1e-2, doc="nu: sets the damping of either law"
    )
    density: float = spec(998.2, unit="kg/m^3", lo=1.0, hi=20000.0, doc="liquid density")
    damping: str = spec(
        "empirical",
        choices=("boundary_layer", "empirical"),
        doc="empirical: Stephens et al.'s measured law (zeta_1 = 0.83 Ga^-1/2, 3.35e-3 for the "
        "tank; what an experiment with water shows); boundary_layer: clean-surface Stokes layers "
        "(2.31e-3, a lower bound)",
    )

    def check(self, where: Where) -> None:
        return None


@dataclass(frozen=True, kw_only=True)
class Sensors:
    transduction: str = spec(
        "surface",
        choices=("surface", "bottom_pressure"),
        doc="surface: still depth + local elevation; bottom_pressure: hydrostatic reading",
    )
    noise_std: float = spec(
        4.67e-5, unit="m", lo=0.0, hi=0.01, doc="Gaussian noise, 1 count of the HSC 60 mbar"
    )
    resolution: float = spec(
        4.67e-5, unit="m", lo=0.0, hi=0.01, doc="quantisation step (one output count)"
    )
    latency_samples: int = spec(0, lo=0, hi=1000, doc="delay line in samples")
    seed: int = spec(0, lo=0, hi=2**31 - 1, doc="noise seed")

    def check(self, where: Where) -> None:
        return None
