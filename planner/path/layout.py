"""The path-planning scene and the planner's parameters (paper sec. 4), in SI; mm and degrees
converted here once.

Fig. 7 (the cup's size and layout) is missing from the paper, so the cup is a catalogue sprue cup
placed by a stated rule (see `cup_on_bisector`); every value that is our choice says so beside it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

MM = 1e-3  # m per mm: the only place millimetres are converted
DEG = math.pi / 180.0  # rad per degree: the only place degrees are converted
LENGTH_STEP = 1.0 * MM  # one path-length step of the cost (paper: distance increment 1 mm)
TILT_STEP = 0.1 * DEG  # one tilt step of the cost and of the angle observer (paper: 0.1 deg)
GRID = 1.0 * MM  # control points are rounded to whole mm (paper sec. 4c)

# Paper sec. 2 workspace (-150 <= ox <= -50 mm, -825 <= oz <= -425 mm, -28 <= gamma <= 62 deg): the
# box the planner searches. The 4-UPU model states the same ranges (robots/upu/geometry.py
# WORKSPACE; a test holds both).
OX_RANGE = (-150 * MM, -50 * MM)
OZ_RANGE = (-825 * MM, -425 * MM)
GAMMA_RANGE = (-28 * DEG, 62 * DEG)

# Sprue cup: Sefu Ceramic "Pouring cup for casting" catalogue, specification 0202 (pot-shaped cup
# for medium castings, set on the mould): A = 200 mm (top diameter), B = 92 mm (bottom hole), C =
# 205 mm (height).
CUP_SOURCE = (
    "Sefu Ceramic pouring-cup catalogue, spec. 0202: top 200 mm, bottom 92 mm, height 205 mm"
)
CUP_TOP, CUP_BOTTOM, CUP_HEIGHT = 200 * MM, 92 * MM, 205 * MM
SAFETY_R = 430 * MM  # paper sec. 4c: tilt centre to nearest cup-edge point


def _check(
    name: str, value: float, lo: float, hi: float, *, lo_open: bool = False, hi_open: bool = False
) -> None:
    bad = (
        value < lo
        or value > hi
        or (lo_open and value == lo)
        or (hi_open and value == hi)
        or not math.isfinite(value)
    )
    if bad:
        left, right = "(" if lo_open else "[", ")" if hi_open else "]"
        raise ValueError(f"{name} = {value!r}: must be in {left}{lo:g}, {hi:g}{right}")


@dataclass(frozen=True)
class Cup:
    """Convex XZ section of the cup (counter-clockwise vertices, m); its edge is what r is
    measured to."""

    vertices: np.ndarray
    source: str = CUP_SOURCE

    def __post_init__(self) -> None:
        v = np.asarray(self.vertices, dtype=float)
        if v.ndim != 2 or v.shape[1] != 2 or len(v) < 3:
            raise ValueError(f"Cup.vertices: shape {v.shape} must be (k >= 3, 2)")
        e = np.roll(v, -1, axis=0) - v
        cross = e[:, 0] * np.roll(e, -1, axis=0)[:, 1] - e[:, 1] * np.roll(e, -1, axis=0)[:, 0]
        if np.any(cross <= 0):
            raise ValueError("Cup.vertices: must be a convex polygon listed counter-clockwise")
        object.__setattr__(self, "vertices", v)


def catalogue_cup(rim_corner: tuple[float, float]) -> Cup:
    """The catalogue cup as a trapezoid hanging down and to +x from its near (left) rim corner."""
    x0, z0 = rim_corner
    inset = (CUP_TOP - CUP_BOTTOM) / 2
    v = [
        (x0, z0),
        (x0 + inset, z0 - CUP_HEIGHT),
        (x0 + inset + CUP_BOTTOM, z0 - CUP_HEIGHT),
        (x0 + CUP_TOP, z0),
    ]
    return Cup(np.array(v))


def cup_on_bisector(start: np.ndarray, goal: np.ndarray, r: float) -> Cup:
    """Layout rule (ours): the near rim corner on the perpendicular bisector of start-goal, on the
    -z side, at r - h/2 from the straight line, h the deepest a radius-r disk can cut the segment
    with both ends outside. So the distance constraint is active on the middle of the straight path
    and both ends keep equal clearance.
    """
    d = np.asarray(goal, float) - np.asarray(start, float)
    half = 0.5 * float(np.hypot(*d))
    if half >= r:
        raise ValueError(
            f"start-goal distance {2 * half:g} m: must be < 2 r = {2 * r:g} m for this layout rule"
        )
    h_max = r - math.sqrt(r * r - half * half)
    normal = np.array([d[1], -d[0]]) / (2 * half)  # right of the motion: +x, -z for this case
    corner = 0.5 * (np.asarray(start) + np.asarray(goal)) + (r - 0.5 * h_max) * normal
    return catalogue_cup((round(corner[0] / GRID) * GRID, round(corner[1] / GRID) * GRID))


@dataclass(frozen=True)
class PlaneBand:
    """Synthetic singular set: |gamma - (a ox + b oz + c)| < half_width, the paper's "plane of
    deflection"."""

    a: float  # rad/m
    b: float  # rad/m
    c: float  # rad
    half_width: float  # rad

    def __post_init__(self) -> None:
        _check("PlaneBand.half_width", self.half_width, 0.0, math.pi / 2, lo_open=True)


