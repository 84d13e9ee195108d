"""The 4-UPU's rig: the pouring mechanism carrying the ladle, the ladle's liquid riding on its
world, and the run's record (`UpuRun`). The shared pipeline (`bench.run.pipeline`) drives it;
nothing is written here. The ladle has no level sensors in the paper, so the plant's mean surface
tilt (least-squares plane) is compared with the planner's pendulum directly, and no sensor node is
on its bus.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from bench.plant.record_clock import on_plan_clock
from bench.rigs.upu.ladle_liquid import LadleLiquid
from bench.rigs.upu.ladle_slosh import ladle_slosh
from bench.rigs.upu.plan import UpuPlan, plan_upu
from bench.rigs.upu.run import UpuRun
from bench.run.loop import CycleLog
from drivers.base import Feedback
from robots.upu.robot import UpuRobot
from scenarios import Scenario

SHIPPED_SCENARIO = "pouring"  # the scenario a log of this robot is reviewed against by default


class UpuPlant:
    """The 4-UPU world at the plan's start, settled, with the ladle's liquid riding on it; no
    level sensors."""

    levels = None

    def __init__(self, sc: Scenario, robot: UpuRobot, plan: UpuPlan, rows: int) -> None:
        self.scenario, self.plan = sc, plan
        self.world = robot.open_world(plan.q[0], sc.bench.physics_dt, sc.bench.physics)
        self.liquid = LadleLiquid(sc, self.world)
        self.world.observers.append(self.liquid)
        self.names = tuple(self.world.joint_values())
        self.pose, self.off = np.empty((rows, 4)), np.empty(rows)
        self.loop = np.empty((rows, 2))
        self.efforts = np.empty((rows, len(robot.axes)))
        self.frames, self.joints = np.empty((rows, 4, 4)), np.empty((rows, len(self.names)))

    def sample(self, k: int, _fb: Feedback) -> None:
        world = self.world
        self.pose[k], self.off[k] = world.platform_pose()
        self.loop[k] = world.loop_closure_error()
        self.frames[k] = world.carried_frame()
        self.efforts[k] = world.axis_efforts()
        values = world.joint_values()
        self.joints[k] = [values[j] for j in self.names]

    def finish(
        self,
        log: CycleLog,
        urdf_text: str,
        peaks: dict[str, np.ndarray],
        levels_over_bus: bool,
        levels: np.ndarray | None,
    ) -> UpuRun:
        """On the plan's clock: a CAN bring-up's SYNC cycles before the first setpoint are taken
        out."""
        sc, plan = self.scenario, self.plan
        m = len(log.t)
        offset = float(log.t[0] - plan.control_t[1]) if m else 0.0
        log = dataclasses.replace(log, t=log.t - offset)
        rec = on_plan_clock(self.liquid.record(), offset)
        return UpuRun(
            scenario=sc,
            plan=plan,
            log=log,
            pose_actual=self.pose[:m],
            off_axis=self.off[:m],
            loop_closure=self.loop[:m],
            ladle_frames=self.frames[:m],
            axis_effort=self.efforts[:m],
            joint_values=self.joints[:m],
            joint_names=self.names,
            setpoint_peaks=peaks,
            liquid=rec,
            slosh=ladle_slosh(sc, plan.trajectory, rec),
        )

    def write_truth(self, run_dir: Path, recording_id: str | None) -> Path | None:
        """The plant's own view (the ladle's surface tilt against the world horizontal) on the
        plant's clock."""
        from bench.plant.truth_summary import write_truth_summary
        from bench.record.recorder import plant_recorder

        try:
            rec = self.liquid.record()
        except RuntimeError:
            return None
        out, path = plant_recorder(run_dir, recording_id)
        out.log_scalars(
            "plots/slosh/plant_true",
            rec.t,
            np.arctan(rec.plane_slope) - rec.tilt,
            name="plant: mean surface tilt to the horizontal (truth) [rad]",
        )
        out.log_scalars(
            "plots/tilt/ladle_actual", rec.t, rec.tilt, name="ladle tilt (simulated) [rad]"
        )
        out.close()
        write_truth_summary(path, rec, rec.tilt)
        return path

    def close(self) -> None:
        self.world.close()


class UpuRig:
    has_level_sensors = False
    slosh_limits_section = "ladle"  # where a scenario states phi_max / phi_res for this rig
    sensor_spacing = None

    def __init__(self, sc: Scenario) -> None:
        self.scenario = sc
        self.robot = UpuRobot()

    def plan(self) -> UpuPlan:
        return plan_upu(self.scenario, self.robot)

    timed_as_curve = True  # the GA-IPSO path is timed as a whole

    def curve_case(self):
        """(CurveCase, geometry) of the pouring task: the ladle's tilt centre along the planned
        path."""
        from bench.planning.scenario_path import planned_path, tilted_geometry
        from bench.rigs.upu.ladle_slosh import ladle_mode_params
        from planner.curves.geometry import AxisMap
        from planner.min_time.segment import Limits
        from planner.studies.path_timing import CurveCase

        sc, lm = self.scenario, self.scenario.ladle
        geom = tilted_geometry(planned_path(sc), lm.tilt_degree)
        lim = Limits(lm.a_max, lm.j_max, lm.phi_max, lm.phi_res)
        return CurveCase(
            sc.name,
            ladle_mode_params(lm.inner_radius_equivalent, lm.fill_depth),
            geom,
            lim,
            AxisMap.of_robot(self.robot, geom),
            lm.peak_path_acceleration,
            "[ladle] peak_path_acceleration, a bench choice",
        ), geom

    def spill_model(self):
        """(vessel, liquid plant, plant origin in the carried frame): what the spill margin of a
        motion needs."""
        from bench.plant.liquid import MultiModeSlosh
        from bench.rigs.upu.ladle_liquid import ladle_vessel
        from robots.upu.ladle import LADLE

        sc, lm = self.scenario, self.scenario.ladle
        plant = MultiModeSlosh(
            lm.inner_radius_equivalent,
            lm.fill_depth,
            lm.n_modes,
            nu=lm.kinematic_viscosity,
            density=lm.density,
            damping=sc.liquid.damping,
        )
        return (
            ladle_vessel(LADLE, lm.inner_radius_equivalent, lm.fill_depth),
            plant,
            LADLE.cavity_bottom,
        )

    def open_plant(self, plan: UpuPlan, rows: int) -> UpuPlant:
        return UpuPlant(self.scenario, self.robot, plan, rows)


def rig(sc: Scenario) -> UpuRig:
    return UpuRig(sc)


def outputs():
    """The rig's `RunOutputs` (imported on use: the recording and the plots need rerun and
    matplotlib)."""
    from bench.rigs.upu.outputs import OUTPUTS

    return OUTPUTS
