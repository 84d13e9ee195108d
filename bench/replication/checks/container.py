"""Replication of the paper's sec. 5.1 pendulum (l_f = 0.04 m) by the bench's water container
(sec. 5.3)."""

from __future__ import annotations

import math

from bench.replication import Entry, compare, exact
from robots.tank.container import DEFAULT_CONTAINER, XI_11

PAPER_L_F = 0.04  # m, sec. 5.1 (with L_f = 0.1 m and L_f / l_f = 2.5)
PAPER_G = 9.81  # m/s^2, the paper's value of g


def entries() -> list[Entry]:
    c = DEFAULT_CONTAINER
    w = c.first_mode_omega()
    geometry = (
        f"upright cylinder R = {c.inner_radius} m, water depth h = {c.fill_depth} m; potential "
        f"flow, first antisymmetric mode w^2 = g (xi/R) tanh(xi h/R), xi = {XI_11:.4f} (Ibrahim "
        "2005; NASA SP-106)"
    )
    return [
        compare(
            "sec5.1.pendulum_frequency",
            "first sloshing mode of the bench container vs the paper's w_n",
            math.sqrt(PAPER_G / PAPER_L_F),
            w,
            "rad/s",
            rel_tol=0.005,
            pin=exact(),
            note="the paper prints l_f, not w_n: paper_value is w_n = sqrt(g/l_f) (eq. 20) with "
            f"g = 9.81, l_f = 0.04 m; computed is the {geometry}, g = 9.80665. The container was "
            "sized so that its water sloshes at the paper's pendulum frequency (the paper does "
            "not give its container)",
        ),
        compare(
            "sec5.1.equivalent_pendulum_length",
            "equivalent pendulum length g/w^2 of the bench container",
            PAPER_L_F,
            c.equivalent_pendulum_length(),
            "m",
            rel_tol=0.01,
            pin=exact(),
            note=f"g/w^2 = R / (xi tanh(xi h/R)) does not depend on g; {geometry}; tolerance 1 % "
            "(twice the frequency tolerance, as l ~ 1/w^2)",
        ),
    ]
