"""Two simulated level sensors on the container's inner bottom (the paper's dp_1, dp_2 of formula
38).

Positions: the URDF frames `level_sensor_1` at (-Bp/2, 0) and `level_sensor_2` at (+Bp/2, 0) of the
container frame. A sample is: true level -> + Gaussian noise (seeded numpy Generator) -> quantised
to the resolution -> clipped to [0, full scale] -> delayed by `latency_samples` samples.

Transduction:
- "surface" (default, the bench's convention): level = still depth + local surface elevation, what a
  sensor following the surface at that point reports.
- "bottom_pressure": what a bottom-mounted hydrostatic sensor really reads, p_bottom / (rho_cal
  g_cal). It sees a quasi-static tilt fully but free sloshing of mode 1 only by sech(k_1 h) (0.16
  for the bench's container), and the still level scaled by g_eff/g during vertical acceleration.

Default numbers: Honeywell TruStability HSC series, 60 mbar gage, liquid-media option (port 1),
digital output; datasheet: liquid media for ranges above 40 mbar, digital output updated at ~2 kHz,
accuracy +-0.25 %FSS BFSL. Assumptions (not read from the datasheet here): 14-bit output spanning
10-90 % of 2^14 counts (13 107 counts over 60 mbar, 0.458 Pa = 0.047 mm of water per count), noise 1
count RMS, and the ~0.5 ms update plus response negligible at 100 Hz (latency 0 samples). See
docs/liquid_plant.md.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass
from typing import Literal

import numpy as np

from bench.plant.liquid.base import G0, LiquidModel

_RHO_WATER = 998.2  # kg/m^3 at 20 C
_FSS_PA = 6000.0  # 60 mbar
_COUNTS = 0.8 * 2**14  # 13 107 counts over the full-scale span (assumption, see module doc)
HSC_COUNT_M = _FSS_PA / _COUNTS / (_RHO_WATER * G0)  # one count in metres of water, 4.67e-5 m


@dataclass(frozen=True)
class LevelSensorSpec:
    """One sensor's behaviour; defaults are the HSC 60 mbar gage sensor read at the bench's 100
    Hz (SI)."""

    sample_rate: float = 100.0  # Hz; the HSC updates at ~2 kHz, so up to 2000
    noise_std: float = HSC_COUNT_M  # m, Gaussian, 1 count RMS (assumption)
    resolution: float = HSC_COUNT_M  # m, one output count; 0 = no quantisation
    latency_samples: int = 0  # delay line length in samples
    full_scale: float = _FSS_PA / (_RHO_WATER * G0)  # m of water, 0.613 m
    transduction: Literal["surface", "bottom_pressure"] = "surface"
    calibration_density: float = _RHO_WATER  # kg/m^3, to turn pressure into level
    calibration_g: float = G0  # m/s^2

    def __post_init__(self) -> None:
        def need(name: str, ok: bool, allowed: str) -> None:
            value = getattr(self, name)
            if not ok:
                raise ValueError(f"LevelSensorSpec.{name} = {value!r}: must be {allowed}")

        fin = math.isfinite
        need(
            "sample_rate", fin(self.sample_rate) and 0 < self.sample_rate <= 2000, "in (0, 2000] Hz"
        )
        need("noise_std", fin(self.noise_std) and self.noise_std >= 0, ">= 0 m")
        need(
            "resolution",
            fin(self.resolution) and 0 <= self.resolution < self.full_scale,
            "in [0, full_scale) m",
        )
        need(
            "latency_samples",
            isinstance(self.latency_samples, int) and 0 <= self.latency_samples <= 1000,
            "an integer in [0, 1000]",
        )
        need("full_scale", fin(self.full_scale) and self.full_scale > 0, "> 0 m")
        need(
            "transduction",
            self.transduction in ("surface", "bottom_pressure"),
            "'surface' or 'bottom_pressure'",
        )
        need(
            "calibration_density",
            fin(self.calibration_density) and self.calibration_density > 0,
            "> 0 kg/m^3",
        )
        need("calibration_g", fin(self.calibration_g) and self.calibration_g > 0, "> 0 m/s^2")


@dataclass(frozen=True)
class LevelSample:
    """One reading of the pair: delivered at `t`, measured at `t_measured` (= t - latency)."""

    t: float
    t_measured: float
    levels: np.ndarray  # (dp1, dp2) as reported (m)
    true_levels: np.ndarray  # noise-free, unquantised levels at t_measured (m)


class LevelSensorPair:
    """Samples a liquid plant at two container-frame points at the spec's rate."""

    def __init__(
        self,
        plant: LiquidModel,
        still_depth: float,
        spacing: float,
        spec: LevelSensorSpec | None = None,
        rng: np.random.Generator | int | None = 0,
    ) -> None:
        if not (math.isfinite(still_depth) and still_depth > 0):
            raise ValueError(f"still_depth = {still_depth!r}: must be > 0 m")
        if not (math.isfinite(spacing) and spacing > 0):
            raise ValueError(f"spacing = {spacing!r}: must be > 0 m (the paper's Bp)")
        self.plant, self.still_depth, self.spacing = plant, float(still_depth), float(spacing)
        self.spec = spec or LevelSensorSpec()
        self.points = np.array(
            [[-0.5 * spacing, 0.0], [0.5 * spacing, 0.0]]
        )  # level_sensor_1, level_sensor_2
        self._seed = rng
        self.reset()

    def reset(self) -> None:
        self._rng = (
            self._seed
            if isinstance(self._seed, np.random.Generator)
            else np.random.default_rng(self._seed)
        )
        self._line: deque[tuple[float, np.ndarray, np.ndarray]] = deque(
            maxlen=self.spec.latency_samples + 1
        )
        self._k = 0  # index of the next sample instant k / sample_rate

    def true_levels(self) -> np.ndarray:
        """Noise-free levels the two sensors would report now (m)."""
        if self.spec.transduction == "surface":
            return self.still_depth + self.plant.elevation(self.points)
        return self.plant.bottom_pressure(self.points) / (
            self.spec.calibration_density * self.spec.calibration_g
        )

    def sample(self, t: float) -> LevelSample:
        """Measure now (time t) and deliver the reading that leaves the delay line."""
        s = self.spec
        true = self.true_levels()
        meas = true + s.noise_std * self._rng.standard_normal(2) if s.noise_std > 0 else true.copy()
        if s.resolution > 0:
            meas = (
                np.rint(meas / s.resolution) * s.resolution
            )  # np.round's own kernel, without its wrapper
        self._line.append(
            (t, np.minimum(np.maximum(meas, 0.0), s.full_scale), true)
        )  # = np.clip, ufuncs
        t_meas, levels, true_then = self._line[
            0
        ]  # before the line fills, the first reading repeats
        return LevelSample(t, t_meas, levels, true_then)

    def poll(self, t: float) -> LevelSample | None:
        """Call after each physics step at sim time t: a sample when a sample instant k/rate has
        been reached."""
        if t + 1e-9 < self._k / self.spec.sample_rate:
            return None
        self._k = math.floor(t * self.spec.sample_rate + 1e-9) + 1
        return self.sample(t)
