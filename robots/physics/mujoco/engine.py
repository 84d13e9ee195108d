"""MuJoCo as the bench's `Engine` (robots/physics/engine.py): a URDF body compiled through MuJoCo's
own URDF import (`<compiler fusestatic="false"/>`, so every URDF link stays a body of its own name),
joint groups driven by velocity servos, link frames and velocities, weld equality constraints.

Motors. The engine seam's motors are PyBullet's: a force-limited constraint that brings the joint's
velocity to kp (q* - q) / dt + qd* (position control, kd = 1) or to qd* (velocity control) within
one step. Here each physics step is split (`mj_step1`, then `mj_step2`): between the two, with the
step's inertia M and bias forces known, the motors' generalised forces are the ones that make the
step's velocity change exactly that, tau = M_cc (v* - v)_c / dt + bias_c over the commanded dofs c,
each clamped to the command's force limit, applied as `qfrc_applied`. With MuJoCo's semi-implicit
Euler (PyBullet's integrator too) an open chain reaches v* exactly when no motor saturates; in a
closed loop the welds' forces act beside the motors, so the target is met as the constraint solver
allows (the cross-engine table measures it).

Welds. A loop closure is a weld equality between two bodies at the stated relative pose, as stiff
as the closure needs: time constant `WELD_TIMECONST` (s) with critical damping (MuJoCo's solref);
a weld is added to the model and the model is compiled again, the state kept.

Contacts are off: the bench's bodies touch nothing (PyBullet's worlds are built the same way).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path

import mujoco
import numpy as np

from robots.physics.engine import LinkReading
from robots.physics.stepping import GRAVITY

WELD_TIMECONST = 0.002  # s: MuJoCo's solref time constant for a loop closure (>= 2 physics steps)
WELD_SOLIMP = (0.999, 0.9999, 0.001, 0.5, 2.0)  # impedance near 1: the weld gives little


def _urdf_for_mujoco(text: str) -> str:
    """The URDF with MuJoCo's compiler options: keep fixed links as bodies, drop visuals."""
    start = text.index(">", text.index("<robot")) + 1
    opts = '<mujoco><compiler fusestatic="false" discardvisual="true"/></mujoco>'
    return text[:start] + opts + text[start:]


class MujocoJoints:
    """A group of one body's joints (in the group's order) and the motor command on them."""

    def __init__(self, engine: MujocoEngine, names: Sequence[str]) -> None:
        self.names = tuple(names)
        self._engine = engine
        self.mode: tuple | None = None  # ("position", q*, qd*, kp[, vmax]) | ("velocity", qd*)
        self.forces = np.zeros(len(self.names))
        self.applied = np.zeros(len(self.names))
        self.bind()
        engine.groups.append(self)

    def bind(self) -> None:
        """The joints' addresses in the engine's (re)compiled model."""
        m = self._engine.model
        ids = [m.joint(n).id for n in self.names]
        self.qadr = np.array([m.jnt_qposadr[j] for j in ids])
        self.vadr = np.array([m.jnt_dofadr[j] for j in ids])

    def reset(self, q: np.ndarray, qd: np.ndarray | None = None) -> None:
        d = self._engine.data
        d.qpos[self.qadr] = np.asarray(q, dtype=float)
        d.qvel[self.vadr] = 0.0 if qd is None else np.asarray(qd, dtype=float)
        mujoco.mj_forward(self._engine.model, d)

    def state(self) -> tuple[np.ndarray, np.ndarray]:
        d = self._engine.data
        return d.qpos[self.qadr].copy(), d.qvel[self.vadr].copy()

    def efforts(self) -> np.ndarray:
        return self.applied.copy()

    def position_control(
        self,
        q: Sequence[float],
        qd: Sequence[float],
        forces: Sequence[float],
        kp: Sequence[float],
        kd: Sequence[float],
    ) -> None:
        self.forces = np.abs(np.asarray(forces, dtype=float))
        self.mode = (
            "position",
            np.asarray(q, dtype=float),
            np.asarray(qd, dtype=float),
            np.asarray(kp, dtype=float),
        )

    def position_control_capped(self, q, qd, forces, kp, kd, max_velocity) -> None:
        """Position control with a speed clamp on the step's velocity target."""
        n = len(self.names)
        self.position_control(q, qd, forces, [kp] * n, [kd] * n)
        self.mode = (*self.mode, np.asarray(max_velocity, dtype=float))

    def velocity_control(
        self, qd: Sequence[float], forces: Sequence[float], kd: Sequence[float]
    ) -> None:
        self.forces = np.abs(np.asarray(forces, dtype=float))
        self.mode = ("velocity", np.asarray(qd, dtype=float))

    def release(self) -> None:
        self.mode = None
        self.applied[:] = 0.0

    def target(self) -> np.ndarray | None:
        """The velocity this step must reach (None: motors off)."""
        if self.mode is None:
            return None
        if self.mode[0] == "velocity":
            return self.mode[1]
        q = self._engine.data.qpos[self.qadr]
        target, rate, kp = self.mode[1:4]
        v = rate + kp * (target - q) / self._engine.physics_dt
        return np.clip(v, -self.mode[4], self.mode[4]) if len(self.mode) > 4 else v


