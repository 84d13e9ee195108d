"""The arm's rig: the UR5e carrying the water tank, its liquid plant and level sensors on the PyBullet world,
and the run's record (`ArmRun`). The shared pipeline (`bench.run.pipeline`) drives it; nothing is written here.
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from bench.estimates.slosh_estimates import SloshEstimates, estimate
from bench.planning.arm_plan import ArmPlan, arm_robot, plan_arm
from bench.plant.container_motion import CycleMotion
from bench.plant.level_sensors import LevelSensorSpec
from bench.plant.liquid_rig import LiquidRecord, LiquidRig
from bench.run.loop import CycleLog
from drivers.base import Feedback
from robots.arm.robot import ArmRobot
from robots.arm.world import ArmWorld
from scenarios import Scenario


@dataclass(frozen=True)
class ArmRun:
    scenario: Scenario
    plan: ArmPlan
    log: CycleLog
    container_actual: np.ndarray   # (M, 4, 4): container frame from PyBullet at the end of each cycle
    container_planned: np.ndarray  # (M, 3): planned container position at the same times
    urdf_text: str
    setpoint_peaks: dict[str, np.ndarray]
    liquid: LiquidRecord
    slosh: SloshEstimates
    driver: str = "sim"
    master_levels: np.ndarray | None = None   # (M, 2) m: the levels as the driver delivered them, per cycle

    @property
    def carried_frames(self) -> np.ndarray:
        """(M, 4, 4) the carried frame (the container) from PyBullet per cycle, as every robot's record has it."""
        return self.container_actual

    @property
    def bus_formula38(self) -> np.ndarray | None:
        """Formula 38 (as printed) from what crossed the bus: the CAN master's own slosh estimate."""
        if self.master_levels is None or self.driver != "can":
            return None
        from bench.estimates.formula38 import phi_formula38

        return phi_formula38(self.master_levels[:, 0], self.master_levels[:, 1], self.plan.container.sensor_spacing)

    @property
    def container_error(self) -> np.ndarray:
        """(M,) m: distance of the actual container frame from the plan."""
        return np.linalg.norm(self.container_actual[:, :3, 3] - self.container_planned, axis=1)


def liquid_rig(sc: Scenario, world: ArmWorld, plan: ArmPlan) -> LiquidRig:
    """The liquid plant and level sensors of the scenario, reading the container link of the world."""
    # One read per control cycle (window 1): the liquid rig steps the plant once per cycle with its mean acceleration.
    motion = CycleMotion(world.link_reader("container"))
    s = sc.sensors
    spec = LevelSensorSpec(sample_rate=sc.bench.sensor_rate, noise_std=s.noise_std, resolution=s.resolution,
                           latency_samples=s.latency_samples, transduction=s.transduction,
                           calibration_density=sc.liquid.density)
    return LiquidRig(motion, plan.container, spec, sc.liquid.n_modes, sc.liquid.kinematic_viscosity,
                     sc.liquid.density, s.seed, sensor_every=sc.bench.steps_per_sensor, physics_dt=world.physics_dt,
                     damping=sc.liquid.damping)


