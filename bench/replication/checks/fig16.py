"""Fig. 16 on the bench: the paper's simulated-vs-measured slosh comparison, redone with the bench's own plant.

The water_tank scenario (the paper's segments, stage accelerations and piecewise plan) runs through the whole
bench: the planner's pendulum on the planned motion against the liquid plant driven by PyBullet's actual motion,
read by two level sensors through formula 38. One 5 s run, about a second.
"""

from __future__ import annotations

import numpy as np

import scenarios
from bench.replication.registry import Entry, compare

PAPER_PEAK_PHI = 0.08    # rad: "the maximum sloshing angle is 0.08 rad"
PAPER_MOTION_END = 2.91  # s: "0 s ~ 2.91 s is the sloshing state ... during the robot movement"


def _period(t: np.ndarray, y: np.ndarray) -> float:
    up = np.where((y[:-1] < 0) & (y[1:] >= 0))[0]
    crossings = t[up] - y[up] * (t[up + 1] - t[up]) / (y[up + 1] - y[up])
    return float(np.mean(np.diff(crossings)))


def entries() -> list[Entry]:
    from bench.run.pipeline import run_scenario

    run = run_scenario(scenarios.load("water_tank")).record
    s, traj = run.slosh, run.plan.trajectory
    peaks = s.peaks(traj.arrival)
    after = s.t > traj.arrival + 0.2
    ratio_after = float(np.max(np.abs(s.true[after])) / np.max(np.abs(s.model[after])))
    f_model, f_plant = 1 / _period(s.t[after], s.model[after]), 1 / _period(s.t[after], s.true[after])
    moving = traj.t[traj.segment >= 0]
    return [
        compare("fig16.motion_time", "motion time of the bench's replication (eq. 33 at the stated accelerations)",
                PAPER_MOTION_END, float(moving[-1] - moving[0]), "s", rel_tol=0.02,
                note="from the first to the last moving sample of the planned motion"),
        compare("fig16.peak_phi_model", "peak |phi| during the motion, planner pendulum", PAPER_PEAK_PHI,
                peaks["model"]["peak"], "rad", rel_tol=0.1, note="eq. 19 (consistent signs), paper l_f and zeta"),
        compare("fig16.peak_phi_plant", "peak mean surface tilt during the motion, bench liquid plant",
                PAPER_PEAK_PHI, peaks["true"]["peak"], "rad", rel_tol=0.1,
                note="3-mode potential-flow plant driven by PyBullet's actual container motion"),
        compare("fig16.peak_phi_formula38", "peak |phi| that formula 38 as printed reads on the bench",
                PAPER_PEAK_PHI, peaks["formula38"]["peak"], "rad", rel_tol=0.1,
                note="the paper's 'measurement': arctan((dp2 - dp1)/(Bp/2)) with the simulated sensors; "
                     "about twice the two-point slope"),
        compare("fig16.plant_over_model_after_arrival", "free-slosh amplitude after arrival, plant / pendulum",
                None, ratio_after, "1",
                note="below 1: the plant's boundary-layer damping (zeta about 2.3e-3) against eq. 21's 6.1e-4, "
                     "and mode 1 carries about 0.92 of the tilt; the paper also saw the measurement decay faster"),
        compare("fig16.frequency_plant_vs_model", "free-slosh frequency after arrival, plant vs pendulum",
                f_model, f_plant, "Hz", rel_tol=0.01,
                note="paper_value here is the pendulum's own frequency: 'the form and frequency ... basically the "
                     "same'"),
    ]
