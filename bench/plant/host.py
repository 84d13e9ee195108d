"""The plant side of a two-process HIL run, as hardware would be: the robot's physics world, the
liquid and the level sensors (where the rig has them) live behind the bus, in the process that
runs the simulated drives (`bench drives --scenario`). It is the same `Plant` the one-process run
opens (`bench.rigs`), at the plan's start; at the end it writes its ground truth into a recording
that shares the master's recording id."""

from __future__ import annotations

from bench.rigs.base import Plant, rig_for
from bench.run.loop import stream_rows
from scenarios import Scenario


def scenario_plant(sc: Scenario) -> tuple[Plant, int]:
    """(the scenario's plant at its plan's start, the robot's number of axes)."""
    rig = rig_for(sc)
    plan = rig.plan()
    rows = stream_rows(rig.robot.axes, sc.bench.control_period, len(plan.q))
    return rig.open_plant(plan, rows), len(rig.robot.axes)
