"""Spill margin: a still tilted surface against exact geometry, and the plan check on the
water-tank plan."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.optimize import brentq

import scenarios
from bench.plant.liquid import MultiModeSlosh
from bench.plant.spill_margin import SpillRefused, Vessel, check_plan, evaluate_plan
from bench.rigs.tank.plan import container_geometry
from planner.timing_methods import plan_timing
from planner.trajectory import Trajectory
from robots.tank.container import ContainerGeometry
from scenarios.loader import SHIPPED


def _held(tilt: float, seconds: float = 0.2, dt: float = 1e-3) -> Trajectory:
    n = int(round(seconds / dt)) + 1
    z = np.zeros(n)
    return Trajectory(
        t=np.arange(n) * dt,
        position=np.zeros((n, 3)),
        velocity=np.zeros((n, 3)),
        acceleration=np.zeros((n, 3)),
        tilt=np.full(n, tilt),
        tilt_rate=z,
        tilt_acceleration=z.copy(),
        segment=np.full(n, -1),
        motion_start=0.0,
        arrival=0.0,
    )


def _exact_tilted_margin(radius: float, height: float, depth: float, tilt: float) -> float:
    """A cylinder turned by `tilt` about y, its water level in the world: the level c found from
    the volume (quadrature over the disk, the column clipped to the bottom and the rim), then the
    lowest along-axis gap between the water line and the rim over the wall."""
    c, s = math.cos(tilt), math.sin(tilt)

    def column(
        x: float, level: float
    ) -> float:  # wet length along the axis above (x, y): world z = -s x + c z
        return min(max((level + s * x) / c, 0.0), height)

    def volume(level: float) -> float:
        return quad(
            lambda x: 2.0 * math.sqrt(radius**2 - x**2) * column(x, level),
            -radius,
            radius,
            epsabs=1e-14,
            limit=200,
        )[0]

    level = brentq(
        lambda lv: volume(lv) - math.pi * radius**2 * depth, -height, 2 * height, xtol=1e-14
    )
    az = np.linspace(0.0, 2 * math.pi, 3601)
    wet = (level + s * radius * np.cos(az)) / c
    return float(np.min(height - wet))


@pytest.mark.parametrize("tilt", [math.radians(20.0), math.radians(-35.0)])
def test_still_surface_in_a_tilted_cylinder_agrees_with_exact_geometry(tilt: float) -> None:
    g = ContainerGeometry(inner_radius=0.073, inner_height=0.20, fill_depth=0.10)
    res = evaluate_plan(_held(tilt), Vessel.of_container(g), MultiModeSlosh(0.073, 0.10, 3))
    exact = _exact_tilted_margin(0.073, 0.20, 0.10, tilt)
    assert res.minimum == pytest.approx(exact, abs=1e-7)
    assert np.ptp(res.margin) < 1e-9  # settled: the surface does not move
    assert (
        exact < 0.1 - 0.073 * math.tan(abs(tilt)) + 1e-6
    )  # the low side of the rim is the close one
    # the liquid piles up on the side that went down: container +x for a positive tilt about y
    assert math.cos(res.azimuth_of_minimum) == pytest.approx(math.copysign(1.0, tilt), abs=1e-9)


def _water_tank():
    sc = scenarios.loads((SHIPPED / "water_tank.toml").read_text(), "water_tank.toml")
    return container_geometry(sc), plan_timing(sc)


def test_fill_near_the_rim_is_refused_and_a_lower_fill_passes() -> None:
    geom, traj = _water_tank()
    near = dataclasses.replace(geom, fill_depth=0.195)
    with pytest.raises(
        SpillRefused, match=r"at t = \d+\.\d+ s the surface spills over the rim: spill margin -"
    ):
        check_plan(
            traj, Vessel.of_container(near), MultiModeSlosh(near.inner_radius, near.fill_depth, 3)
        )
    low = dataclasses.replace(geom, fill_depth=0.18)
    res = check_plan(
        traj, Vessel.of_container(low), MultiModeSlosh(low.inner_radius, low.fill_depth, 3)
    )
    assert res.first_violation is None and res.minimum > 0.0
    # deep fill (tanh(k h) = 0.987 at h = 0.10 m): the wall wave hardly depends on depth, so 80 mm
    # more water takes 80 mm off the margin, to within a few % of the ~8 mm wave (w_1 moves 0.65 %)
    base = evaluate_plan(
        traj, Vessel.of_container(geom), MultiModeSlosh(geom.inner_radius, geom.fill_depth, 3)
    )
    assert res.minimum == pytest.approx(base.minimum - 0.08, abs=5e-4)


def test_a_limit_refuses_a_plan_that_does_not_spill() -> None:
    geom, traj = _water_tank()
    low = dataclasses.replace(geom, fill_depth=0.18)
    vessel, plant = Vessel.of_container(low), MultiModeSlosh(low.inner_radius, low.fill_depth, 3)
    free = evaluate_plan(traj, vessel, plant, every=4)
    with pytest.raises(SpillRefused, match="closer to the rim than the limit"):
        check_plan(traj, vessel, plant, limit=free.minimum + 1e-3, every=4)


def test_bad_vessel_is_named() -> None:
    with pytest.raises(
        ValueError, match=r"Vessel.still_depth = 0.3: must be in \(0, rim_height = 0.2\) m"
    ):
        Vessel(0.073, 0.2, 0.3)