class MujocoBody:
    def __init__(self, engine: MujocoEngine, root: str) -> None:
        self._engine = engine
        m = engine.model
        self.root = root
        self.joint_names = tuple(m.joint(j).name for j in range(m.njnt))
        self.link_names = tuple(m.body(b).name for b in range(1, m.nbody))

    def joints(self, names: Sequence[str]) -> MujocoJoints:
        return MujocoJoints(self._engine, names)

    def _body(self, link: str) -> int:
        try:
            return self._engine.model.body(link).id
        except KeyError:
            raise KeyError(f"no link {link!r}; links: {sorted(self.link_names)}") from None

    def link_frame(self, link: str) -> tuple[np.ndarray, np.ndarray]:
        d, b = self._engine.data, self._body(link)
        return d.xpos[b].copy(), d.xmat[b].reshape(3, 3).copy()

    def link_quaternion(self, link: str) -> tuple[np.ndarray, np.ndarray]:
        d, b = self._engine.data, self._body(link)
        w, x, y, z = d.xquat[b]
        return d.xpos[b].copy(), np.array([x, y, z, w])

    def link_reader(self, link: str) -> Callable[[], LinkReading]:
        """The body frame's position, rotation and velocities (MuJoCo's `mj_objectVelocity` at the
        frame's origin, world axes: [omega; v])."""
        m, b = self._engine.model, self._body(link)
        vel = np.zeros(6)

        def read() -> LinkReading:
            d = self._engine.data
            mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_BODY, b, vel, 0)
            return (tuple(d.xpos[b]), tuple(d.xmat[b]), tuple(vel[3:]), tuple(vel[:3]))

        return read

    def push(self, link: str, force: Sequence[float], torque: Sequence[float]) -> None:
        """A world-frame force at the link frame's origin and a torque, for the next step only."""
        d, m, b = self._engine.data, self._engine.model, self._body(link)
        qfrc = np.zeros(m.nv)
        mujoco.mj_applyFT(
            m, d, np.asarray(force, float), np.asarray(torque, float), d.xpos[b], b, qfrc
        )
        pending = self._engine.pending
        self._engine.pending = qfrc if pending is None else pending + qfrc


