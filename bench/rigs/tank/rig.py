"""The rig of a robot carrying the water tank: plan ([path], [timing]), the spill check on the
plan, and the plant. Shared by every robot that carries the tank (the arm, the linear stage); the
shared pipeline (`bench.run.pipeline`) drives it; nothing is written here."""

from __future__ import annotations

from bench.rigs.tank.plan import TankPlan, plan_tank
from bench.rigs.tank.plant import TankPlant
from robots.seam import Robot
from scenarios import Scenario


class TankRig:
    """A robot carrying the water tank (`robot.container`), planned by [path] and [timing]; the
    robot's own rig (bench/rigs/<robot>/) builds the robot from the scenario and names its view."""

    has_level_sensors = True
    slosh_limits_section = "timing"  # where a scenario states phi_max / phi_res for this rig

    def __init__(self, sc: Scenario, robot: Robot) -> None:
        self.scenario = sc
        self.robot = robot

    @property
    def sensor_spacing(self) -> float:
        """m between the two level sensors (formula 38's Bp)."""
        return self.robot.container.sensor_spacing

    def plan(self) -> TankPlan:
        return plan_tank(self.scenario, self.robot)

    @property
    def timed_as_curve(self) -> bool:
        """A curved path is timed as a whole; the sharp polyline segment by segment."""
        return self.scenario.path.curved

    def curve_case(self):
        """(CurveCase, geometry) of a curved [path]: the whole-path timing comparison's input."""
        from bench.planning.scenario_path import upright_geometry
        from planner.curves.geometry import AxisMap
        from planner.min_time.segment import Limits
        from planner.studies.path_timing import CurveCase
        from planner.timing_methods import slosh_params

        sc, t = self.scenario, self.scenario.timing
        geom = upright_geometry(sc)
        return CurveCase(
            sc.name,
            slosh_params(sc),
            geom,
            Limits(t.a_max, t.j_max, t.phi_max, t.phi_res),
            AxisMap.of_robot(self.robot, geom),
        ), geom

    def spill_model(self):
        """(vessel, liquid plant, plant origin in the carried frame): what the spill margin of a
        motion needs."""
        from bench.plant.liquid import MultiModeSlosh
        from bench.plant.spill_margin import Vessel

        sc, c = self.scenario, self.robot.container
        plant = MultiModeSlosh(
            c.inner_radius,
            c.fill_depth,
            sc.liquid.n_modes,
            nu=sc.liquid.kinematic_viscosity,
            density=sc.liquid.density,
            damping=sc.liquid.damping,
        )
        return Vessel.of_container(c), plant, None

    def open_plant(self, plan: TankPlan, rows: int) -> TankPlant:
        return TankPlant(self.scenario, self.robot, plan, rows)
