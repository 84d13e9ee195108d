"""The rerun sink of a run: robot from its URDF animated per joint, planned and actual paths, time
series.

Everything is logged on one `sim_time` timeline in simulated seconds, columnar (`send_columns`),
because a run is known whole when it is written and per-sample `log` calls would dominate the run
time.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np
import rerun as rr
import rerun.blueprint as rrb
import rerun.urdf as rru

TIMELINE = "sim_time"


def _quat_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton product of xyzw quaternions, broadcast over leading axes."""
    ax, ay, az, aw = np.moveaxis(a, -1, 0)
    bx, by, bz, bw = np.moveaxis(b, -1, 0)
    return np.stack(
        [
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz,
        ],
        axis=-1,
    )


def joint_transform_columns(joint: rru.UrdfJoint, q: np.ndarray) -> rr.ComponentColumnList:
    """`joint.compute_transform_columns(q, clamp=False)`, vectorised for a revolute joint: origin
    (xyz, rpy) then the turn q about the axis, as rerun's URDF support composes it. Rerun's
    version builds Python lists of every quaternion, which was a third of the recording's time;
    the first samples are checked against it, and any other joint type (or a mismatch) uses it as
    is."""
    reference = joint.compute_transform_columns(q[:2].tolist(), clamp=False)
    if joint.joint_type not in ("revolute", "continuous") or len(q) < 2:
        return joint.compute_transform_columns(q.tolist(), clamp=False)
    roll, pitch, yaw = joint.origin_rpy
    half = 0.5 * np.array([roll, pitch, yaw])
    c, s = np.cos(half), np.sin(half)
    qx, qy, qz = ([s[0], 0, 0, c[0]], [0, s[1], 0, c[1]], [0, 0, s[2], c[2]])
    origin = _quat_mul(_quat_mul(np.array(qz), np.array(qy)), np.array(qx))  # R = Rz Ry Rx (URDF)
    axis = np.asarray(joint.axis, dtype=float)
    turn = np.column_stack(
        [np.outer(np.sin(0.5 * q), axis / np.linalg.norm(axis)), np.cos(0.5 * q)]
    )
    quat = _quat_mul(origin, turn)
    n = len(q)
    cols = rr.Transform3D.columns(
        translation=np.tile(np.asarray(joint.origin_xyz, dtype=float), (n, 1)),
        quaternion=quat,
        parent_frame=[joint.parent_link] * n,
        child_frame=[joint.child_link] * n,
    )
    if not _same_columns(cols, reference, 2):
        return joint.compute_transform_columns(q.tolist(), clamp=False)
    return cols


def _same_columns(cols: rr.ComponentColumnList, reference: rr.ComponentColumnList, n: int) -> bool:
    """The first n rows of every component column equal (float32 to 1e-6, strings exactly)."""
    got = {c.component_descriptor().component: c.as_arrow_array() for c in cols}
    for ref in reference:
        name = ref.component_descriptor().component
        if name not in got:
            return False
        a, b = got[name].slice(0, n).to_pylist(), ref.as_arrow_array().slice(0, n).to_pylist()
        if a != b and not np.allclose(
            np.asarray(a, dtype=float), np.asarray(b, dtype=float), atol=1e-6
        ):
            return False
    return True


