"""How far the sharp polyline's joint plan is from the best at its own time shares, and from the slosh bound.

`python benchmarks/polyline_joint.py`: the water tank's four segments (paper envelope, phi 0.08 / 0.08 rad, the
paper's pendulum) planned as one path at rest at the corners (`min_time_phases.plan_phased`) from two starting
shares (the greedy segment planner's durations, the kinematic bound's), the LP optimum at the found shares
extrapolated to N -> inf (`local_bound`), a plan on a grid twice as fine, and the corner-stopping slosh bound.
Prints one line per figure (~60 s).
"""

from __future__ import annotations

import time

import numpy as np

from planner.min_time import plan_min_time
from planner.min_time_bound import slosh_lower_bound
from planner.min_time_path import plan_path_min_time
from planner.min_time_path_bound import local_bound
from planner.min_time_phases import plan_phased
from planner.min_time_segment import Limits
from planner.path_geometry import PathGeometry
from planner.plane_curve import Polyline
from planner.slosh.params import paper_params

LENGTHS, ANGLES = [0.103, 0.014, 0.016, 0.044], [1.221, 1.954, 0.139, 0.872]


def main() -> None:
    p, lim = paper_params(), Limits(1.39, 52.3, 0.08, 0.08)
    geom = PathGeometry(Polyline.build(LENGTHS, ANGLES), np.zeros(3), name="polyline")
    greedy = plan_min_time(p, LENGTHS, ANGLES, lim)
    bound = slosh_lower_bound(p, LENGTHS, ANGLES, lim).duration
    print(f"greedy segment plan: {greedy.duration:.4f} s ({100 * (greedy.duration / bound - 1):.1f} % above the "
          f"slosh bound {bound:.4f} s)")
    best = None
    for label, shares in (("greedy's shares", np.array([x.duration for x in greedy.profiles])),
                          ("kinematic shares", None)):
        t0 = time.process_time()
        r = plan_phased(p, geom, lim, geom.curve.features()[0], rest=True, ratios=shares)
        print(f"joint plan from the {label}: {r.plan.duration:.4f} s, shares {np.round(r.plan.phases.ratios, 4)}, "
              f"{r.evaluations} root-finds, {time.process_time() - t0:.1f} s CPU")
        best = r.plan if best is None or r.plan.duration < best.duration else best
    loc = local_bound(p, geom, lim, best)
    fine = plan_path_min_time(p, geom, lim, phases=best.phases, nominal=best.nominal, n_max=144, h_target=0.01)
    print(f"LP optimum at those shares: {loc.coarse:.4f} s (N = {loc.n}), {loc.fine:.4f} s (2N), extrapolated "
          f"{loc.duration:.4f} s; a plan on the finer grid: {fine.duration:.4f} s")
    print(f"joint / slosh bound = {best.duration / bound:.4f}; at-shares optimum / slosh bound = "
          f"{loc.duration / bound:.4f}")


if __name__ == "__main__":
    main()
