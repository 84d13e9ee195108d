"""Replication of sec. 5.2.1's pendulum length against the ladle it stands for.

The paper takes l_f = 0.04 m (w_n = 15.66 rad/s) for the ladle, but the ladle's cavity is 0.47-0.52
m across and filled 0.37 m deep: the first antisymmetric mode of a cylinder of its mean width B1 =
0.486 m (R = 0.243 m) at that depth is w^2 = g (1.8412 / R) tanh(1.8412 h / R). 0.04 m fits the
bench's 0.146 m water tank (scenarios/water_tank.toml, 15.63 rad/s), not the ladle.
"""

from __future__ import annotations

import math

from bench.replication import Entry, compare, exact
from planner.slosh.params import PAPER_B1, PAPER_D1, PAPER_LF, G, cylinder_omega


def entries() -> list[Entry]:
    r, h = PAPER_B1 / 2.0, PAPER_D1
    w_ladle = cylinder_omega(r, h, G)
    w_paper = math.sqrt(G / PAPER_LF)
    l_ladle = G / w_ladle**2
    return [
        compare(
            "sec5.2.1.l_f_vs_ladle_mode",
            "pendulum length l_f = g / w1^2 of the ladle-sized cylinder "
            "(R = B1/2 = 0.243 m, h = d1 = 0.37 m)",
            PAPER_LF,
            l_ladle,
            "m",
            rel_tol=0.05,
            pin=exact(),
            note=f"w1 = {w_ladle:.3f} rad/s ({w_ladle / (2 * math.pi):.3f} Hz) against the "
            f"paper's w_n = {w_paper:.3f} rad/s; l_f = 0.04 m is {l_ladle / PAPER_LF:.2f}x too "
            "short for the ladle (it fits the bench's 0.146 m water tank, 15.63 rad/s)",
        ),
        compare(
            "sec5.2.1.w_n_vs_ladle_mode",
            "first-mode frequency of the ladle-sized cylinder",
            w_paper,
            w_ladle,
            "rad/s",
            rel_tol=0.05,
            pin=exact(),
            note="the paper's w_n = sqrt(g / l_f), l_f = 0.04 m; a tilted ladle (gamma = 20 deg) "
            "lowers the cylinder's mode further by sqrt(cos gamma) = 0.969",
        ),
    ]
