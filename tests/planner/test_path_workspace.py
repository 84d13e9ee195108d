"""The path planner's search box is the paper's sec. 2 workspace, stated twice on purpose (the
planner imports no robot): it must be the 4-UPU model's ranges, exactly."""

from __future__ import annotations

from planner.path.layout import GAMMA_RANGE, OX_RANGE, OZ_RANGE
from robots.upu.geometry import WORKSPACE


def test_the_planner_box_is_the_mechanism_workspace() -> None:
    assert OX_RANGE == tuple(WORKSPACE.ox)
    assert OZ_RANGE == tuple(WORKSPACE.oz)
    assert GAMMA_RANGE == tuple(WORKSPACE.gamma)
