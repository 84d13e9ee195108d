"""[path_plan]: the ladle's path problem and the GA-IPSO / PSO parameters (the paper's sections
3-4).

Positions are the moving platform's (ox, oz) in the fixed frame O-XYZ of the 4-UPU mechanism;
written in mm and degrees as the paper gives them, converted to SI once. See docs/path_planning.md
for every choice.
"""

from __future__ import annotations

from dataclasses import dataclass

from scenarios.fields import Where, spec

#: the paper's sec. 2 workspace (ox, oz) in mm: the box the path planner searches
#: (planner/path/layout.py)
WORKSPACE_MM = ((-150.0, -50.0), (-825.0, -425.0))


@dataclass(frozen=True, kw_only=True)
class PathPlan:
    start: tuple[float, ...] = spec(
        (-140.0, -690.0),
        unit="mm",
        length=(2, 2),
        lo=-1000.0,
        hi=0.0,
        doc="platform start (ox, oz): ox in [-150, -50] mm, oz in [-825, -425] mm",
    )
    goal: tuple[float, ...] = spec(
        (-65.0, -545.0),
        unit="mm",
        length=(2, 2),
        lo=-1000.0,
        hi=0.0,
        doc="platform goal (ox, oz): ox in [-150, -50] mm, oz in [-825, -425] mm",
    )
    gamma0: float = spec(
        20.0, unit="deg", lo=-28.0, hi=62.0, doc="initial tilt; the angle observer never exceeds it"
    )
    gamma_min: float = spec(
        -28.0, unit="deg", lo=-28.0, hi=62.0, doc="lowest tilt the angle observer may use"
    )
    safety_distance: float = spec(
        430.0,
        unit="mm",
        lo=0.0,
        lo_open=True,
        hi=2000.0,
        doc="r: tilt centre to the nearest pouring-cup edge point",
    )
    cup_rim_corner: tuple[float, ...] = spec(
        (276.0, -813.0),
        unit="mm",
        length=(2, 2),
        lo=-2000.0,
        hi=2000.0,
        doc="near rim corner of the pouring cup (ox, oz)",
    )
    singular_band: float = spec(
        0.1, lo=0.0, lo_open=True, hi=1.0, doc="normalised singularity margin to keep"
    )
    method: str = spec("gaipso", choices=("gaipso", "pso"), doc="optimiser")
    delta: float = spec(
        0.5, lo=0.0, hi=1.0, doc="eq. 17 weight: 1 shortest path, 0 least tilt change"
    )
    seed: int = spec(
        0, lo=0, hi=2**31 - 1, doc="random seed: the same seed gives the same path bit for bit"
    )
    particles: int = spec(40, lo=2, hi=10000, doc="swarm size p")
    w: float = spec(0.6, lo=0.0, hi=1.0, hi_open=True, doc="inertia factor")
    c1: float = spec(1.2, lo=0.0, hi=4.0, doc="acceleration factor toward the particle's best")
    c2: float = spec(1.2, lo=0.0, hi=4.0, doc="acceleration factor toward the swarm's best")
    zeta_plus: float = spec(
        1.25, lo=1.0, lo_open=True, hi=4.0, doc="gain increase (paper prints 0.8, < 1)"
    )
    zeta_minus: float = spec(0.8, lo=0.0, lo_open=True, hi=1.0, hi_open=True, doc="gain decrease")
    p_c: float = spec(0.5, lo=0.0, hi=1.0, doc="GA crossover rate")
    p_m: float = spec(0.2, lo=0.0, hi=1.0, doc="GA mutation rate")
    n_initial: int = spec(180, lo=3, hi=10000, doc="control points at the start")
    n_min: int = spec(
        60, lo=3, hi=10000, doc="fewest control points after random dimensionality reduction"
    )
    max_iter: int = spec(1000, lo=1, hi=100000, doc="iteration cap")
    stall_tol: float = spec(
        1.0, lo=0.0, hi=1000.0, doc="stop when the best fitness changes by less than this"
    )
    stall_window: int = spec(50, lo=1, hi=100000, doc="... over this many iterations")

    def check(self, where: Where) -> None:
        for key in ("start", "goal"):
            point_mm = tuple(round(v * 1e3, 9) for v in getattr(self, key))
            for name, v, (lo, hi) in zip(("ox", "oz"), point_mm, WORKSPACE_MM, strict=True):
                if not lo <= v <= hi:
                    raise where.fail(
                        key,
                        list(point_mm),
                        "mm",
                        f"{name} = {v:g} mm must be in [{lo:g}, {hi:g}] mm (the "
                        "paper's sec. 2 workspace the planner searches)",
                    )
        if self.gamma_min > self.gamma0:
            raise where.fail(
                "gamma_min",
                round(self.gamma_min * 57.29577951308232, 9),
                "deg",
                "must be <= path_plan.gamma0",
            )
        if self.n_min > self.n_initial:
            raise where.fail(
                "n_min", self.n_min, "1", f"must be <= path_plan.n_initial = {self.n_initial}"
            )
