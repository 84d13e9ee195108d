"""How far the sharp polyline's joint plan is from the best at its own time shares, and from the
slosh bound.

`python benchmarks/polyline_joint.py`: the water tank's four segments (paper envelope, phi 0.08 /
0.08 rad, the paper's pendulum) planned as one path at rest at the corners
(`min_time_phases.plan_phased`) from two starting shares (the greedy segment planner's durations,
the kinematic bound's), 41 random shares around the bound's proportions on the same nominal, the LP
optimum at the found shares extrapolated to N -> inf (`local_bound`), a plan on a grid twice as
fine, and the corner-stopping slosh bounds (per segment, paired). One line per figure (~90 s).
"""

from __future__ import annotations

import time

import numpy as np

from planner.curves.geometry import PathGeometry
from planner.curves.plane import Polyline
from planner.min_time.bound import slosh_lower_bound
from planner.min_time.kinematic_bound import kinematic_bound
from planner.min_time.pair_bound import paired_slosh_bound
from planner.min_time.path import plan_path_min_time, shortest
from planner.min_time.path_bound import local_bound
from planner.min_time.phases import plan_phased
from planner.min_time.polyline import plan_min_time
from planner.min_time.segment import Limits
from planner.slosh.params import paper_params

LENGTHS, ANGLES = [0.103, 0.014, 0.016, 0.044], [1.221, 1.954, 0.139, 0.872]


def main() -> None:
    p, lim = paper_params(), Limits(1.39, 52.3, 0.08, 0.08)
    geom = PathGeometry(Polyline.build(LENGTHS, ANGLES), np.zeros(3), name="polyline")
    greedy = plan_min_time(p, LENGTHS, ANGLES, lim)
    bound = slosh_lower_bound(p, LENGTHS, ANGLES, lim).duration
    print(
        f"greedy segment plan: {greedy.duration:.4f} s ({100 * (greedy.duration / bound - 1):.1f} "
        f"% above the slosh bound {bound:.4f} s)"
    )
    best = None
    for label, shares in (
        ("greedy's shares", np.array([x.duration for x in greedy.profiles])),
        ("kinematic shares", None),
    ):
        t0 = time.process_time()
        r = plan_phased(p, geom, lim, geom.curve.features()[0], rest=True, ratios=shares)
        print(
            f"joint plan from the {label}: {r.plan.duration:.4f} s, shares "
            f"{np.round(r.plan.phases.ratios, 4)}, "
            f"{r.evaluations} root-finds, {time.process_time() - t0:.1f} s CPU"
        )
        best = r.plan if best is None or r.plan.duration < best.duration else best
    kb = kinematic_bound(geom, lim, rest_at=geom.curve.features()[0][1:-1])
    rng, better = np.random.default_rng(0), 0
    props = np.array([0.3815, 0.144, 0.199, 0.275])
    for r in [props] + [rng.dirichlet(props * 40) for _ in range(40)]:
        try:
            t = shortest(
                p,
                geom,
                None,
                lim,
                best.budget,
                lim.phi_res,
                best.nominal,
                kb.duration,
                best.duration,
                0.02,
                72,
                2e-3,
                {},
                best.phases.with_ratios(r),
            )[0]
        except RuntimeError:
            continue
        better += t < best.duration * (1 - 1e-4)
    print(f"41 random shares on the same nominal: {better} shorter than the searched ones")
    loc = local_bound(p, geom, lim, best)
    fine = plan_path_min_time(
        p, geom, lim, phases=best.phases, nominal=best.nominal, n_max=144, h_target=0.01
    )
    print(
        f"LP optimum at those shares: {loc.coarse:.4f} s (N = {loc.n}), {loc.fine:.4f} s (2N), "
        f"extrapolated {loc.duration:.4f} s; a plan on the finer grid: {fine.duration:.4f} s"
    )
    paired, _ = paired_slosh_bound(p, LENGTHS, ANGLES, lim, n=24)
    print(
        f"paired slosh bound {paired:.4f} s; joint / slosh bound = {best.duration / bound:.4f}, / "
        "paired = "
        f"{best.duration / paired:.4f}; at-shares optimum / paired = {loc.duration / paired:.4f}"
    )


if __name__ == "__main__":
    main()
