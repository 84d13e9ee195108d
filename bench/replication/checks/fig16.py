"""Figs. 16 and 17 on the bench: the paper's simulated-vs-measured slosh, redone with the bench's
own plant, and the instants of its photographs as `bench view --at` times of the same run.

The water_tank scenario (the paper's segments, stage accelerations and piecewise plan) runs through
the whole bench: the planner's pendulum on the planned motion against the liquid plant driven by
PyBullet's actual motion, read by two level sensors through formula 38. One 5 s run, about a second.
"""

from __future__ import annotations

import numpy as np

import scenarios
from bench.replication.registry import Entry, compare, exact, solver

PAPER_PEAK_PHI = 0.08  # rad: "the maximum sloshing angle is 0.08 rad"
PAPER_MOTION_END = 2.91  # s: "0 s ~ 2.91 s is the sloshing state ... during the robot movement"
FIG17_TIMES = (0.0, 1.0, 2.0, 3.0, 4.0, 5.0)  # s: the labels under the six photographs of Fig. 17
PLANNED = exact("sampled planned motion (eq. 33 durations on the 4 ms control grid): no solver")
PENDULUM = solver(1e-9, "eq. 19 by exact discretisation on the sensor samples: rounding only")
PLANT = solver(
    1e-6,
    "PyBullet fixed step (1 kHz, 100 solver iterations) into the exact-ZOH modal plant: "
    "deterministic on one build; 1e-6 leaves room for another build's float order",
)


def _period(t: np.ndarray, y: np.ndarray) -> float:
    up = np.where((y[:-1] < 0) & (y[1:] >= 0))[0]
    crossings = t[up] - y[up] * (t[up + 1] - t[up]) / (y[up + 1] - y[up])
    return float(np.mean(np.diff(crossings)))


def _fig17(s, arrival: float) -> list[Entry]:
    """The photographs' instants on the bench's run: what `bench view runs/water_tank --at 0 1 2
    3 4 5` shows."""
    cmd = "bench view runs/water_tank --at " + " ".join(f"{t:g}" for t in FIG17_TIMES)
    out = [
        Entry(
            "fig17.snapshot_times",
            "instants of Fig. 17's photographs, as `bench view --at` times",
            "0 s, 1 s, 2 s, 3 s, 4 s, 5 s",
            " ".join(f"{t:g}" for t in FIG17_TIMES),
            "s",
            None,
            f"`{cmd}` (after `bench run water_tank`) renders the viewer at each instant into "
            "runs/water_tank/views/. The paper's motion ends at 2.91 s, so its 3 s photograph is "
            "free "
            f"sloshing; the bench's run arrives at {arrival:.3f} s, so at 3 s it is still moving",
            pin=exact("the figure's labels"),
        )
    ]
    for t in FIG17_TIMES:
        k = int(np.argmin(np.abs(s.t - t)))
        phase = "moving" if s.t[k] <= arrival else "free sloshing"
        out.append(
            compare(
                f"fig17.t{t:g}s.phi_plant",
                f"plant's mean surface tilt at the t = {t:g} s photograph",
                None,
                float(s.true[k]),
                "rad",
                pin=PLANT,
                note=f"sensor sample at {s.t[k]:.3f} s ({phase}); pendulum {s.model[k]:+.4f} rad, "
                f"formula 38 {s.formula38[k]:+.4f} rad. The paper prints no value: its photographs "
                "show only a calm surface ('stable without violent fluctuation')",
            )
        )
    return out


def entries() -> list[Entry]:
    from bench.run.pipeline import run_scenario

    run = run_scenario(scenarios.load("water_tank")).record
    s, traj = run.slosh, run.plan.trajectory
    peaks = s.peaks(traj.arrival)
    after = s.t > traj.arrival + 0.2
    ratio_after = float(np.max(np.abs(s.true[after])) / np.max(np.abs(s.model[after])))
    f_model, f_plant = (
        1 / _period(s.t[after], s.model[after]),
        1 / _period(s.t[after], s.true[after]),
    )
    moving = traj.t[traj.segment >= 0]
    return [
        compare(
            "fig16.motion_time",
            "motion time of the bench's replication (eq. 33 at the stated accelerations)",
            PAPER_MOTION_END,
            float(moving[-1] - moving[0]),
            "s",
            rel_tol=0.02,
            pin=PLANNED,
            note="from the first to the last moving sample of the planned motion",
        ),
        compare(
            "fig16.peak_phi_model",
            "peak |phi| during the motion, planner pendulum",
            PAPER_PEAK_PHI,
            peaks["model"]["peak"],
            "rad",
            rel_tol=0.1,
            pin=PENDULUM,
            note="eq. 19 (consistent signs), paper l_f and zeta",
        ),
        compare(
            "fig16.peak_phi_plant",
            "peak mean surface tilt during the motion, bench liquid plant",
            PAPER_PEAK_PHI,
            peaks["true"]["peak"],
            "rad",
            rel_tol=0.1,
            pin=PLANT,
            note="3-mode potential-flow plant driven by PyBullet's actual container motion",
        ),
        compare(
            "fig16.peak_phi_formula38",
            "peak |phi| that formula 38 as printed reads on the bench",
            PAPER_PEAK_PHI,
            peaks["formula38"]["peak"],
            "rad",
            rel_tol=0.1,
            pin=PLANT,
            note="the paper's 'measurement': arctan((dp2 - dp1)/(Bp/2)) with the simulated "
            "sensors; about twice the two-point slope",
        ),
        compare(
            "fig16.plant_over_model_after_arrival",
            "free-slosh amplitude after arrival, plant / pendulum",
            None,
            ratio_after,
            "1",
            pin=PLANT,
            note="below 1: the plant's boundary-layer damping (zeta about 2.3e-3) against eq. "
            "21's 6.1e-4, and mode 1 carries about 0.92 of the tilt; the paper also saw the "
            "measurement decay faster",
        ),
        compare(
            "fig16.frequency_plant_vs_model",
            "free-slosh frequency after arrival, plant vs pendulum",
            f_model,
            f_plant,
            "Hz",
            rel_tol=0.01,
            pin=PLANT,
            note="paper_value here is the pendulum's own frequency: 'the form and frequency ... "
            "basically the same'",
        ),
    ] + _fig17(s, traj.arrival)
