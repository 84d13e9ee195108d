"""The liquid plant and the level sensors riding on the physics world, advanced once per control
cycle.

The plant sees the container's ACTUAL motion (the physics engine), never the plan: this is what
makes the slosh figures of a run an independent check of the planner's pendulum. Sampled at the
sensor rate for the recorder.

One call per advance of the world (a control cycle of CSP interpolation): the input is the cycle's
mean acceleration (velocity difference over the cycle, see bench/plant/container_motion.py), held
over the cycle, so the plant's exact zero-order-hold update covers the whole cycle in one step. A
sensor or surface instant inside the cycle splits it: the plant is advanced exactly to the instant
with the same held input, read, then on to the cycle's end (the ZOH solution over a + b equals the
one over a, then over b). This is the state the former per-physics-step stepping gave at the same
instants: its sliding one-cycle window held the same mean over the same steps.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from bench.plant.container_motion import CycleMotion
from bench.plant.level_sensors import LevelSensorPair, LevelSensorSpec
from bench.plant.liquid.multimode import MultiModeSlosh
from bench.plant.spill_margin import Vessel, vessel_margin
from robots.physics.stepping import GRAVITY
from robots.tank.container import ContainerGeometry

# Surface snapshots for the 3D view: a polar grid of the free surface, at this rate.
SURFACE_RATE = 25.0  # Hz
SURFACE_RINGS, SURFACE_SPOKES = 6, 24
# Re-discretise the plant when g_eff has moved by 0.1 %: the mode frequencies then err by at most
# 0.05 %, and a climbing path does not force a matrix exponential every step.
G_RTOL = 1e-3
# Below this share of g the liquid is nearly weightless under the container's motion: the linear
# model ends.
MIN_G_EFF = 0.2


@dataclass(frozen=True)
class LiquidRecord:
    t: np.ndarray  # (K,) s: sensor sample times
    levels: np.ndarray  # (K, 2) m: dp1, dp2 as the sensors report them
    true_levels: np.ndarray  # (K, 2) m: noise-free levels at the sensor points
    slope: np.ndarray  # (K, 2): true free-surface slope at the centre (container x, y)
    plane_slope: np.ndarray  # (K,): x slope of the least-squares plane through the whole surface
    accel_world: np.ndarray  # (K, 3) m/s^2: container acceleration from the physics engine
    g_eff: np.ndarray  # (K,) m/s^2: specific force along the container axis
    surface_t: np.ndarray  # (S,) s
    surface_points: np.ndarray  # (P, 2) m: container-frame grid points of the snapshots
    surface_height: np.ndarray  # (S, P) m: elevation above the still level
    invalid_reason: str = (
        ""  # non-empty when the motion left the linear model's range (the plant froze)
    )
    spill_margin: np.ndarray | None = (
        None  # (K,) m: lowest freeboard along the wall (bench/plant/spill_margin.py)
    )
    spill_azimuth: np.ndarray | None = None  # (K,) rad: where on the wall it is

    #: the fields with one row per sample (`bench.plant.record_clock`)
    PER_SAMPLE: ClassVar[tuple[str, ...]] = (
        "levels",
        "true_levels",
        "slope",
        "plane_slope",
        "accel_world",
        "g_eff",
        "spill_margin",
        "spill_azimuth",
    )


def surface_snapshots(snaps: list[tuple[float, np.ndarray]]) -> dict[str, np.ndarray]:
    """`surface_t` (S,) and `surface_height` (S, P) of a plant's (t, elevation) snapshots. Each
    snapshot is one append of a finished pair, so a signal that ends the run between two
    statements (SIGINT raises there) cannot leave times and heights of different lengths: it once
    did, and an interrupted run's recording failed."""
    return {
        "surface_t": np.array([t for t, _ in snaps]),
        "surface_height": np.array([h for _, h in snaps]),
    }


def plane_fit_nodes(
    radius: float, n_r: int = 12, n_theta: int = 8
) -> tuple[np.ndarray, np.ndarray]:
    """Points and weights w such that sum(w * eta) = the x slope of the least-squares plane
    through the surface, int eta x dA / int x^2 dA over the disk (Gauss-Legendre in r; equispaced
    angles are exact for the linear model's cos/sin theta families). This is the surface's mean
    tilt: the angle a pendulum model stands for."""
    xg, wg = np.polynomial.legendre.leggauss(n_r)
    r = 0.5 * radius * (xg + 1.0)
    wr = 0.5 * radius * wg
    th = 2 * np.pi * np.arange(n_theta) / n_theta
    rr, tt = np.meshgrid(r, th, indexing="ij")
    x = rr * np.cos(tt)
    w = (wr[:, None] * rr) * (2 * np.pi / n_theta) * x / (np.pi * radius**4 / 4.0)
    return np.column_stack([x.ravel(), (rr * np.sin(tt)).ravel()]), w.ravel()


def surface_grid(radius: float) -> np.ndarray:
    """Centre plus rings of points up to 95 % of the radius (the wall itself is a boundary
    layer)."""
    pts = [np.zeros((1, 2))]
    for i in range(1, SURFACE_RINGS + 1):
        r = 0.95 * radius * i / SURFACE_RINGS
        th = np.linspace(0, 2 * np.pi, SURFACE_SPOKES, endpoint=False)
        pts.append(np.column_stack([r * np.cos(th), r * np.sin(th)]))
    return np.vstack(pts)


