"""The robot contract: what `robots.seam.Robot` promises, one test class subclassed per robot
(python-can's back-to-back model, as tests/drivers/contract.py is for the drivers).

A subclass names its robot's shipped `scenario` (its own rig, `bench.rigs.base.rig_for`, whose
`plan()` gives the planned carried-frame motion and its joint stream), provides
`make_unreachable(...)` and its world's tolerances; every fact below holds for the UR5e arm, the
4-UPU and the linear stage alike. The rig, its plan and one opened world are built once per subclass
(scope="class"): the pouring plan runs a path planner (1.1 s) and the 4-UPU's world settles 2 s of
physics before its clock starts (0.4 s).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np
import pytest

import scenarios
from bench.rigs.base import rig_for
from robots.seam import StreamError


def rotation_about_y(tilt: np.ndarray) -> np.ndarray:
    """(M, 3, 3) rotations by `tilt` about world y (the seam's tilt: 0 upright, positive turns z
    toward +x)."""
    c, s = np.cos(tilt), np.sin(tilt)
    out = np.zeros((len(tilt), 3, 3))
    out[:, 0, 0], out[:, 0, 2], out[:, 1, 1], out[:, 2, 0], out[:, 2, 2] = c, s, 1.0, -s, c
    return out


def time_named(t: float) -> str:
    """How a StreamError names the time of a sample (robots/seam.py)."""
    return f"t = {t:.4f} s"


class RobotContract:
    #: the robot's shipped scenario: its rig plans the motion the facts are checked on
    scenario: str = ""
    #: the physics engine the world is opened in (robots.physics.ENGINES)
    engine: str = "pybullet"
    #: FK of the joint stream against the planned carried frame (m, rad): the IKs are closed form or
    #: Newton to 1e-12; the brief's bound
    fk_position_tolerance: float = 1e-9
    fk_tilt_tolerance: float = 1e-9
    #: tilt amplitude (rad) added to the plan's tilt for the tilting sample set; 0: the robot keeps
    #: the carried frame upright (a tilt is refused, not followed)
    tilt_sweep: float = 0.0
    #: how far the world opened at q0 rests from q0: its axes (SI, per axis) and their speed
    rest_axis_tolerance: float = 0.0
    rest_speed_tolerance: float = 0.0
    #: the carried link's speed (m/s, rad/s) the link reader gives at rest
    rest_link_speed_tolerance: float = 0.0
    #: the world's carried frame against FK of its axes: position per world axis (x, y, z) in m,
    #: rotation entries
    frame_tolerance: tuple[float, float, float] = (1e-7, 1e-7, 1e-7)
    rotation_tolerance: float = 1e-9
    #: the world's URDF joint values at q0 against `urdf_joints(q0)` (rad or m)
    joint_value_tolerance: float = 0.0
    #: the world's worst error over the stream's first `move_cycles` cycles of motion, as a fraction
    #: of each axis's following-error window (1.0: the drive would fault)
    tracking_fraction: float = 1.0
    move_cycles: int = 100

    @classmethod
    def make_rig(cls):
        return rig_for(scenarios.load(cls.scenario))

    def make_unreachable(self, position: np.ndarray, tilt: np.ndarray, k: int) -> str:
        """Make planned sample k one the robot cannot reach (arrays edited in place); return a
        regex of the reason its StreamError gives."""
        raise NotImplementedError

    # --- shared, built once per robot -------------------------------------------------------------
    @pytest.fixture(scope="class")
    @classmethod
    def rig(cls):
        return cls.make_rig()

    @pytest.fixture(scope="class")
    @classmethod
    def plan(cls, rig):
        return rig.plan()

    @pytest.fixture(scope="class")
    @classmethod
    def samples(cls, rig, plan) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The planned carried frame at the control cycles (t, position, tilt): what the rig gave
        `joint_stream`."""
        traj = plan.trajectory
        idx = np.arange(0, len(traj.t), rig.scenario.bench.steps_per_control)
        assert np.array_equal(traj.t[idx], plan.control_t)
        return traj.t[idx], traj.position[idx].copy(), traj.tilt[idx].copy()

    @pytest.fixture(scope="class")
    @classmethod
    def opened(cls, rig, plan):
        """The world at rest at the stream's first setpoint, read once as it opened (the 4-UPU's
        costs 0.44 s)."""
        world = rig.robot.open_world(plan.q[0], 1e-3, cls.engine)
        q, qd = world.joint_state()
        reading = {
            "q": np.array(q),
            "qd": np.array(qd),
            "frame": world.carried_frame(),
            "link": world.link_reader(rig.robot.carried_link)(),
            "values": world.joint_values(),
            "time": world.time,
            "steps": world.steps,
            "physics_dt": world.physics_dt,
        }
        yield world, reading
        world.close()

    def _motion_start(self, q: np.ndarray) -> int:
        """The last cycle at rest before the stream first moves."""
        moving = np.flatnonzero(np.any(q != q[0], axis=1))
        assert moving.size, "the plan never moves"
        return max(int(moving[0]) - 1, 0)

    # --- kinematics -------------------------------------------------------------------------------
    def test_the_plans_stream_is_the_ik_of_its_carried_frame(self, rig, plan, samples) -> None:
        q = rig.robot.joint_stream(*samples)
        assert q.shape == (len(samples[0]), len(rig.robot.axes))
        assert np.array_equal(q, plan.q)

    def test_fk_of_the_stream_is_the_planned_carried_frame(self, rig, plan, samples) -> None:
        t, position, tilt = samples
        T = rig.robot.carried_pose(plan.q)
        assert T.shape == (len(t), 4, 4)
        assert np.max(np.abs(T[:, :3, 3] - position)) <= self.fk_position_tolerance
        got_tilt = np.arctan2(T[:, 0, 2], T[:, 0, 0])
        assert np.max(np.abs(got_tilt - tilt)) <= self.fk_tilt_tolerance
        # the whole rotation is the tilt about world y: no roll, no yaw
        assert np.max(np.abs(T[:, :3, :3] - rotation_about_y(tilt))) <= self.fk_tilt_tolerance
        assert np.array_equal(T[:, 3], np.tile([0.0, 0.0, 0.0, 1.0], (len(t), 1)))

    def test_fk_ik_on_a_tilting_motion(self, rig, samples) -> None:
        """The plans carry the frame at one tilt; this sweeps it (one period of a sine) along the
        same positions, so the tilt's sign and axis are held too."""
        if self.tilt_sweep == 0.0:
            name = rig.robot.name
            pytest.skip(
                f"{name} keeps the carried frame upright: a tilt is refused (its own tests)"
            )
        t, position, tilt = samples
        swept = tilt + self.tilt_sweep * np.sin(2 * np.pi * (t - t[0]) / (t[-1] - t[0]))
        T = rig.robot.carried_pose(rig.robot.joint_stream(t, position, swept))
        assert np.max(np.abs(T[:, :3, 3] - position)) <= self.fk_position_tolerance
        assert np.max(np.abs(np.arctan2(T[:, 0, 2], T[:, 0, 0]) - swept)) <= self.fk_tilt_tolerance
        assert np.max(np.abs(T[:, :3, :3] - rotation_about_y(swept))) <= self.fk_tilt_tolerance

    def test_every_axis_of_the_stream_is_within_its_limits(self, rig, plan) -> None:
        """Position, and the cycle-to-cycle speed and acceleration the drivers check every cycle."""
        q, dt = plan.q, np.diff(plan.control_t)
        assert np.all(np.isfinite(q))
        v = np.diff(q, axis=0) / dt[:, None]
        a = np.diff(v, axis=0) / dt[1:, None]
        for k, ax in enumerate(rig.robot.axes):
            assert ax.lower <= q[:, k].min() and q[:, k].max() <= ax.upper, ax.name
            assert np.abs(v[:, k]).max() <= ax.max_velocity, ax.name
            assert np.abs(a[:, k]).max() <= ax.max_acceleration, ax.name

    def test_an_unreachable_sample_is_a_stream_error_naming_its_time(self, rig, samples) -> None:
        """Two samples made unreachable: the error names the first one's time (and not the
        second's)."""
        t, position, tilt = samples[0], samples[1].copy(), samples[2].copy()
        k1, k2 = len(t) // 3 + 1, 2 * len(t) // 3 + 1
        reason = self.make_unreachable(position, tilt, k1)
        self.make_unreachable(position, tilt, k2)
        with pytest.raises(StreamError, match=reason) as exc:
            rig.robot.joint_stream(t, position, tilt)
        assert time_named(t[k1]) in str(exc.value)
        assert time_named(t[k2]) not in str(exc.value)

    def test_a_non_finite_sample_is_refused_naming_its_time(self, rig, samples) -> None:
        """A NaN in any field of one sample (x, y, z, tilt) is a StreamError naming that sample's
        time: never a stream that carries it on, nor a sample quietly put back on the robot's
        reach."""
        t = samples[0]
        k = len(t) // 2 + 1
        for field in range(4):
            position, tilt = samples[1].copy(), samples[2].copy()
            if field < 3:
                position[k, field] = np.nan
            else:
                tilt[k] = np.nan
            with pytest.raises(StreamError) as exc:
                rig.robot.joint_stream(t, position, tilt)
            assert time_named(t[k]) in str(exc.value), (
                f"field {'xyz'[field] if field < 3 else 'tilt'}"
            )

    def test_the_setpoint_guard_passes_the_plans_own_stream(self, rig, plan) -> None:
        guard = rig.robot.setpoint_guard(plan.q[0])
        if guard is None:
            pytest.skip(f"{rig.robot.name}: the axis limits say it all (no guard)")
        for q in plan.q:
            guard(q)

    # --- URDF -------------------------------------------------------------------------------------
    def test_urdf_joints_are_the_urdfs_moving_joints(self, rig, plan) -> None:
        root = ET.fromstring(rig.robot.urdf_text())
        joints = {j.get("name"): j.get("type") for j in root.findall("joint")}
        names, values = rig.robot.urdf_joints(plan.q)
        assert len(set(names)) == len(names)
        assert set(names) <= set(joints), sorted(set(names) - set(joints))
        assert set(names) == {
            n for n, kind in joints.items() if kind != "fixed"
        }  # every moving one
        assert values.shape == (len(plan.q), len(names))
        assert np.all(np.isfinite(values))

    def test_urdf_root_and_carried_link(self, rig) -> None:
        root = ET.fromstring(rig.robot.urdf_text())
        links = {el.get("name") for el in root.findall("link")}
        children = {j.find("child").get("link") for j in root.findall("joint")}
        assert links - children == {rig.robot.root_frame}
        assert rig.robot.carried_link in links

    # --- the world --------------------------------------------------------------------------------
    def test_the_world_opens_at_rest_at_q0_with_its_clock_at_zero(self, plan, opened) -> None:
        _, r = opened
        assert np.max(np.abs(r["q"] - plan.q[0])) <= self.rest_axis_tolerance
        assert np.max(np.abs(r["qd"])) <= self.rest_speed_tolerance
        assert (r["time"], r["steps"], r["physics_dt"]) == (0.0, 0, 1e-3)

    def test_the_worlds_carried_frame_is_fk_of_q0(self, rig, plan, opened) -> None:
        _, r = opened
        T = rig.robot.carried_pose(plan.q[:1])[0]
        assert np.all(np.abs(r["frame"][:3, 3] - T[:3, 3]) <= self.frame_tolerance), (
            r["frame"][:3, 3] - T[:3, 3]
        )
        assert np.max(np.abs(r["frame"][:3, :3] - T[:3, :3])) <= self.rotation_tolerance
        assert np.array_equal(r["frame"][3], [0.0, 0.0, 0.0, 1.0])

    def test_the_link_reader_reads_the_carried_frame(self, opened) -> None:
        _, r = opened
        position, rotation, velocity, omega = r["link"]
        assert tuple(position) == tuple(r["frame"][:3, 3])  # exactly: the same engine read
        assert np.array_equal(np.reshape(rotation, (3, 3)), r["frame"][:3, :3])
        assert max(map(abs, (*velocity, *omega))) <= self.rest_link_speed_tolerance  # at rest

    def test_the_worlds_joint_values_are_urdf_joints_of_q0(self, rig, plan, opened) -> None:
        _, r = opened
        names, values = rig.robot.urdf_joints(plan.q[:1])
        assert list(r["values"]) == list(names)
        assert (
            np.max(np.abs(np.array([r["values"][n] for n in names]) - values[0]))
            <= self.joint_value_tolerance
        )

    def test_close_twice_is_safe(self, opened) -> None:
        world, _ = opened
        world.close()
        world.close()

    def test_a_world_moved_along_the_stream_follows_it(self, rig, plan) -> None:
        """From the last cycle at rest, `move_cycles` cycles of the stream (CSP, one `move_cycle`
        per cycle): every cycle ends within `tracking_fraction` of each axis's window of its
        setpoint, and the carried frame stays FK of the axes."""
        q, robot = plan.q, rig.robot
        steps, dt = rig.scenario.bench.steps_per_control, rig.scenario.bench.physics_dt
        k0 = self._motion_start(q)
        k1 = k0 + self.move_cycles
        windows = np.array([a.following_error_window for a in robot.axes])
        # the segment ends well beyond the windows from where it starts: a world left standing fails
        # below
        assert np.max(np.abs(q[k1] - q[k0]) / windows) > 5, "the segment must move several windows"
        world = robot.open_world(q[k0], dt, self.engine)
        try:
            worst, frame_off, rot_off = np.zeros(len(windows)), np.zeros(3), 0.0
            for k in range(k0, k1):
                world.move_cycle(q[k], q[k + 1], steps)
                actual = np.array(world.joint_state()[0])
                worst = np.maximum(worst, np.abs(actual - q[k + 1]) / windows)
                T, F = robot.carried_pose(actual[None])[0], world.carried_frame()
                frame_off = np.maximum(frame_off, np.abs(F[:3, 3] - T[:3, 3]))
                rot_off = max(rot_off, float(np.max(np.abs(F[:3, :3] - T[:3, :3]))))
            assert world.time == pytest.approx((k1 - k0) * steps * dt, abs=1e-12)
        finally:
            world.close()
        assert np.all(worst <= self.tracking_fraction), worst
        assert np.all(np.abs(actual - q[k1]) < windows)
        assert np.all(frame_off <= self.frame_tolerance), frame_off
        assert rot_off <= self.rotation_tolerance
