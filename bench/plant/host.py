"""The plant side of a HIL run, as hardware would be: PyBullet, the liquid and the level sensors live behind
the bus, in the process that runs the simulated drives (`bench drives --scenario`). At the end it writes its
ground truth into a recording that shares the master's recording id."""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np

from bench.drive_setup import HeldLevels
from bench.planning.arm_plan import plan_arm
from bench.record.recorder import RerunRecorder
from bench.rigs.arm import liquid_rig
from robots.arm.urdf import write_arm_urdf
from robots.arm.world import ArmWorld
from scenarios import Scenario


class ScenarioPlant:
    """The arm's PyBullet world at the scenario's start pose, with the liquid rig and the held sensor levels."""

    def __init__(self, sc: Scenario) -> None:
        if sc.meta.robot != "arm":
            raise ValueError(f"scenario.robot = {sc.meta.robot!r}: bench drives hosts the arm's plant only")
        self.scenario = sc
        self.plan = plan_arm(sc)
        with tempfile.TemporaryDirectory(prefix="pourbench-plant-") as tmp:
            urdf = write_arm_urdf(Path(tmp) / f"{sc.name}.urdf", self.plan.container)
            self.world = ArmWorld(Path(urdf), self.plan.q[0], sc.bench.physics_dt)
        self.rig = liquid_rig(sc, self.world, self.plan)
        self.world.observers.append(self.rig)
        self.levels = HeldLevels(self.plan.container.fill_depth)
        self.levels.source = self.rig

    def write_truth(self, out_root: Path, recording_id: str | None) -> Path | None:
        """The plant's own view (true surface tilt, sensor levels) on the plant's clock; None if nothing ran."""
        try:
            rec = self.rig.record()
        except RuntimeError:
            return None
        run_dir = Path(out_root) / self.scenario.name
        run_dir.mkdir(parents=True, exist_ok=True)
        import time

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