class LiquidRig:
    """Call once per control cycle (an observer of a batched world: it reads `world.steps`);
    `record()` afterwards.

    `sensor_every`: physics steps per sensor sample. `motion` reads the container once per call."""

    def __init__(
        self,
        motion: CycleMotion,
        container: ContainerGeometry,
        sensor_spec: LevelSensorSpec,
        n_modes: int,
        nu: float,
        density: float,
        seed: int,
        sensor_every: int,
        physics_dt: float,
        damping: str = "boundary_layer",
    ) -> None:
        if sensor_every < 1:
            raise ValueError(f"sensor_every = {sensor_every}: must be >= 1 physics step")
        self.motion = motion
        self.sensor_every = sensor_every
        self._physics_dt = float(physics_dt)
        self.plant = MultiModeSlosh(
            container.inner_radius,
            container.fill_depth,
            n_modes,
            nu=nu,
            density=density,
            g_ref=GRAVITY,
            g_rtol=G_RTOL,
            damping=damping,
        )
        self.sensors = LevelSensorPair(
            self.plant, container.fill_depth, container.sensor_spacing, sensor_spec, rng=seed
        )
        self._grid = surface_grid(container.inner_radius)
        self._fit_pts, self._fit_w = plane_fit_nodes(container.inner_radius)
        self._surface_every = max(1, round(1.0 / (SURFACE_RATE * self._physics_dt)))
        self._steps = 0
        self.invalid_at: float | None = (
            None  # when the motion left what the linear liquid model can describe
        )
        self.invalid_reason = ""
        self.last_levels = (
            container.fill_depth,
            container.fill_depth,
        )  # what a sensor node would send now
        self._rows: list[tuple] = []
        self._surf: list[
            tuple[float, np.ndarray]
        ] = []  # (t, elevation) snapshots: `surface_snapshots`
        self.vessel = Vessel.of_container(container)
        self._wall_az, self._wall_pts = self.vessel.wall_points()

    def levels(self) -> tuple[float, float]:
        """The level source of a sensor node or driver: the sensors' latest reading, held between
        samples."""
        return self.last_levels

    def __call__(self, world) -> None:
        start, end = self._steps, world.steps
        if end <= start:
            return
        self._steps = end
        dt = self._physics_dt
        motion = self.motion
        motion.update((end - start) * dt)
        f, w, a = motion.inputs(GRAVITY)
        if self.invalid_at is None and f[2] < MIN_G_EFF * GRAVITY:
            # the container drops faster than the liquid would fall (a quick stop's deceleration
            # spike): the liquid leaves the bottom and the linear model has no answer; the plant
            # freezes and the run says when
            t = end * dt
            self.invalid_at = t
            self.invalid_reason = (
                f"liquid model invalid from t = {t:.3f} s: effective gravity {f[2]:.2f} m/s^2 "
                f"< {MIN_G_EFF:g} g (the liquid would leave the bottom); plant frozen"
            )
        at = start
        for k in self._instants(start, end):
            if self.invalid_at is None and k > at:
                self.plant.step((k - at) * dt, f, w, a)
            at = k
            if k == end or k % self.sensor_every == 0 or k % self._surface_every == 0:
                self._observe(k * dt, motion.acceleration, f[2], k % self._surface_every == 0)

    def _instants(self, start: int, end: int) -> list[int]:
        """Physics steps in (start, end] at which something is read, and `end`, in order."""
        out = {end}
        for every in (self.sensor_every, self._surface_every):
            out.update(range((start // every + 1) * every, end + 1, every))
        return sorted(out)

    def _observe(
        self, t: float, accel: tuple[float, float, float], g_eff: float, surface: bool
    ) -> None:
        sample = self.sensors.poll(t)
        if sample is not None:
            self.last_levels = (float(sample.levels[0]), float(sample.levels[1]))
            sx, sy = self.plant.surface_slope()
            plane = float(self._fit_w @ self.plant.elevation(self._fit_pts))
            margin, i = vessel_margin(self.vessel, self.plant, self._wall_pts)
            self._rows.append(
                (
                    t,
                    sample.levels,
                    sample.true_levels,
                    (sx, sy),
                    plane,
                    accel,
                    g_eff,
                    margin,
                    float(self._wall_az[i]),
                )
            )
        if surface:
            self._surf.append((t, self.plant.elevation(self._grid)))

    def record(self) -> LiquidRecord:
        if not self._rows:
            raise RuntimeError("the liquid rig recorded nothing: was it stepped?")
        t, lv, tl, sl, pl, acc, g, margin, az = zip(*self._rows, strict=True)
        return LiquidRecord(
            t=np.array(t),
            levels=np.array(lv),
            true_levels=np.array(tl),
            slope=np.array(sl),
            plane_slope=np.array(pl),
            accel_world=np.array(acc),
            g_eff=np.array(g),
            **surface_snapshots(self._surf),
            surface_points=self._grid,
            invalid_reason=self.invalid_reason,
            spill_margin=np.array(margin),
            spill_azimuth=np.array(az),
        )
