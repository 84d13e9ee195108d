"""One arm scenario end to end: plan -> IK -> limit check -> SimDriver -> PyBullet -> per-cycle records.

Nothing is written here; `bench/run_outputs.py` writes the run folder once the run has succeeded, so a
failed validation or plan leaves no partial folder.
"""

from __future__ import annotations

import dataclasses
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from bench.arm_plan import ArmPlan, plan_arm
from bench.arm_world import ArmWorld, arm_axes
from bench.container_motion import CycleMotion
from bench.drive_setup import open_drives
from bench.level_sensors import LevelSensorSpec
from bench.liquid_rig import LiquidRecord, LiquidRig
from bench.loop import CycleLog, log_rows, run_setpoints
from bench.signals import hold_signals
from bench.slosh_estimates import SloshEstimates, estimate
from drivers.trajectory_check import check_setpoint_stream
from robots.arm_urdf import write_arm_urdf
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
    bus_log: Path | None = None
    master_levels: np.ndarray | None = None   # (M, 2) m: the levels as the CAN master decoded them, per cycle

    @property
    def bus_formula38(self) -> np.ndarray | None:
        """Formula 38 (as printed) from what crossed the bus: the master's own slosh estimate."""
        if self.master_levels is None:
            return None
        from bench.formula38 import phi_formula38

        return phi_formula38(self.master_levels[:, 0], self.master_levels[:, 1], self.plan.container.sensor_spacing)

    @property
    def container_error(self) -> np.ndarray:
        """(M,) m: distance of the actual container frame from the plan."""
        return np.linalg.norm(self.container_actual[:, :3, 3] - self.container_planned, axis=1)


def run_arm_scenario(sc: Scenario, *, realtime: bool = False, held_signals: list[int] | None = None,
                     driver: str = "sim", channel: str = "virtual", hardware: bool = False,
                     log_dir: Path | None = None) -> ArmRun:
    """The whole run. Inside `bench.signals.interrupt_on_signals`, SIGINT/SIGTERM during the loop quick-stop the
    drives and the run ends early with what was recorded; after the loop, signals are held in `held_signals`
    so the records are finished."""
    plan = plan_arm(sc)
    axes = arm_axes()
    # Setpoint k is the pose at the END of cycle k: the drive interpolates toward it during the cycle.
    stream_q = plan.q[1:]
    peaks = check_setpoint_stream(plan.control_t, plan.q, axes)
    with tempfile.TemporaryDirectory(prefix="pourbench-") as tmp:
        urdf = write_arm_urdf(Path(tmp) / f"{sc.name}.urdf", plan.container)
        urdf_text = Path(urdf).read_text()
        world = ArmWorld(Path(urdf), plan.q[0], sc.bench.physics_dt)
    try:
        rig = liquid_rig(sc, world, plan)
        world.observers.append(rig)
        setup = open_drives(driver, world, axes, sc.bench.control_period, channel=channel, hardware=hardware,
                            log_dir=log_dir, still_depth=plan.container.fill_depth, realtime=realtime)
        if setup.held is not None:
            setup.held.source = rig
        rows = log_rows(setup.driver, len(stream_q))
        poses = np.tile(np.eye(4), (rows, 1, 1))
        levels = np.empty((rows, 2)) if setup.kind == "can" else None

        def record(k: int, _fb) -> None:
            rig.motion.pose_into(poses[k])     # the container frame as the rig read it at the end of this cycle
            if levels is not None:
                levels[k] = setup.master_levels()

        try:
            log = run_setpoints(setup.driver, stream_q, realtime=realtime, on_cycle=record, label=sc.name)
        finally:
            setup.driver.close()
    finally:
        world.close()
    with hold_signals(held_signals if held_signals is not None else []):
        run = _finish(sc, plan, log, poses, urdf_text, peaks, rig)
    if setup.kind == "can":
        run = dataclasses.replace(run, driver="can", bus_log=setup.bus_log, master_levels=levels[: len(log.t)])
    return run


def _finish(sc: Scenario, plan: ArmPlan, log: CycleLog, poses: np.ndarray, urdf_text: str,
            peaks: dict[str, np.ndarray], rig: LiquidRig) -> ArmRun:
    """Put every record on the plan's clock. A CAN bring-up spends a few SYNC cycles (state machine steps) on the
    plant's clock before the first setpoint; that offset is taken out so plan and measurement line up."""
    poses = poses[: len(log.t)]
    offset = float(log.t[0] - plan.control_t[1]) if len(log.t) else 0.0
    log = dataclasses.replace(log, t=log.t - offset)
    planned = np.column_stack([np.interp(log.t, plan.trajectory.t, plan.trajectory.position[:, k]) for k in range(3)])
    rec = rig.record()
    rec = dataclasses.replace(rec, t=rec.t - offset, surface_t=rec.surface_t - offset)
    keep = rec.t >= 0.0
    rec = dataclasses.replace(rec, **{f: getattr(rec, f)[keep] for f in
                                      ("t", "levels", "true_levels", "slope", "plane_slope", "accel_world", "g_eff")})
    return ArmRun(scenario=sc, plan=plan, log=log, container_actual=poses, container_planned=planned,
                  urdf_text=urdf_text, setpoint_peaks=peaks, liquid=rec, slosh=estimate(sc, plan.trajectory, rec))


def liquid_rig(sc: Scenario, world: ArmWorld, plan: ArmPlan) -> LiquidRig:
    """The liquid plant and level sensors of the scenario, reading the container link of the world."""
    # One read per control cycle (window 1): the liquid rig steps the plant once per cycle with its mean acceleration.
    motion = CycleMotion(world.client, world.arm.body, world.arm.link_index("container"))
    s = sc.sensors
    spec = LevelSensorSpec(sample_rate=sc.bench.sensor_rate, noise_std=s.noise_std, resolution=s.resolution,
                           latency_samples=s.latency_samples, transduction=s.transduction,
                           calibration_density=sc.liquid.density)
    return LiquidRig(motion, plan.container, spec, sc.liquid.n_modes, sc.liquid.kinematic_viscosity,
                     sc.liquid.density, s.seed, sensor_every=sc.bench.steps_per_sensor, physics_dt=world.physics_dt,
                     damping=sc.liquid.damping)
