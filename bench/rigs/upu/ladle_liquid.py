"""The liquid in the ladle: the equivalent upright cylinder's multi-mode slosh, fed by the ladle
link's actual motion in the 4-UPU world (one observer call per physics step), started still at
the ladle's start tilt."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from bench.plant.container_motion import ContainerMotion
from bench.plant.liquid.base import container_inputs
from bench.plant.liquid.multimode import MultiModeSlosh
from bench.plant.liquid_rig import SURFACE_RATE, plane_fit_nodes, surface_grid, surface_snapshots
from bench.plant.spill_margin import Vessel, vessel_margin
from robots.physics.stepping import GRAVITY
from robots.upu.ladle import LADLE, Ladle
from robots.upu.world import LADLE_LINK, UpuWorld
from scenarios import Scenario

G_RTOL = 1e-3  # re-discretise the plant when g_eff moves by 0.1 % (as bench/plant/liquid_rig.py)


def ladle_vessel(ladle: Ladle, plant_radius: float, fill_depth: float | None = None) -> Vessel:
    """The ladle's rim (cavity height) over the plant's equivalent cylinder; the wall leans as
    the frustum."""
    return Vessel.of_frustum(
        ladle.top_diameter,
        ladle.bottom_diameter,
        ladle.height,
        plant_radius,
        ladle.fill_depth if fill_depth is None else fill_depth,
    )


class OffsetLinkMotion(ContainerMotion):
    """ContainerMotion of a point fixed on a link at `offset` (link frame): the equivalent
    cylinder's bottom centre, the origin the liquid plant's inputs refer to
    (bench/plant/liquid/base.py)."""

    def __init__(self, read, dt: float, offset: np.ndarray, window: int = 1) -> None:
        self.offset = np.asarray(offset, dtype=float)
        super().__init__(read, dt, window)

    def _read(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        frame, rot, v, w = super()._read()
        r = rot @ self.offset
        return frame + r, rot, v + np.cross(w, r), w


@dataclass(frozen=True)
class LadleLiquidRecord:
    t: np.ndarray  # (K,) s, at the sensor rate
    plane_slope: np.ndarray  # (K,) x slope of the least-squares plane of the surface, ladle axes
    centre_slope: np.ndarray  # (K,) slope at the centre
    tilt: np.ndarray  # (K,) rad: the ladle's actual tilt about +y (physics engine)
    accel_world: np.ndarray  # (K, 3) m/s^2 of the cylinder's bottom centre
    g_eff: np.ndarray  # (K,) m/s^2 along the ladle axis
    surface_t: np.ndarray  # (S,) s
    surface_points: np.ndarray  # (P, 2) m, ladle frame
    surface_height: np.ndarray  # (S, P) m above the still level
    bottom_offset: np.ndarray  # (3,) m: cylinder bottom centre in the ladle frame
    spill_margin: np.ndarray | None = None  # (K,) m: lowest freeboard along the wall to the rim
    spill_azimuth: np.ndarray | None = (
        None  # (K,) rad: where on the wall (0: +x of the ladle, the pouring lip)
    )

    #: the fields with one row per sample (`bench.plant.record_clock`)
    PER_SAMPLE: ClassVar[tuple[str, ...]] = (
        "plane_slope",
        "centre_slope",
        "tilt",
        "accel_world",
        "g_eff",
        "spill_margin",
        "spill_azimuth",
    )


class LadleLiquid:
    """The equivalent cylinder's `MultiModeSlosh`, started at rest in equilibrium at the ladle's
    start tilt; a world observer (call once per physics step), `record()` afterwards."""

    def __init__(self, sc: Scenario, world: UpuWorld) -> None:
        lm, clock = sc.ladle, sc.bench
        self.every = math.gcd(clock.steps_per_control, clock.steps_per_sensor)
        self._record_every = clock.steps_per_sensor
        self._physics_dt = clock.physics_dt
        self.offset = LADLE.cavity_bottom
        self.motion = OffsetLinkMotion(
            world.link_reader(LADLE_LINK),
            clock.physics_dt * self.every,
            self.offset,
            window=clock.steps_per_control // self.every,
        )
        rot = self.motion.state.rotation
        f0 = rot.T @ np.array([0.0, 0.0, GRAVITY])
        self.plant = MultiModeSlosh(
            lm.inner_radius_equivalent,
            lm.fill_depth,
            lm.n_modes,
            nu=lm.kinematic_viscosity,
            density=lm.density,
            g_ref=float(f0[2]),
            g_rtol=G_RTOL,
            damping=sc.liquid.damping,
        )
        self.vessel = ladle_vessel(LADLE, lm.inner_radius_equivalent, lm.fill_depth)
        self._wall_az, self._wall_pts = self.vessel.wall_points()
        eq = (
            -np.outer(f0[:2], self.plant.modes.c) / f0[2]
        )  # static tilted plane: A = -c f / g_eff per family
        self.plant.set_modal_state(eq, np.zeros_like(eq))
        self._grid = surface_grid(lm.inner_radius_equivalent)
        self._fit_pts, self._fit_w = plane_fit_nodes(lm.inner_radius_equivalent)
        self._surface_every = max(1, round(1.0 / (SURFACE_RATE * clock.physics_dt)))
        self._steps = 0
        self._rows: list[tuple] = []
        self._surf: list[
            tuple[float, np.ndarray]
        ] = []  # (t, elevation) snapshots: `surface_snapshots`

    def __call__(self, world: UpuWorld) -> None:
        self._steps += 1
        if self._steps % self.every:
            return
        kin = self.motion.update()
        f, w, a = container_inputs(kin.acceleration, kin.rotation, kin.omega, kin.alpha, g=GRAVITY)
        self.plant.step(self.every * self._physics_dt, f, w, a)
        t = self._steps * self._physics_dt
        if self._steps % self._record_every == 0:
            plane = float(self._fit_w @ self.plant.elevation(self._fit_pts))
            tilt = float(np.arctan2(kin.rotation[0, 2], kin.rotation[0, 0]))
            margin, i = vessel_margin(self.vessel, self.plant, self._wall_pts)
            self._rows.append(
                (
                    t,
                    plane,
                    self.plant.surface_slope()[0],
                    tilt,
                    kin.acceleration.copy(),
                    f[2],
                    margin,
                    float(self._wall_az[i]),
                )
            )
        if self._steps % self._surface_every == 0:
            self._surf.append((t, self.plant.elevation(self._grid)))

    def record(self) -> LadleLiquidRecord:
        if not self._rows:
            raise RuntimeError("the ladle's liquid recorded nothing: was it stepped?")
        t, pl, cs, tilt, acc, g, margin, az = (np.array(c) for c in zip(*self._rows, strict=True))
        return LadleLiquidRecord(
            t=t,
            plane_slope=pl,
            centre_slope=cs,
            tilt=tilt,
            accel_world=acc,
            g_eff=g,
            **surface_snapshots(self._surf),
            surface_points=self._grid,
            bottom_offset=self.offset.copy(),
            spill_margin=margin,
            spill_azimuth=az,
        )
