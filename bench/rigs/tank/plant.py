"""The plant of a run carrying the water tank: the robot's world at the plan's start with the
liquid plant and the level sensors riding on it (`bench.plant.liquid_rig`), sampled once per
cycle into the record."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from bench.estimates.slosh_estimates import estimate
from bench.plant.container_motion import CycleMotion
from bench.plant.level_sensors import LevelSensorSpec
from bench.plant.liquid_rig import LiquidRig
from bench.plant.record_clock import on_plan_clock
from bench.rigs.tank.plan import TankPlan
from bench.rigs.tank.run import TankRun
from bench.run.loop import CycleLog
from drivers.base import Feedback
from robots.seam import Robot, RobotWorld
from scenarios import Scenario

CONTAINER_LINK = (
    "container"  # the tank's URDF link (robots/tank/urdf.py), whichever robot carries it
)


def liquid_rig(sc: Scenario, world: RobotWorld, plan: TankPlan) -> LiquidRig:
    """The liquid plant and level sensors of the scenario, reading the container link of the
    world."""
    # One read per control cycle (window 1): the liquid rig steps the plant once per cycle with its
    # mean acceleration.
    motion = CycleMotion(world.link_reader(CONTAINER_LINK))
    s = sc.sensors
    spec = LevelSensorSpec(
        sample_rate=sc.bench.sensor_rate,
        noise_std=s.noise_std,
        resolution=s.resolution,
        latency_samples=s.latency_samples,
        transduction=s.transduction,
        calibration_density=sc.liquid.density,
    )
    return LiquidRig(
        motion,
        plan.container,
        spec,
        sc.liquid.n_modes,
        sc.liquid.kinematic_viscosity,
        sc.liquid.density,
        s.seed,
        sensor_every=sc.bench.steps_per_sensor,
        physics_dt=world.physics_dt,
        damping=sc.liquid.damping,
    )


class TankPlant:
    """The robot's world at the plan's start with the liquid rig riding on it; the rig is the
    level source."""

    def __init__(self, sc: Scenario, robot: Robot, plan: TankPlan, rows: int) -> None:
        self.scenario, self.plan, self.robot = sc, plan, robot
        self.world = robot.open_world(plan.q[0], sc.bench.physics_dt, sc.bench.physics)
        self.rig = liquid_rig(sc, self.world, plan)
        self.world.observers.append(self.rig)
        self.levels = self.rig
        self.poses = np.tile(np.eye(4), (rows, 1, 1))
        self.efforts = np.zeros((rows, len(robot.axes)))

    def sample(self, k: int, _fb: Feedback) -> None:
        self.rig.motion.pose_into(
            self.poses[k]
        )  # the container frame as the rig read it at the end of cycle k
        self.efforts[k] = self.world.axis_efforts()

    def finish(
        self,
        log: CycleLog,
        urdf_text: str,
        peaks: dict[str, np.ndarray],
        levels_over_bus: bool,
        levels: np.ndarray | None,
    ) -> TankRun:
        """Every record on the plan's clock. A CAN bring-up spends a few SYNC cycles (state
        machine steps) on the plant's clock before the first setpoint; that offset is taken out
        so plan and measurement line up."""
        sc, plan = self.scenario, self.plan
        poses = self.poses[: len(log.t)]
        offset = float(log.t[0] - plan.control_t[1]) if len(log.t) else 0.0
        log = dataclasses.replace(log, t=log.t - offset)
        planned = np.column_stack(
            [np.interp(log.t, plan.trajectory.t, plan.trajectory.position[:, k]) for k in range(3)]
        )
        rec = on_plan_clock(self.rig.record(), offset)
        return TankRun(
            scenario=sc,
            plan=plan,
            log=log,
            container_actual=poses,
            axis_effort=self.efforts[: len(log.t)],
            container_planned=planned,
            urdf_text=urdf_text,
            robot=self.robot,
            setpoint_peaks=peaks,
            liquid=rec,
            slosh=estimate(sc, plan.trajectory, rec),
            levels_over_bus=levels_over_bus,
            master_levels=levels,
        )

    def write_truth(self, run_dir: Path, recording_id: str | None) -> Path | None:
        """The plant's own view (true surface tilt, sensor levels) on the plant's clock; None if
        nothing ran."""
        from bench.plant.truth_summary import write_truth_summary
        from bench.record.recorder import plant_recorder

        try:
            rec = self.rig.record()
        except RuntimeError:
            return None
        out, path = plant_recorder(run_dir, recording_id)
        out.log_scalars(
            "plots/slosh/plant_true",
            rec.t,
            np.arctan(rec.plane_slope),
            name="plant: mean surface tilt (truth) [rad]",
        )
        for k in range(2):
            out.log_scalars(
                f"plots/levels/plant_dp{k + 1}",
                rec.t,
                rec.levels[:, k] * 1e3,
                name=f"dp{k + 1} at the sensor [mm]",
            )
        out.close()
        write_truth_summary(path, rec)
        return path

    def close(self) -> None:
        self.world.close()