@dataclass(frozen=True)
class PathCase:
    """One planning problem: ends, initial tilt, tilt floor, box for the control points, cup,
    safety distance."""

    name: str
    start: tuple[float, float]
    goal: tuple[float, float]
    gamma0: float
    gamma_min: float = GAMMA_RANGE[0]
    ox_range: tuple[float, float] = OX_RANGE
    oz_range: tuple[float, float] = OZ_RANGE
    r: float = SAFETY_R
    cup: Cup | None = None
    band: PlaneBand | None = None  # None: the mechanism's singular set, given by the caller

    def __post_init__(self) -> None:
        _check("PathCase.r", self.r, 0.0, 2.0, lo_open=True)
        _check("PathCase.gamma0", self.gamma0, *GAMMA_RANGE)
        _check("PathCase.gamma_min", self.gamma_min, GAMMA_RANGE[0], self.gamma0)
        for end, pt in (("start", self.start), ("goal", self.goal)):
            _check(f"PathCase.{end}.ox", pt[0], *self.ox_range)
            _check(f"PathCase.{end}.oz", pt[1], *self.oz_range)
        if self.cup is None:
            object.__setattr__(
                self, "cup", cup_on_bisector(np.array(self.start), np.array(self.goal), self.r)
            )

    @property
    def start_xz(self) -> np.ndarray:
        return np.array(self.start, dtype=float)

    @property
    def goal_xz(self) -> np.ndarray:
        return np.array(self.goal, dtype=float)

    @property
    def lo(self) -> np.ndarray:
        return np.array([self.ox_range[0], self.oz_range[0]])

    @property
    def hi(self) -> np.ndarray:
        return np.array([self.ox_range[1], self.oz_range[1]])