class ArmPlant:
    """The arm's world at the plan's start with the liquid rig riding on it; the rig is the level source."""

    def __init__(self, sc: Scenario, robot: ArmRobot, plan: ArmPlan, rows: int) -> None:
        self.scenario, self.plan = sc, plan
        self.world = robot.open_world(plan.q[0], sc.bench.physics_dt)
        self.rig = liquid_rig(sc, self.world, plan)
        self.world.observers.append(self.rig)
        self.levels = self.rig
        self.poses = np.tile(np.eye(4), (rows, 1, 1))

    def sample(self, k: int, _fb: Feedback) -> None:
        self.rig.motion.pose_into(self.poses[k])   # the container frame as the rig read it at the end of cycle k

    def finish(self, log: CycleLog, urdf_text: str, peaks: dict[str, np.ndarray], driver: str,
               levels: np.ndarray | None) -> ArmRun:
        """Every record on the plan's clock. A CAN bring-up spends a few SYNC cycles (state machine steps) on the
        plant's clock before the first setpoint; that offset is taken out so plan and measurement line up."""
        sc, plan = self.scenario, self.plan
        poses = self.poses[: len(log.t)]
        offset = float(log.t[0] - plan.control_t[1]) if len(log.t) else 0.0
        log = dataclasses.replace(log, t=log.t - offset)
        planned = np.column_stack([np.interp(log.t, plan.trajectory.t, plan.trajectory.position[:, k])
                                   for k in range(3)])
        rec = self.rig.record()
        rec = dataclasses.replace(rec, t=rec.t - offset, surface_t=rec.surface_t - offset)
        keep = rec.t >= 0.0
        rec = dataclasses.replace(rec, **{f: getattr(rec, f)[keep] for f in
                                          ("t", "levels", "true_levels", "slope", "plane_slope", "accel_world",
                                           "g_eff", "spill_margin", "spill_azimuth")})
        return ArmRun(scenario=sc, plan=plan, log=log, container_actual=poses, container_planned=planned,
                      urdf_text=urdf_text, setpoint_peaks=peaks, liquid=rec, slosh=estimate(sc, plan.trajectory, rec),
                      driver=driver, master_levels=levels)

    def write_truth(self, run_dir: Path, recording_id: str | None) -> Path | None:
        """The plant's own view (true surface tilt, sensor levels) on the plant's clock; None if nothing ran."""
        from bench.record.recorder import RerunRecorder

        try:
            rec = self.rig.record()
        except RuntimeError:
            return None
        run_dir.mkdir(parents=True, exist_ok=True)
        path = run_dir / f"{time.strftime('%Y%m%dT%H%M%SZ', time.gmtime())}-plant.rrd"
        out = RerunRecorder(path, "pourbench", recording_id=recording_id)
        out.log_scalars("plots/slosh/plant_true", rec.t, np.arctan(rec.plane_slope),
                        name="plant: mean surface tilt (truth) [rad]")
        for k in range(2):
            out.log_scalars(f"plots/levels/plant_dp{k + 1}", rec.t, rec.levels[:, k] * 1e3,
                            name=f"dp{k + 1} at the sensor [mm]")
        out.close()
        return path

    def close(self) -> None:
        self.world.close()


class ArmRig:
    has_level_sensors = True

    def __init__(self, sc: Scenario) -> None:
        self.scenario = sc
        self.robot = arm_robot(sc)

    def plan(self) -> ArmPlan:
        return plan_arm(self.scenario, self.robot)

    def spill_model(self):
        """(vessel, liquid plant, plant origin in the carried frame): what the spill margin of a motion needs."""
        from bench.plant.liquid import MultiModeSlosh
        from bench.plant.spill_margin import Vessel

        sc, c = self.scenario, self.robot.container
        plant = MultiModeSlosh(c.inner_radius, c.fill_depth, sc.liquid.n_modes, nu=sc.liquid.kinematic_viscosity,
                               density=sc.liquid.density, damping=sc.liquid.damping)
        return Vessel.of_container(c), plant, None

    def check_spill(self, plan: ArmPlan):
        """The plant's model on the planned motion: `SpillRefused` (time, margin, limit) if the plan would spill."""
        from bench.plant.spill_margin import check_plan

        vessel, plant, offset = self.spill_model()
        return check_plan(plan.trajectory, vessel, plant, limit=0.0, offset=offset, every=10)

    def open_plant(self, plan: ArmPlan, rows: int) -> ArmPlant:
        return ArmPlant(self.scenario, self.robot, plan, rows)


def rig(sc: Scenario) -> ArmRig:
    return ArmRig(sc)


def outputs():
    """The rig's `RunOutputs` (imported on use: the recording and the plots need rerun and matplotlib)."""
    from bench.record.arm_outputs import OUTPUTS

    return OUTPUTS
