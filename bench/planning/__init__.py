"""Scenario -> planner glue: the arm's container plan, the 4-UPU path case from [path_plan],
singular maps."""
