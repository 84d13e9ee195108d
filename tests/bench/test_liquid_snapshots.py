"""The liquid plants' surface snapshots stay whole when a signal ends the run mid-snapshot: times
and heights of the same length, so an interrupted run's recording still has a surface to draw (it
once failed on 55 against 54)."""

from __future__ import annotations

import numpy as np
import pytest

from bench.plant.level_sensors import LevelSensorSpec
from bench.plant.liquid_rig import LiquidRig
from bench.run.signals import RunInterrupted
from robots.arm.urdf import DEFAULT_CONTAINER


def test_a_signal_inside_a_surface_snapshot_leaves_times_and_heights_of_one_length() -> None:
    rig = LiquidRig(
        None,
        DEFAULT_CONTAINER,
        LevelSensorSpec(),
        n_modes=3,
        nu=1e-6,
        density=1000.0,
        seed=0,
        sensor_every=10,
        physics_dt=1e-3,
    )
    for k in range(1, 4):
        rig._observe(k * 0.01, (0.0, 0.0, 0.0), 9.81, surface=True)
    elevation = rig.plant.elevation

    def interrupted(points):
        out = elevation(points)
        if (
            points is rig._grid
        ):  # the surface snapshot's own evaluation (the sensors read other points)
            raise RunInterrupted(2)  # SIGINT, raised by the run's handler between two bytecodes
        return out

    rig.plant.elevation = interrupted
    with pytest.raises(RunInterrupted):
        rig._observe(0.04, (0.0, 0.0, 0.0), 9.81, surface=True)
    rec = rig.record()
    assert len(rec.surface_t) == len(rec.surface_height) == 3
    assert np.all(np.diff(rec.surface_t) > 0) and rec.surface_height.shape[1] == len(
        rec.surface_points
    )
