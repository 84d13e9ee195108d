"""The rerun recording of the 4-UPU: a valid .rrd animating every leg joint of the closed-loop
model."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from rerun.chunk import RrdReader

from bench.rigs.upu.mechanism import PREFIX, record_upu
from robots.upu.urdf import LEG_JOINTS


def test_recording_animates_all_four_legs(tmp_path: Path) -> None:
    rrd = tmp_path / "upu.rrd"
    out = record_upu(rrd, duration=1.0, fps=25)
    assert out["frames"] == 25 and out["loop_position_m"] < 0.5e-3
    rerun_cli = Path(sys.executable).parent / "rerun"
    r = subprocess.run(
        [str(rerun_cli), "rrd", "verify", str(rrd)], capture_output=True, text=True, timeout=120
    )
    assert r.returncode == 0, r.stderr
    schema = str(RrdReader(rrd).store().schema())
    for i in range(1, 5):
        for j in LEG_JOINTS:
            assert f"/{PREFIX}/joint_transforms/leg{i}_{j}:Transform3D:quaternion" in schema
    assert "/paths/actual:Points3D:positions" in schema and "visual_geometries" in schema