class MujocoEngine:
    """One MuJoCo model and its data: the world of one robot."""

    def __init__(
        self, physics_dt: float, *, gravity: float = GRAVITY, solver_iterations: int | None = None
    ) -> None:
        self.physics_dt = float(physics_dt)
        self.gravity = float(gravity)
        self.solver_iterations = solver_iterations
        self.spec: mujoco.MjSpec | None = None
        self.model: mujoco.MjModel | None = None
        self.data: mujoco.MjData | None = None
        self.groups: list[MujocoJoints] = []
        self.pending: np.ndarray | None = None  # generalised forces of a push, next step only
        self._body: MujocoBody | None = None

    def load(self, urdf: Path, *, collisions: bool = True) -> MujocoBody:
        if self.spec is not None:
            raise ValueError("a MuJoCo world holds one body; open another engine for another")
        spec = mujoco.MjSpec.from_string(_urdf_for_mujoco(Path(urdf).read_text()))
        spec.option.timestep = self.physics_dt
        spec.option.gravity = [0.0, 0.0, -self.gravity]
        spec.option.integrator = mujoco.mjtIntegrator.mjINT_EULER
        if self.solver_iterations is not None:
            spec.option.iterations = int(self.solver_iterations)
        for geom in spec.geoms:  # the bodies touch nothing
            geom.contype = 0
            geom.conaffinity = 0
        for joint in spec.joints:  # no damping, no armature: as PyBullet's bodies
            joint.damping = [0.0, 0.0, 0.0]
            joint.armature = 0.0
            joint.frictionloss = 0.0
            joint.limited = mujoco.mjtLimited.mjLIMITED_FALSE  # the drives hold the limits
        self.spec = spec
        self._compile(keep=False)
        root = spec.worldbody.bodies[0].name if spec.worldbody.bodies else "world"
        self._body = MujocoBody(self, root)
        return self._body

    def _compile(self, keep: bool = True) -> None:
        state = (self.data.qpos.copy(), self.data.qvel.copy()) if keep and self.data else None
        self.model = self.spec.compile()
        self.data = mujoco.MjData(self.model)
        if state is not None:
            self.data.qpos[:], self.data.qvel[:] = state
        mujoco.mj_forward(self.model, self.data)
        self._full = np.zeros((self.model.nv, self.model.nv))

    def weld(
        self,
        body: MujocoBody,
        parent: str,
        child: str,
        position: np.ndarray,
        quat_wxyz: np.ndarray,
        max_force: float,
    ) -> int:
        """child's frame at (position, quat) in parent's: a weld equality (max_force: MuJoCo's
        welds are soft constraints, not force-limited; their stiffness is WELD_TIMECONST)."""
        eq = self.spec.add_equality(
            type=mujoco.mjtEq.mjEQ_WELD, objtype=mujoco.mjtObj.mjOBJ_BODY, name1=parent, name2=child
        )
        data = np.zeros(11)
        data[3:6], data[6:10], data[10] = (
            np.asarray(position, float),
            np.asarray(quat_wxyz, float),
            1.0,
        )
        eq.data = list(data) + [0.0] * (len(eq.data) - 11)
        eq.solref = [WELD_TIMECONST, 1.0]
        eq.solimp = list(WELD_SOLIMP)
        self._compile()
        for g in self.groups:
            g.bind()
        return len(self.spec.equalities) - 1

    def advance(self, n: int) -> None:
        """n physics steps, each split so the motors' forces are those of the step's own state."""
        m, d = self.model, self.data
        for _ in range(n):
            mujoco.mj_step1(m, d)
            d.qfrc_applied[:] = 0.0 if self.pending is None else self.pending
            self.pending = None
            groups = [(g, v) for g in self.groups if (v := g.target()) is not None]
            if groups:
                dofs = np.concatenate([g.vadr for g, _ in groups])
                want = (np.concatenate([v for _, v in groups]) - d.qvel[dofs]) / self.physics_dt
                tau = self._motor_forces(dofs, want)
                limit = np.concatenate([g.forces for g, _ in groups])
                tau = np.clip(tau, -limit, limit)
                d.qfrc_applied[dofs] += tau
                k = 0
                for g, _ in groups:
                    g.applied = tau[k : k + len(g.names)]
                    k += len(g.names)
            mujoco.mj_step2(m, d)
        mujoco.mj_forward(
            m, d
        )  # frames and velocities of the state reached (a step leaves the old)

    def _motor_forces(self, dofs: np.ndarray, accel: np.ndarray) -> np.ndarray:
        """The generalised forces on `dofs` that give them the accelerations `accel` this step.
        An open chain: M_cc accel + bias (exact). With welds the constraint forces take part: the
        response of the dofs' accelerations to each force is measured with the constraint solver
        (one acceleration pass per dof) and the linear system solved."""
        m, d = self.model, self.data
        if m.neq == 0:
            mujoco.mj_fullM(m, d, self._full)
            others = d.qfrc_applied[dofs]
            return self._full[np.ix_(dofs, dofs)] @ accel + d.qfrc_bias[dofs] - others
        skip = mujoco.mjtStage.mjSTAGE_VEL
        mujoco.mj_forwardSkip(m, d, skip, 1)
        base = d.qacc[dofs].copy()
        response = np.empty((len(dofs), len(dofs)))
        for i, dof in enumerate(dofs):
            d.qfrc_applied[dof] += 1.0
            mujoco.mj_forwardSkip(m, d, skip, 1)
            response[:, i] = d.qacc[dofs] - base
            d.qfrc_applied[dof] -= 1.0
        return np.linalg.solve(response, accel - base)

    def close(self) -> None:
        self.model = self.data = None
