"""Spill margin (freeboard): how far below the rim the free surface stays, all along the wall, at
every instant.

Why: the slosh angle says nothing about spilling; a 190 mm fill in a 200 mm container, or a ladle
held at 20 deg, can spill at a slosh angle that is "clean". The margin is measured where liquid
leaves a vessel: at the wall.

Vessel frame = the liquid plant's frame (origin at the centre of the inner bottom, z up the vessel
axis). The plant (`bench.plant.liquid.MultiModeSlosh`, all modes plus its static correction) gives
the surface elevation eta at the wall points (R cos t, R sin t); its inputs carry the tilt (a still
surface in a vessel tilted by gamma is the plane eta = tan(gamma) x in this frame, exact in the
plant for a cylinder). The surface meets the wall at height h + eta; the rim is at z = H; along a
wall whose generator leans by `wall_lean` from the axis that vertical gap is (H - h - eta) /
cos(wall_lean). The margin at an instant is its minimum over the wall; negative = a spill.

`evaluate_plan` runs the plant's model on a planned motion (no physics engine, no tracking) so that
a plan can be refused before anything is streamed; `check_plan` raises `SpillRefused` naming time,
margin and limit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from bench.plant.liquid import G0, MultiModeSlosh, container_inputs
from planner.trajectory import Trajectory

WALL_POINTS = 72  # azimuths on the wall (5 deg): mode 3's wall pattern cos(t) is resolved to 0.1 %


class Cylinder(Protocol):
    """An upright cylindrical vessel (m)."""

    inner_radius: float
    inner_height: float
    fill_depth: float


@dataclass(frozen=True)
class Vessel:
    """What the margin needs of a vessel, in the plant's frame (m, rad)."""

    wall_radius: float  # where the plant's surface meets the wall (the plant's cylinder radius)
    rim_height: float  # H: rim above the inner bottom, along the axis
    still_depth: float  # h: the plant's still depth
    wall_lean: float = (
        0.0  # angle of the wall's generator to the axis (frustum), for the along-wall distance
    )
    lip_azimuth: float = 0.0  # azimuth of the pouring lip (ladle: toward +x, the side it tips to)

    def __post_init__(self) -> None:
        for name, ok, allowed in (
            ("wall_radius", self.wall_radius > 0, "> 0 m"),
            (
                "still_depth",
                0 < self.still_depth < self.rim_height,
                f"in (0, rim_height = {self.rim_height}) m",
            ),
            ("wall_lean", 0 <= self.wall_lean < math.pi / 2, "in [0, pi/2) rad"),
        ):
            if not (math.isfinite(getattr(self, name)) and ok):
                raise ValueError(f"Vessel.{name} = {getattr(self, name)!r}: must be {allowed}")

    @classmethod
    def of_container(cls, c: Cylinder) -> Vessel:
        """An upright cylinder (the water tank): its wall, rim and fill."""
        return cls(c.inner_radius, c.inner_height, c.fill_depth)

    @classmethod
    def of_frustum(
        cls,
        top_diameter: float,
        bottom_diameter: float,
        height: float,
        plant_radius: float,
        fill_depth: float,
    ) -> Vessel:
        """A frustum's rim (its height) over the plant's equivalent cylinder; the wall leans as
        the frustum's."""
        lean = math.atan2(0.5 * (top_diameter - bottom_diameter), height)
        return cls(plant_radius, height, fill_depth, lean)

    def wall_points(self, n: int = WALL_POINTS) -> tuple[np.ndarray, np.ndarray]:
        """Azimuths (n,) and wall points (n, 2) just inside the wall (the plant refuses points
        beyond R)."""
        az = self.lip_azimuth + np.linspace(0.0, 2.0 * math.pi, n, endpoint=False)
        r = self.wall_radius * (1.0 - 1e-13)
        return az, np.column_stack([r * np.cos(az), r * np.sin(az)])

    def margin(self, eta_wall: np.ndarray) -> np.ndarray:
        """Along-wall distance from the surface to the rim for wall elevations eta (m); negative
        = over the rim."""
        return (self.rim_height - self.still_depth - np.asarray(eta_wall)) / math.cos(
            self.wall_lean
        )

    def rim_point(self, azimuth: float) -> np.ndarray:
        """Rim point (3,) in the vessel frame above the wall point at `azimuth` (the rim's radius
        leans out)."""
        r = self.wall_radius + (self.rim_height - self.still_depth) * math.tan(self.wall_lean)
        return np.array([r * math.cos(azimuth), r * math.sin(azimuth), self.rim_height])


@dataclass(frozen=True)
class SpillMargin:
    t: np.ndarray  # (N,) s
    margin: np.ndarray  # (N,) m: the lowest distance to the rim along the wall at each instant
    azimuth: np.ndarray  # (N,) rad: where on the wall that lowest distance is
    limit: float  # m: the margin a plan must keep

    @property
    def minimum(self) -> float:
        return float(self.margin.min())

    @property
    def time_of_minimum(self) -> float:
        return float(self.t[int(np.argmin(self.margin))])

    @property
    def azimuth_of_minimum(self) -> float:
        return float(self.azimuth[int(np.argmin(self.margin))])

    @property
    def first_violation(self) -> float | None:
        """First time (s) the margin goes below the limit (below 0: a spill), None if never."""
        bad = np.nonzero(self.margin < self.limit)[0]
        return float(self.t[bad[0]]) if bad.size else None

    @property
    def spills(self) -> bool:
        return self.minimum < 0.0

    def as_dict(self) -> dict[str, float | bool | None]:
        return {
            "min_margin_m": self.minimum,
            "time_s": self.time_of_minimum,
            "azimuth_rad": self.azimuth_of_minimum,
            "limit_m": self.limit,
            "first_violation_s": self.first_violation,
            "spill": self.spills,
        }