@dataclass(frozen=True)
class PlannerParams:
    """Paper sec. 4c values, except where marked (ours) or (paper inconsistent, see
    docs/path_planning.md)."""

    particles: int = 40
    w: float = 0.6
    c1: float = 1.2
    c2: float = 1.2
    zeta_plus: float = (
        1.25  # paper prints 0.8, violating its own 0 < zeta- < 1 < zeta+; ours = 1 / 0.8
    )
    zeta_minus: float = 0.8  # paper prints 0.2; ours: 0.8, so one grow and one shrink cancel
    gain0: float = 1.0  # paper: initial Delta = 1
    gain_min: float = 0.25  # ours: floor, keeps the pull toward pb / gb alive
    gain_max: float = (
        1.6  # ours: Poli's order-2 stability limit, (c1+c2) Delta < 24 (1-w^2) / (7-5w)
    )
    p_c: float = 0.5
    p_m: float = 0.2
    mutation_sigma: float = 3 * MM  # ours: std of a mutated control point's displacement
    n_initial: int = 180
    n_min: int = 60
    reduce_every: int = 5  # ours: one random block deletion (eq. 16) every this many iterations
    reduce_max_block: int = 10  # ours: longest deleted block
    max_iter: int = 1000
    stall_tol: float = 1.0  # paper: best fitness changes by less than 1 (one step)
    stall_window: int = (
        50  # ours: ... over this many iterations (paper's literal 1-2 stops at once)
    )
    init_spread: float = (
        20 * MM
    )  # ours: amplitude of the random initial bulge off the straight line
    delta: float = 0.5

    def __post_init__(self) -> None:
        _check("particles", self.particles, 2, 10_000)
        _check("w", self.w, 0.0, 1.0, hi_open=True)
        _check("c1", self.c1, 0.0, 4.0)
        _check("c2", self.c2, 0.0, 4.0)
        _check("zeta_minus", self.zeta_minus, 0.0, 1.0, lo_open=True, hi_open=True)
        _check("zeta_plus", self.zeta_plus, 1.0, 10.0, lo_open=True)
        _check("gain_min", self.gain_min, 0.0, self.gain0, lo_open=True)
        _check("gain_max", self.gain_max, self.gain0, 100.0)
        _check("p_c", self.p_c, 0.0, 1.0)
        _check("p_m", self.p_m, 0.0, 1.0)
        _check("mutation_sigma", self.mutation_sigma, 0.0, 1.0)
        _check("n_initial", self.n_initial, 1, 10_000)
        _check("n_min", self.n_min, 1, self.n_initial)
        _check("reduce_every", self.reduce_every, 1, 10_000)
        _check("reduce_max_block", self.reduce_max_block, 1, 10_000)
        _check("max_iter", self.max_iter, 1, 1_000_000)
        _check("stall_tol", self.stall_tol, 0.0, 1e9)
        _check("stall_window", self.stall_window, 1, 1_000_000)
        _check("init_spread", self.init_spread, 0.0, 1.0)
        _check("delta", self.delta, 0.0, 1.0)


PAPER_START = (-140 * MM, -690 * MM)
PAPER_GOAL = (-65 * MM, -545 * MM)
PAPER_GAMMA0 = 20 * DEG

# The paper's case: its singular set is the 4-UPU model's (which never meets this workspace, see
# docs).
PAPER_CASE = PathCase("paper", PAPER_START, PAPER_GOAL, PAPER_GAMMA0)

# Second case (ours): same ends, cup and tilt, and a synthetic plane of deflection gamma_s = a ox +
# b oz + c whose face the straight path meets at gamma0 from below: gamma_s falls 12 deg from start
# to goal, crossing gamma0 + half_width 40 % of the way along, so the angle observer must lower the
# tilt along the face.
_dx, _dz = PAPER_GOAL[0] - PAPER_START[0], PAPER_GOAL[1] - PAPER_START[1]
_GRAD = -12 * DEG / math.hypot(_dx, _dz)  # rad/m along the straight path
_A, _B = _GRAD * _dx / math.hypot(_dx, _dz), _GRAD * _dz / math.hypot(_dx, _dz)
_HALF = 2 * DEG
_C = (PAPER_GAMMA0 + _HALF + 0.4 * 12 * DEG) - (_A * PAPER_START[0] + _B * PAPER_START[1])
CROSSING_CASE = PathCase(
    "crossing", PAPER_START, PAPER_GOAL, PAPER_GAMMA0, band=PlaneBand(_A, _B, _C, _HALF)
)
