"""[bench]: the bench clock. Physics, control and sensors each have their own rate on one
fixed-step clock; the planned motion may run on it at a fraction of its speed (`speed_scale`,
`planner.time_scale`)."""

from __future__ import annotations

from dataclasses import dataclass

from scenarios.fields import Where, spec


@dataclass(frozen=True, kw_only=True)
class Clock:
    physics_rate: float = spec(1000.0, unit="Hz", lo=100.0, hi=10000.0, doc="physics step rate")
    control_period: float = spec(
        4.0, unit="ms", lo=0.1, hi=100.0, doc="control cycle (drive setpoint period)"
    )
    sensor_rate: float = spec(100.0, unit="Hz", lo=1.0, hi=10000.0, doc="level sensor sample rate")
    physics: str = spec(
        "pybullet",
        choices=("pybullet", "mujoco"),
        doc="the physics engine of the robot's world (robots/physics/: the same URDFs in both)",
    )
    speed_scale: float = spec(
        1.0,
        lo=0.01,
        hi=1.0,
        doc="the planned motion time-scaled, path unchanged (a first run on real drives: "
        "velocities x s, accelerations x s^2); 1 = as planned",
    )

    def check(self, where: Where) -> None:
        steps = self.control_period * self.physics_rate
        if abs(steps - round(steps)) > 1e-9 or round(steps) < 1:
            raise where.fail(
                "control_period",
                round(self.control_period * 1e3, 9),
                "ms",
                f"must be a whole number of physics steps (1/{self.physics_rate:g} s)",
            )
        ratio = self.physics_rate / self.sensor_rate
        if abs(ratio - round(ratio)) > 1e-9:
            raise where.fail(
                "sensor_rate",
                self.sensor_rate,
                "Hz",
                f"must divide the physics rate {self.physics_rate:g} Hz",
            )

    @property
    def physics_dt(self) -> float:
        return 1.0 / self.physics_rate

    @property
    def steps_per_control(self) -> int:
        return round(self.control_period * self.physics_rate)

    @property
    def steps_per_sensor(self) -> int:
        return round(self.physics_rate / self.sensor_rate)