def at_start(t: np.ndarray, rows: np.ndarray, start: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """`t` (M,) and `rows` (M, ...) with `start` put first at t = 0, unless a row is already at
    or before 0. A run's record begins at the end of its first cycle (t = 0.004 s) and the viewer
    shows what was logged at or before its cursor: without this row its t = 0 is the URDF's zero
    pose and no liquid surface."""
    t = np.asarray(t, dtype=float)
    rows = np.asarray(rows, dtype=float)
    if len(t) and t[0] <= 0.0:
        return t, rows
    start = np.asarray(start, dtype=float).reshape((1,) + rows.shape[1:])
    return np.concatenate([[0.0], t]), np.concatenate([start, rows])


def plant_recorder(run_dir: Path, recording_id: str | None) -> tuple[RerunRecorder, Path]:
    """The recording a plant process writes of its own view (a two-process run's truth), named by
    the UTC second it starts, in `run_dir`; `recording_id` merges it with the master's."""
    import time

    run_dir.mkdir(parents=True, exist_ok=True)
    path = run_dir / f"{time.strftime('%Y%m%dT%H%M%SZ', time.gmtime())}-plant.rrd"
    return RerunRecorder(path, "pourbench", recording_id=recording_id), path


class RerunRecorder:
    """One recording, saved to `rrd_path`. Call the `log_*` methods, then `close()`."""

    def __init__(
        self, rrd_path: Path, application_id: str, recording_id: str | None = None
    ) -> None:
        self.rrd_path = Path(rrd_path)
        self.application_id = application_id
        self.rec = rr.RecordingStream(application_id, recording_id=recording_id)
        self.rec.save(str(self.rrd_path))
        self._trees: dict[str, rru.UrdfTree] = {}

    def log_blueprint(self, blueprint: rrb.Blueprint) -> None:
        """`send_blueprint`, with the blueprint's own stream disconnected once sent. rerun's
        `send_blueprint` builds the blueprint in a memory-sink stream it never disconnects, and
        `flush_and_cleanup_orphaned_ recordings` does not free such a stream: 1.3 MB leaked per
        recording (measured), which a campaign's worker piles up. Same calls as
        `rerun.blueprint.api.create_in_memory_blueprint` (rerun 0.46, pinned); if they move,
        plain `send_blueprint`."""
        import rerun_bindings
        from rerun.recording_stream import RecordingStream

        try:
            stream = RecordingStream._from_native(
                rerun_bindings.new_blueprint(
                    application_id=self.application_id,
                    make_default=False,
                    make_thread_default=False,
                    default_enabled=True,
                )
            )
            stream.set_time("blueprint", sequence=0)
            blueprint.to_blueprint()._log_to_stream(stream)
            memory = stream.memory_recording()
        except (AttributeError, TypeError):
            self.rec.send_blueprint(blueprint)
            return
        rerun_bindings.send_blueprint(
            memory.storage, make_active=True, make_default=True, recording=self.rec.to_native()
        )
        del memory
        stream.flush()
        stream.disconnect()

    def log_urdf(self, urdf_path: Path, prefix: str) -> rru.UrdfTree:
        """Log the model's geometry and static transforms once; joints are animated by
        `log_joint_columns`."""
        tree = rru.UrdfTree.from_file_path(str(urdf_path), entity_path_prefix=prefix)
        tree.log_to_recording(self.rec)
        self._trees[prefix] = tree
        return tree

    def log_joint_columns(
        self, prefix: str, t: np.ndarray, joint_names: Sequence[str], q: np.ndarray
    ) -> None:
        """Animate each named joint of the URDF logged under `prefix` with q[:, k] at times t."""
        tree = self._trees[prefix]
        times = [rr.TimeColumn(TIMELINE, duration=np.asarray(t, dtype=float))]
        for k, name in enumerate(joint_names):
            joint = tree.get_joint_by_name(name)
            if joint is None:
                raise KeyError(f"joint {name!r} is not in the URDF logged under {prefix!r}")
            self.rec.send_columns(
                f"{prefix}/joint_transforms/{name}",
                indexes=times,
                columns=joint_transform_columns(joint, np.asarray(q[:, k], dtype=float)),
            )

    def place_in_frame(self, entity: str, frame: str) -> None:
        """Put an entity's data in a named (URDF) frame, e.g. the arm's `base_link`, rather than
        its implicit path frame, so the 3D view can relate it to the robot."""
        self.rec.log(entity, rr.CoordinateFrame(frame), static=True)

    def log_static_path(
        self, entity: str, points: np.ndarray, color: Sequence[int], radius: float
    ) -> None:
        self.rec.log(
            entity,
            rr.LineStrips3D([np.asarray(points, dtype=float)], colors=[color], radii=[radius]),
            static=True,
        )

    def log_points_over_time(
        self, entity: str, t: np.ndarray, points: np.ndarray, color: Sequence[int], radius: float
    ) -> None:
        """One moving point (e.g. the actual container position) per time sample."""
        n = len(t)
        self.rec.send_columns(
            entity,
            indexes=[rr.TimeColumn(TIMELINE, duration=np.asarray(t, dtype=float))],
            columns=rr.Points3D.columns(
                positions=np.asarray(points, dtype=float),
                colors=np.tile(np.asarray(color, dtype=np.uint8), (n, 1)),
                radii=np.full(n, radius),
            ),
        )

    def log_mesh_over_time(
        self,
        entity: str,
        t: np.ndarray,
        vertices: np.ndarray,
        triangles: np.ndarray,
        colors: np.ndarray,
    ) -> None:
        """A triangle mesh whose vertices move: vertices (S, P, 3) and colors (S, P, 3) per time
        sample, the triangles (T, 3) fixed (logged once, static)."""
        s, p = vertices.shape[:2]
        self.rec.log(entity, rr.Mesh3D.from_fields(triangle_indices=triangles), static=True)
        cols = rr.Mesh3D.columns(
            vertex_positions=vertices.reshape(-1, 3),
            vertex_colors=colors.reshape(-1, 3).astype(np.uint8),
        ).partition([p] * s)
        self.rec.send_columns(
            entity,
            indexes=[rr.TimeColumn(TIMELINE, duration=np.asarray(t, dtype=float))],
            columns=cols,
        )

    def log_scalars(
        self, entity: str, t: np.ndarray, values: np.ndarray, name: str | None = None
    ) -> None:
        """A time series (one scalar per sample) on the sim_time timeline."""
        if name is not None:
            self.rec.log(entity, rr.SeriesLines(names=[name]), static=True)
        self.rec.send_columns(
            entity,
            indexes=[rr.TimeColumn(TIMELINE, duration=np.asarray(t, dtype=float))],
            columns=rr.Scalars.columns(scalars=np.asarray(values, dtype=float)),
        )

    def close(self) -> None:
        """Flush everything to the file and detach, so the .rrd is complete when this returns;
        then free the stream's native side. A dropped `RecordingStream` stays in rerun's orphan
        list until something cleans it (`rr.init` does): without this a campaign's worker grows
        by 3 MB a run, 1.6 GB over 500 runs."""
        import rerun_bindings

        rec, self.rec = self.rec, None
        self._trees.clear()
        rec.flush()
        rec.disconnect()
        del rec
        rerun_bindings.flush_and_cleanup_orphaned_recordings()
