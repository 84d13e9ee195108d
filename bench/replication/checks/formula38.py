"""Formula 38 (sec. 5.3) against the independent liquid plant: what the two-sensor angle really
measures.

Geometry is the bench's container (scenarios/water_tank.toml): R = 0.073 m, h = 0.10 m, Bp = 0.12 m,
water. Segment 1 uses the paper's own profile, eq. 37 with eq. 35's polynomial and eq. 33's
duration, for the first straight segment (length 0.103 m, theta_a = 1.221 rad, a_max = 1.39 m/s^2),
upright container, then rest to 5 s.
"""

from __future__ import annotations

import math

import numpy as np

from bench.estimates.formula38 import (
    mode1_shape_factor,
    phi_formula38,
    phi_mode1_corrected,
    phi_two_point,
)
from bench.plant.level_sensors import LevelSensorPair, LevelSensorSpec
from bench.plant.liquid import G0, MultiModeSlosh
from bench.replication import Entry, compare, exact, solver

R, H, BP = 0.073, 0.100, 0.12
EQ35 = (
    1235.294,
    -3829.412,
    4249.412,
    -1951.765,
    296.471,
    0.0,
)  # unit-time acceleration, tau in [0, 1]
A_MAX_UNIT = 14.112  # eq. 36
ZOH = solver(1e-9, "exact zero-order-hold steps of the linear modal plant at 1 ms: rounding only")
IDEAL = LevelSensorSpec(noise_std=0.0, resolution=0.0)
ZERO = (0.0, 0.0, 0.0)


def segment1_run(n_modes: int = 3, dt: float = 1e-3, seconds: float = 5.0) -> dict[str, np.ndarray]:
    """Time series of the true centre slope, the sensors' two-point slope and its mode-1 part."""
    length, theta, a_max = 0.103, 1.221, 1.39
    duration = math.sqrt(A_MAX_UNIT * length / a_max)  # eq. 33: 1.023 s
    plant = MultiModeSlosh(R, H, n_modes)
    pair = LevelSensorPair(plant, H, BP, IDEAL)
    b = BP / 2
    mode1_at_sensor = float(plant.modes.radial(np.array([b]))[0, 0])  # J1(k1 b) / b
    n = int(round(seconds / dt))
    out = {k: np.empty(n) for k in ("t", "true", "two_point", "mode1", "phi38")}
    for i in range(n):
        t = (i + 0.5) * dt
        a = a_max / A_MAX_UNIT * np.polyval(EQ35, t / duration) if t < duration else 0.0
        plant.step(dt, (a * math.cos(theta), 0.0, G0 + a * math.sin(theta)), ZERO, ZERO)
        dp1, dp2 = pair.sample(t).levels
        out["t"][i], out["true"][i] = t + 0.5 * dt, plant.surface_slope()[0]
        out["two_point"][i] = math.tan(phi_two_point(dp1, dp2, BP))
        out["phi38"][i] = phi_formula38(dp1, dp2, BP)
        out["mode1"][i] = plant.amplitudes[0, 0] * mode1_at_sensor
    return out


def static_plane_factor(a: float = 1.0) -> float:
    """tan(formula 38) over the true slope for a settled surface under a constant lateral
    acceleration."""
    plant = MultiModeSlosh(R, H)
    plant.step(1e5, (a, 0.0, G0), ZERO, ZERO)
    dp1, dp2 = LevelSensorPair(plant, H, BP, IDEAL).sample(0.0).levels
    return float(math.tan(phi_formula38(dp1, dp2, BP)) / plant.surface_slope()[0])


def free_mode1_factors() -> tuple[float, float]:
    """(tan(formula 38), tan(mode-1 corrected)) over the true centre slope, free mode-1 sloshing."""
    plant = MultiModeSlosh(R, H)
    plant.set_modal_state([[2e-3, 0, 0], [0, 0, 0]], np.zeros((2, 3)))
    plant.step(0.05, (0.0, 0.0, G0), ZERO, ZERO)
    dp1, dp2 = LevelSensorPair(plant, H, BP, IDEAL).sample(0.0).levels
    s = plant.surface_slope()[0]
    return (
        float(math.tan(phi_formula38(dp1, dp2, BP)) / s),
        float(math.tan(phi_mode1_corrected(dp1, dp2, BP, R)) / s),
    )


def entries() -> list[Entry]:
    run = segment1_run()
    peak = float(np.max(np.abs(run["true"])))
    f38, m1 = free_mode1_factors()
    shape = mode1_shape_factor(BP / 2, R)
    sech = MultiModeSlosh(R, H).modes.sech[0]
    return [
        compare(
            "eq38.factor_vs_true_slope",
            "tan(phi_38) / true surface slope, settled plane (a = 1 m/s^2)",
            1.0,
            static_plane_factor(),
            "",
            rel_tol=0.01,
            pin=ZOH,
            note="The paper implies phi_38 is the slosh angle (factor 1). With the sensors Bp "
            "apart the printed divisor Bp/2 doubles tan(phi): arctan((dp2 - dp1)/Bp) is the "
            "consistent two-point angle. Agrees only if the paper's Bp is the distance from the "
            "centre to each sensor.",
        ),
        compare(
            "eq38.factor_vs_true_slope_mode1",
            "tan(phi_38) / true centre slope, free mode-1 sloshing",
            1.0,
            f38,
            "",
            rel_tol=0.01,
            pin=ZOH,
            note="Factor 2 times the mode-1 shape factor: the two-point line under-reads mode 1's "
            "centre slope.",
        ),
        compare(
            "eq38.mode1_shape_factor",
            "two-point slope / centre slope of mode 1, sensors at r = Bp/2 = 0.06 m",
            None,
            shape,
            "",
            pin=exact(),
            note="2 J1(xi r/R)/(xi r/R), xi = 1.8412, R = 0.073 m; phi_mode1_corrected divides it "
            f"out (its tan / true = {m1:.6f} on pure mode 1, but 1/{shape:.4f} = {1 / shape:.4f} "
            "on a plane).",
        ),
        compare(
            "eq38.segment1_phi38_over_true_peak",
            "max|tan phi_38| / max|true centre slope|, segment 1 + rest",
            None,
            float(np.max(np.abs(np.tan(run["phi38"])))) / peak,
            "",
            pin=ZOH,
            note="Paper's eq. 37 profile on segment 1, 3 modes; the true centre slope peaks at "
            f"{peak:.4f} (a 10-mode plant gives ~7 % more: the centre slope carries short-wave "
            "content).",
        ),
        compare(
            "eq38.segment1_higher_mode_share",
            "max|two-point - mode-1 part| / max|two-point|, segment 1",
            None,
            float(
                np.max(np.abs(run["two_point"] - run["mode1"])) / np.max(np.abs(run["two_point"]))
            ),
            "",
            pin=ZOH,
            note="What the sensors see beyond mode 1 (modes 2-3 and the quasi-static rest) at r = "
            "0.06 m.",
        ),
        compare(
            "eq38.bottom_pressure_mode1_gain",
            "bottom-pressure reading / surface elevation, free mode 1",
            None,
            float(sech),
            "",
            pin=exact(),
            note="sech(k1 h): if dp1, dp2 come from hydrostatic sensors on the bottom, free "
            "sloshing reads at 16 % while a quasi-static tilt reads fully.",
        ),
    ]
