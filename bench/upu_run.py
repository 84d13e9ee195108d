"""The pouring scenario end to end: GA-IPSO path -> timing -> IK per cycle -> limit check -> SimDriver ->
closed-loop PyBullet 4-UPU -> per-cycle records, with a liquid plant in the ladle fed by its actual motion.

Mirrors `bench/arm_run.py`; nothing is written here (`bench/upu_outputs.py` writes the run folder once the run
has succeeded). The ladle has no level sensors in the paper, so the plant's mean surface tilt (least-squares
plane) is compared with the planner's pendulum directly.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from bench.container_motion import ContainerMotion
from bench.liquid.base import container_inputs
from bench.liquid.multimode import MultiModeSlosh
from bench.liquid_rig import SURFACE_RATE, plane_fit_nodes, surface_grid
from bench.loop import CycleLog, log_rows, run_setpoints
from bench.plan_path import case_and_params
from bench.signals import hold_signals
from bench.upu_world import UpuWorld, upu_axes
from drivers.base import SetpointError
from drivers.sim import SimDriver
from drivers.trajectory_check import check_setpoint_stream
from planner.path.curve import Path
from planner.path.layout import PathCase
from planner.path.plan import plan
from planner.path_timing import PathCurve, time_path
from planner.slosh.excitation import Excitation
from planner.slosh.linear import simulate_linear
from planner.slosh.params import SloshParams, cylinder_omega, paper_params
from planner.trajectory import Trajectory
from robots.errors import KinematicsError, SingularPoseError
from robots.upu.kinematics import forward_kinematics, inverse_kinematics
from robots.upu.ladle import LADLE
from robots.upu.singularity import DEFAULT_BAND, singularity_margin
from scenarios import Scenario

GRAVITY = 9.81        # m/s^2: robots/upu/pybullet_model.py's world
G_RTOL = 1e-3         # re-discretise the plant when g_eff moves by 0.1 % (as bench/liquid_rig.py)
LADLE_LINK = "ladle"  # URDF link at the tilt centre o_r = o, z up the ladle axis (fixed to the platform)
SETTLE = 2.0          # s the mechanism rests under gravity before the clock starts (bench/upu_world.py)


@dataclass(frozen=True)
class UpuPlan:
    case: PathCase
    path: Path                # the planner's output (xz, tilt against s)
    path_cpu_s: float         # s of CPU time for the swarm
    path_iterations: int
    path_smoothing_m: float   # largest distance of the timed curve from a path sample
    trajectory: Trajectory    # platform origin (tilt centre), physics grid
    control_t: np.ndarray     # (M,) s
    pose: np.ndarray          # (M, 4) [ox, oy, oz, gamma] at the control cycles
    q: np.ndarray             # (M, 4) actuator setpoints (IK of pose)


def plan_upu(sc: Scenario) -> UpuPlan:
    """Plan the path (the scenario's [path_plan]), time it ([ladle]) and take the IK at every control cycle."""
    case, params, method, seed, predicate = case_and_params(sc.path_plan)
    res = plan(case, params, method, seed, predicate=predicate)
    lm = sc.ladle
    traj = time_path(res.path, peak_acceleration=lm.peak_path_acceleration, dt=sc.bench.physics_dt,
                     duration=sc.meta.duration, start_delay=lm.start_delay, method=lm.timing,
                     tilt_degree=lm.tilt_degree)
    idx = np.arange(0, len(traj.t), sc.bench.steps_per_control)
    pose = np.column_stack([traj.position[idx], traj.tilt[idx]])
    return UpuPlan(case=case, path=res.path, path_cpu_s=res.cpu_time, path_iterations=res.swarm.iterations,
                   path_smoothing_m=PathCurve.from_path(res.path, lm.tilt_degree).max_deviation, trajectory=traj,
                   control_t=traj.t[idx], pose=pose, q=inverse_kinematics(pose))


class OffsetLinkMotion(ContainerMotion):
    """ContainerMotion of a point fixed on a link at `offset` (link frame): the equivalent cylinder's bottom
    centre, the origin the liquid plant's inputs refer to (bench/liquid/base.py)."""

    def __init__(self, client: int, body: int, link: int, dt: float, offset: np.ndarray, window: int = 1) -> None:
        self.offset = np.asarray(offset, dtype=float)
        super().__init__(client, body, link, dt, window)

    def _read(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        frame, rot, v, w = super()._read()
        r = rot @ self.offset
        return frame + r, rot, v + np.cross(w, r), w


@dataclass(frozen=True)
class LadleLiquidRecord:
    t: np.ndarray               # (K,) s, at the sensor rate
    plane_slope: np.ndarray     # (K,) x slope of the least-squares plane of the surface, ladle axes
    centre_slope: np.ndarray    # (K,) slope at the centre
    tilt: np.ndarray            # (K,) rad: the ladle's actual tilt about +y (PyBullet)
    accel_world: np.ndarray     # (K, 3) m/s^2 of the cylinder's bottom centre
    g_eff: np.ndarray           # (K,) m/s^2 along the ladle axis
    surface_t: np.ndarray       # (S,) s
    surface_points: np.ndarray  # (P, 2) m, ladle frame
    surface_height: np.ndarray  # (S, P) m above the still level
    bottom_offset: np.ndarray   # (3,) m: cylinder bottom centre in the ladle frame


class LadleLiquid:
    """The equivalent cylinder's `MultiModeSlosh`, started at rest in equilibrium at the ladle's start tilt;
    a world observer (call once per physics step), `record()` afterwards."""

    def __init__(self, sc: Scenario, world: UpuWorld) -> None:
        lm, clock = sc.ladle, sc.bench
        self.every = math.gcd(clock.steps_per_control, clock.steps_per_sensor)
        self._record_every = clock.steps_per_sensor
        self._physics_dt = clock.physics_dt
        self.offset = LADLE.cavity_bottom
        self.motion = OffsetLinkMotion(world.client, world.sim.body, world.link_index(LADLE_LINK),
                                       clock.physics_dt * self.every, self.offset,
                                       window=clock.steps_per_control // self.every)
        rot = self.motion.state.rotation
        f0 = rot.T @ np.array([0.0, 0.0, GRAVITY])
        self.plant = MultiModeSlosh(lm.inner_radius_equivalent, lm.fill_depth, lm.n_modes, nu=lm.kinematic_viscosity,
                                    density=lm.density, g_ref=float(f0[2]), g_rtol=G_RTOL)
        eq = -np.outer(f0[:2], self.plant.modes.c) / f0[2]   # static tilted plane: A = -c f / g_eff per family
        self.plant.set_modal_state(eq, np.zeros_like(eq))
        self._grid = surface_grid(lm.inner_radius_equivalent)
        self._fit_pts, self._fit_w = plane_fit_nodes(lm.inner_radius_equivalent)
        self._surface_every = max(1, round(1.0 / (SURFACE_RATE * clock.physics_dt)))
        self._steps = 0
        self._rows: list[tuple] = []
        self._surf_t: list[float] = []
        self._surf: list[np.ndarray] = []

    def __call__(self, world: UpuWorld) -> None:
        self._steps += 1
        if self._steps % self.every:
            return
        kin = self.motion.update()
        f, w, a = container_inputs(kin.acceleration, kin.rotation, kin.omega, kin.alpha, g=GRAVITY)
        self.plant.step(self.every * self._physics_dt, f, w, a)
        t = self._steps * self._physics_dt
        if self._steps % self._record_every == 0:
            plane = float(self._fit_w @ self.plant.elevation(self._fit_pts))
            tilt = float(np.arctan2(kin.rotation[0, 2], kin.rotation[0, 0]))
            self._rows.append((t, plane, self.plant.surface_slope()[0], tilt, kin.acceleration.copy(), f[2]))
        if self._steps % self._surface_every == 0:
            self._surf_t.append(t)
            self._surf.append(self.plant.elevation(self._grid))

    def record(self) -> LadleLiquidRecord:
        if not self._rows:
            raise RuntimeError("the ladle's liquid recorded nothing: was it stepped?")
        t, pl, cs, tilt, acc, g = (np.array(c) for c in zip(*self._rows, strict=True))
        return LadleLiquidRecord(t=t, plane_slope=pl, centre_slope=cs, tilt=tilt, accel_world=acc, g_eff=g,
                                 surface_t=np.array(self._surf_t), surface_points=self._grid,
                                 surface_height=np.array(self._surf), bottom_offset=self.offset.copy())


def ladle_mode_params(radius: float, depth: float) -> SloshParams:
    """The paper's pendulum with its frequency replaced by the ladle-sized cylinder's first mode (the l_f check)."""
    p = paper_params()
    return SloshParams(omega_n=cylinder_omega(radius, depth, p.g), zeta=p.zeta, pivot_distance=p.pivot_distance,
                       pivot_angle=p.pivot_angle, g=p.g)


@dataclass(frozen=True)
class LadleSlosh:
    """Slosh angles to the world horizontal (rad): phi = surface angle to the ladle wall minus the ladle's tilt,
    so 0 at rest at any tilt. The pendulum's phi is its absolute angle (eq. 19, consistent signs)."""

    t: np.ndarray
    model: np.ndarray        # paper's pendulum, l_f = 0.04 m, on the PLANNED motion
    ladle_mode: np.ndarray   # the same pendulum at the ladle-sized cylinder's first mode
    true: np.ndarray         # plant: mean surface tilt (least-squares plane) minus the actual ladle tilt
    centre: np.ndarray       # plant: slope at the centre minus the tilt

    def series(self) -> dict[str, np.ndarray]:
        return {"model": self.model, "ladle_mode": self.ladle_mode, "true": self.true, "centre": self.centre}

    def peaks(self, arrival: float) -> dict[str, dict[str, float]]:
        moving = self.t <= arrival
        return {n: {"peak": float(np.max(np.abs(v[moving]))) if moving.any() else 0.0,
                    "residual": float(np.max(np.abs(v[~moving]))) if (~moving).any() else 0.0}
                for n, v in self.series().items()}


def ladle_slosh(sc: Scenario, traj: Trajectory, rec: LadleLiquidRecord) -> LadleSlosh:
    exc = Excitation.from_trajectory(traj)
    paper = simulate_linear(paper_params(), exc, variant="consistent")
    own = ladle_mode_params(sc.ladle.inner_radius_equivalent, sc.ladle.fill_depth)
    mode = simulate_linear(own, exc, variant="consistent")
    return LadleSlosh(t=rec.t, model=np.interp(rec.t, paper.t, paper.phi),
                      ladle_mode=np.interp(rec.t, mode.t, mode.phi), true=np.arctan(rec.plane_slope) - rec.tilt,
                      centre=np.arctan(rec.centre_slope) - rec.tilt)


@dataclass(frozen=True)
class UpuRun:
    scenario: Scenario
    plan: UpuPlan
    log: CycleLog
    pose_actual: np.ndarray    # (M, 4) platform [ox, oy, oz, gamma] from PyBullet at the end of each cycle
    off_axis: np.ndarray       # (M,) rad: platform rotation about any axis but y
    loop_closure: np.ndarray   # (M, 2) worst loop mismatch: position m, rotation rad
    ladle_frames: np.ndarray   # (M, 4, 4) the ladle link's world transform
    joint_values: np.ndarray   # (M, J) every tree joint, for the recording
    joint_names: tuple[str, ...]
    setpoint_peaks: dict[str, np.ndarray]
    liquid: LadleLiquidRecord
    slosh: LadleSlosh

    @property
    def pose_demand(self) -> np.ndarray:
        """(M, 4): the pose whose IK each cycle's setpoint is (the planned pose at the cycle's end)."""
        return self.plan.pose[1:len(self.log.t) + 1]

    @property
    def position_error(self) -> np.ndarray:
        return np.linalg.norm(self.pose_actual[:, :3] - self.pose_demand[:, :3], axis=1)

    @property
    def tilt_error(self) -> np.ndarray:
        return np.abs(self.pose_actual[:, 3] - self.pose_demand[:, 3])


class SingularSetpointError(SetpointError):
    """A cycle's actuator setpoint whose pose lies inside the 4-UPU singular band (or has no pose at all)."""


def check_singular_band(t: np.ndarray, pose: np.ndarray, band: float = DEFAULT_BAND) -> None:
    """The whole planned path against the singular band, before the first frame: SingularPoseError naming the
    first pose inside it (time, pose, margin)."""
    margin = singularity_margin(pose[:, 0], pose[:, 2], pose[:, 3])
    bad = np.flatnonzero(margin < band)
    if bad.size:
        k = int(bad[0])
        raise SingularPoseError(f"planned pose at t = {t[k]:.4f} s (ox {pose[k, 0]:.4f} m, oz {pose[k, 2]:.4f} m, "
                                f"gamma {math.degrees(pose[k, 3]):.3f} deg) has singularity margin {margin[k]:.4f} "
                                f"< band {band}: {bad.size} poses inside the 4-UPU singular band; nothing was sent")


class BandCheckedDriver(SimDriver):
    """SimDriver that checks every cycle's setpoint again: the pose (forward kinematics from the last one) must
    lie outside the singular band; otherwise SingularSetpointError and nothing is sent."""

    def __init__(self, plant, axes, cycle_time: float, start_pose: np.ndarray, band: float = DEFAULT_BAND) -> None:
        super().__init__(plant, axes, cycle_time)
        self.band = band
        self._pose = np.asarray(start_pose, dtype=float)

    def check_setpoints(self, setpoints: np.ndarray) -> np.ndarray:
        q = super().check_setpoints(setpoints)
        try:
            pose = forward_kinematics(q, guess=self._pose)
        except KinematicsError as exc:
            raise SingularSetpointError(f"setpoint {np.round(q, 6).tolist()}: no pose ({exc})") from None
        margin = float(singularity_margin(pose[0], pose[2], pose[3]))
        if margin < self.band:
            raise SingularSetpointError(f"setpoint {np.round(q, 6).tolist()} is pose (ox {pose[0]:.4f} m, oz "
                                        f"{pose[2]:.4f} m, gamma {math.degrees(pose[3]):.3f} deg) with singularity "
                                        f"margin {margin:.4f} < band {self.band}: refused, nothing sent")
        self._pose = pose
        return q


def run_upu_scenario(sc: Scenario, *, realtime: bool = False, held_signals: list[int] | None = None) -> UpuRun:
    """The whole run. As `run_arm_scenario`: SIGINT/SIGTERM in the loop (inside `interrupt_on_signals`) quick-stop
    the drives and the run ends early with what was recorded; afterwards signals are held in `held_signals`."""
    if sc.path_plan is None or sc.ladle is None:
        raise ValueError(f"{sc.file}: scenario.robot = 'upu' needs [path_plan] and [ladle]")
    p = plan_upu(sc)
    axes = upu_axes()
    check_singular_band(p.control_t, p.pose)
    peaks = check_setpoint_stream(p.control_t, p.q, axes)
    world = UpuWorld(p.pose[0], sc.bench.physics_dt, settle=SETTLE)
    try:
        liquid = LadleLiquid(sc, world)
        world.observers.append(liquid)
        driver = BandCheckedDriver(world, axes, sc.bench.control_period, p.pose[0])
        n = log_rows(driver, len(p.q) - 1)
        names = tuple(world.sim.joints)
        pose, off, loop = np.empty((n, 4)), np.empty(n), np.empty((n, 2))
        frames, joints = np.empty((n, 4, 4)), np.empty((n, len(names)))

        def record(k: int, _fb) -> None:
            pose[k], off[k] = world.sim.platform_pose()
            loop[k] = world.sim.loop_closure_error()
            o, rot = world.sim.link_frame(LADLE_LINK)
            frames[k] = np.eye(4)
            frames[k, :3, :3], frames[k, :3, 3] = rot, o
            values = world.sim.joint_values()
            joints[k] = [values[j] for j in names]

        log = run_setpoints(driver, p.q[1:], realtime=realtime, on_cycle=record, label=sc.name)
    finally:
        world.close()
    with hold_signals(held_signals if held_signals is not None else []):
        m = len(log.t)
        rec = liquid.record()
        return UpuRun(scenario=sc, plan=p, log=log, pose_actual=pose[:m], off_axis=off[:m], loop_closure=loop[:m],
                      ladle_frames=frames[:m], joint_values=joints[:m], joint_names=names, setpoint_peaks=peaks,
                      liquid=rec, slosh=ladle_slosh(sc, p.trajectory, rec))
