"""The paper's plans (eqs. 29-37) and the corrected ones: coefficients, A_max, physical sense,
scaling."""

from __future__ import annotations

import math

import numpy as np
import pytest

from planner.paper.corrected import (
    WATER_TANK_CORNER_TIMES,
    corner_fractions,
    corrected_piecewise_unit,
    water_tank_global_unit,
)
from planner.paper.profiles import (
    EQ35_PRINTED,
    EQ36_AMAX_PRINTED,
    eq33_duration,
    eq37_acceleration,
    global_profiles,
    paper_global_unit,
    paper_piecewise_unit,
    peak_abs,
    piecewise_profile,
)

LENGTHS = (0.103, 0.014, 0.016, 0.044)
TAU = np.linspace(0.0, 1.0, 20001)


def test_eq35_coefficients_and_eq36_amax() -> None:
    a = paper_piecewise_unit().deriv(2)
    assert np.allclose(a.coeffs[1:][::-1], EQ35_PRINTED, atol=5e-4)  # printed to 3 decimals
    assert a.coeffs[0] == 0.0 and float(a(0.3)) == pytest.approx(0.0, abs=1e-12)
    assert peak_abs(paper_piecewise_unit(), 2) == pytest.approx(EQ36_AMAX_PRINTED, abs=5e-4)
    assert paper_piecewise_unit().degree == 7 and a.degree == 5  # the paper says "8 times"


def test_paper_piecewise_overshoots_and_reverses() -> None:
    p = paper_piecewise_unit()
    assert p(TAU, 1).min() < -0.08  # the velocity turns negative
    assert p(TAU).max() == pytest.approx(
        1.01176, abs=1e-4
    )  # passes the corner by 1.2 % of the segment


def test_corrected_piecewise_keeps_the_intent_without_the_flaw() -> None:
    p = corrected_piecewise_unit()
    a = p(TAU, 2)
    assert float(p(0.3, 2)) == pytest.approx(0.0, abs=1e-12) and float(p(1.0, 3)) == pytest.approx(
        0.0, abs=1e-9
    )
    assert p(TAU, 1).min() >= -1e-12 and p(TAU).max() <= 1.0 + 1e-12
    assert np.all(a[(TAU > 0) & (TAU < 0.3)] > 0) and np.all(a[(TAU > 0.3) & (TAU < 1)] < 0)
    assert peak_abs(p, 2) < peak_abs(paper_piecewise_unit(), 2)


def test_global_plan_degree_and_its_swing() -> None:
    g = paper_global_unit()
    assert g.degree == 15 and g.deriv(2).degree == 13  # "as high as 13 times"
    assert peak_abs(g, 2) > 5e4 * peak_abs(paper_piecewise_unit(), 2)  # "extremely large"
    assert g(TAU).min() < -1000.0  # and s leaves [0, 1] by thousands of path lengths


def test_corrected_global_is_monotone_and_stops_at_the_true_corners() -> None:
    g = water_tank_global_unit()
    fr = corner_fractions(LENGTHS)
    for t, f in zip(WATER_TANK_CORNER_TIMES, fr, strict=True):
        assert (
            float(g(t)) == pytest.approx(f, abs=1e-7) and abs(float(g(t, 1))) < 1e-7
        )  # float Horner, degree 15
    assert g(TAU, 1).min() > -1e-9 and peak_abs(g, 2) < 40.0


def test_eq33_and_eq37_are_the_same_scaling() -> None:
    prof = piecewise_profile(0.103, 1.39)
    assert prof.duration == pytest.approx(
        math.sqrt(peak_abs(paper_piecewise_unit(), 2) * 0.103 / 1.39)
    )
    t = np.linspace(0.0, prof.duration, 20001)
    _, _, a = prof.evaluate(t)
    assert np.max(np.abs(a)) == pytest.approx(1.39, rel=1e-6)
    assert np.allclose(eq37_acceleration(t, 1.39, prof.duration), a, atol=1.39 * 2e-4)
    s, v, _ = prof.evaluate(np.array([0.0, prof.duration]))
    assert s.tolist() == pytest.approx([0.0, 0.103]) and v.tolist() == pytest.approx(
        [0.0, 0.0], abs=1e-12
    )


def test_global_profiles_are_continuous_slices() -> None:
    profs = global_profiles(LENGTHS, 1.0, water_tank_global_unit(), WATER_TANK_CORNER_TIMES)
    assert sum(p.length for p in profs) == pytest.approx(sum(LENGTHS))
    total = eq33_duration(peak_abs(water_tank_global_unit(), 2), sum(LENGTHS), 1.0)
    assert sum(p.duration for p in profs) == pytest.approx(total)
    for p in profs:
        s, v, a = p.evaluate(np.array([0.0, p.duration]))
        assert s[-1] == pytest.approx(p.length, rel=1e-7) and np.all(np.abs(v) < 1e-8)
    assert max(p.peak_acceleration for p in profs) == pytest.approx(1.0, rel=1e-6)


def test_bad_input_names_the_parameter() -> None:
    with pytest.raises(ValueError, match="a_max"):
        eq33_duration(14.1, 0.1, 0.0)
    with pytest.raises(ValueError, match="length"):
        piecewise_profile(-1.0, 1.0)
