"""A rerun recording (.rrd) of the closed-loop 4-UPU with its ladle following a path in the physics
engine.

The URDF tree holds every leg joint, so logging all 20 joint values from the simulation (through
`UrdfJoint.compute_transform_columns`) draws all four legs closed on the platform; the planned and
the simulated platform paths and the tracking errors are logged beside it on the `sim_time`
timeline.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import rerun as rr
import rerun.urdf as rru

from robots.upu.demo_path import demo_path
from robots.upu.model import UpuSim
from robots.upu.sim_checks import track_path
from robots.upu.urdf import URDF_PATH

TIMELINE = "sim_time"
PREFIX = "upu"


def record_upu(
    rrd_path: Path,
    duration: float = 10.0,
    path: Callable = demo_path,
    fps: float = 50.0,
    application_id: str = "pourbench_upu",
) -> dict[str, Any]:
    """Simulate `path` at 1 kHz, log the mechanism at `fps` into rrd_path; return the tracking
    numbers."""
    every = max(int(round(1000.0 / fps)), 1)
    times: list[float] = []
    joints: list[dict[str, float]] = []
    poses: list[np.ndarray] = []

    def sample(sim: UpuSim, t: float) -> None:
        if int(round(t * 1000.0)) % every == 0:
            times.append(t)
            joints.append(sim.joint_values())
            poses.append(sim.platform_pose()[0])

    tracking = track_path(duration, path, every=every, on_step=sample)
    t = np.array(times)
    planned = path(t, duration)[0]
    actual = np.array(poses)

    rrd_path = Path(rrd_path)
    rrd_path.parent.mkdir(parents=True, exist_ok=True)
    rec = rr.RecordingStream(application_id)
    rec.save(str(rrd_path))
    tree = rru.UrdfTree.from_file_path(str(URDF_PATH), entity_path_prefix=PREFIX)
    tree.log_to_recording(rec)
    index = [rr.TimeColumn(TIMELINE, duration=t)]
    for name in joints[0]:
        joint = tree.get_joint_by_name(name)
        if joint is None:
            raise KeyError(f"joint {name!r} missing from {URDF_PATH}")
        cols = joint.compute_transform_columns([j[name] for j in joints], clamp=False)
        rec.send_columns(f"{PREFIX}/joint_transforms/{name}", indexes=index, columns=cols)
    rec.log(
        "paths/planned",
        rr.LineStrips3D([planned[:, :3]], colors=[[60, 160, 255]], radii=[0.004]),
        static=True,
    )
    rec.send_columns(
        "paths/actual",
        indexes=index,
        columns=rr.Points3D.columns(positions=actual[:, :3], radii=np.full(len(t), 0.012)),
    )
    err_mm = np.linalg.norm(actual[:, :3] - planned[:, :3], axis=1) * 1e3
    err_deg = np.degrees(np.abs(actual[:, 3] - planned[:, 3]))
    rec.send_columns(
        "errors/position_mm", indexes=index, columns=rr.Scalars.columns(scalars=err_mm)
    )
    rec.send_columns("errors/gamma_deg", indexes=index, columns=rr.Scalars.columns(scalars=err_deg))
    rec.send_columns(
        "pose/gamma_deg",
        indexes=index,
        columns=rr.Scalars.columns(scalars=np.degrees(actual[:, 3])),
    )
    rec.flush()
    rec.disconnect()
    return {
        "rrd": str(rrd_path),
        "frames": len(t),
        "position_error_m": tracking.position,
        "gamma_error_rad": tracking.gamma,
        "loop_position_m": tracking.loop_position,
        "loop_rotation_rad": tracking.loop_rotation,
    }


if __name__ == "__main__":  # pragma: no cover
    print(record_upu(Path("runs/upu/upu_demo.rrd")))