class SpillRefused(ValueError):
    """A planned motion whose modelled margin goes below the limit: refused before streaming."""


def vessel_margin(vessel: Vessel, plant: MultiModeSlosh, points: np.ndarray) -> tuple[float, int]:
    """(lowest margin, index of the wall point) for the plant's present surface."""
    m = vessel.margin(plant.elevation(points))
    i = int(np.argmin(m))
    return float(m[i]), i


def _rot_y(angle: np.ndarray) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    r = np.zeros((angle.size, 3, 3))
    r[:, 0, 0], r[:, 0, 2], r[:, 1, 1], r[:, 2, 0], r[:, 2, 2] = c, s, 1.0, -s, c
    return r


def evaluate_plan(
    traj: Trajectory,
    vessel: Vessel,
    plant: MultiModeSlosh,
    *,
    offset: np.ndarray | None = None,
    limit: float = 0.0,
    every: int = 1,
) -> SpillMargin:
    """The margin along a planned motion in the plant's model, the plant started at rest in
    equilibrium.

    traj: the carried frame (its tilt about world y); offset: the plant's origin (inner bottom
    centre) in that frame (0 for the arm's container frame, `Ladle.cavity_bottom` for the ladle's
    tilt centre). Inputs are the planned acceleration of the plant's origin (a_O = a + alpha x r
    + omega x (omega x r)), held per step."""
    if every < 1:
        raise ValueError(f"every = {every}: must be >= 1 sample")
    r_off = np.zeros(3) if offset is None else np.asarray(offset, dtype=float)
    rot = _rot_y(np.asarray(traj.tilt, dtype=float))
    omega = np.zeros((traj.t.size, 3))
    alpha = np.zeros_like(omega)
    omega[:, 1], alpha[:, 1] = traj.tilt_rate, traj.tilt_acceleration
    lever = rot @ r_off
    acc = traj.acceleration + np.cross(alpha, lever) + np.cross(omega, np.cross(omega, lever))
    f0, _, _ = container_inputs(acc[0], rot[0], omega[0], alpha[0], g=G0)
    plant.reset()
    eq = -np.outer(f0[:2], plant.modes.c) / f0[2]  # still surface at the starting tilt
    plant.set_modal_state(eq, np.zeros_like(eq))
    plant.step(
        1e-9, *container_inputs(acc[0], rot[0], omega[0], alpha[0], g=G0)
    )  # hold the start inputs (the
    # static part of the surface is read from them); the modes are in equilibrium, so 1 ns moves
    # nothing
    az, pts = vessel.wall_points()
    idx = np.arange(0, traj.t.size, every)
    # every sample's inputs at once (container_inputs, vectorised: row v @ rot = rot.T @ v)
    acc_g = acc + np.array([0.0, 0.0, G0])
    inputs = np.hstack([np.einsum("ni,nij->nj", v, rot) for v in (acc_g, omega, alpha)])
    # one held step per sampling interval [idx[j-1], idx[j]), on the interval's mean inputs (the
    # exact ZOH of the means: the bench's rig holds a cycle's mean the same way); `every` samples
    # of 1 ms are far below a slosh period
    means = (
        np.add.reduceat(inputs[: idx[-1]], idx[:-1], axis=0) / np.diff(idx)[:, None]
        if idx.size > 1
        else np.empty((0, 9))
    )
    steps = np.diff(np.asarray(traj.t, dtype=float)[idx])
    yaw, z0 = plant.surface_state()
    yaws, zs = np.empty(idx.size), np.empty((idx.size, z0.size))
    yaws[0], zs[0] = yaw, z0
    for row in range(1, idx.size):
        m = means[row - 1]
        plant.step(float(steps[row - 1]), m[0:3], m[3:6], m[6:9])
        yaws[row], zs[row] = plant.surface_state()
    eta = plant.elevations(pts, yaws, zs)  # the wall's elevation per sample, in one product
    margin = vessel.margin(eta)
    lowest = np.argmin(margin, axis=1)
    rows = np.arange(idx.size)
    return SpillMargin(
        np.asarray(traj.t, dtype=float)[idx], margin[rows, lowest], az[lowest], float(limit)
    )


def check_rig_plan(model: tuple, traj: Trajectory) -> SpillMargin:
    """A rig's `spill_model()` (vessel, plant, origin) on its planned motion, before anything
    starts: `SpillRefused` naming the time, the margin and the limit if the liquid would go over
    the rim."""
    vessel, plant, offset = model
    return check_plan(traj, vessel, plant, limit=0.0, offset=offset, every=10)


def check_plan(
    traj: Trajectory,
    vessel: Vessel,
    plant: MultiModeSlosh,
    *,
    limit: float = 0.0,
    offset: np.ndarray | None = None,
    every: int = 1,
) -> SpillMargin:
    """`evaluate_plan`, raising `SpillRefused` at the first instant the margin goes below
    `limit`."""
    res = evaluate_plan(traj, vessel, plant, offset=offset, limit=limit, every=every)
    t = res.first_violation
    if t is not None:
        i = int(np.nonzero(res.t == t)[0][0])
        what = (
            "spills over the rim" if res.margin[i] < 0 else "comes closer to the rim than the limit"
        )
        raise SpillRefused(
            f"plan refused: at t = {t:.3f} s the surface {what}: spill margin "
            f"{res.margin[i] * 1e3:.2f}"
            f" mm at azimuth {math.degrees(res.azimuth[i]):.0f} deg < limit {limit * 1e3:.2f} mm "
            f"(minimum {res.minimum * 1e3:.2f} mm at t = {res.time_of_minimum:.3f} s)"
        )
    return res
