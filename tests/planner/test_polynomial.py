"""The general polynomial solver: exact rational solutions, minimal degree, the float fallback's
warning."""

from __future__ import annotations

import warnings
from fractions import Fraction

import numpy as np
import pytest

from planner.profiles.polynomial import IllConditionedWarning, con, monomial_condition, solve


def test_quintic_rest_to_rest_is_exact() -> None:
    p = solve(
        [
            con("s", 0, 0),
            con("v", 0, 0),
            con("a", 0, 0),
            con("s", 1, 1),
            con("v", 1, 0),
            con("a", 1, 0),
        ]
    )
    assert p.exact == (0, 0, 0, 10, -15, 6)
    assert all(isinstance(c, Fraction) for c in p.exact)


def test_degree_is_minimal_when_constraints_allow_less() -> None:
    """Three values on a line: the unique quadratic through them is a line."""
    p = solve([con("s", 0, 1), con("s", "1/2", 2), con("s", 1, 3)])
    assert p.degree == 1 and p.exact == (1, 2)


def test_every_constraint_is_met_exactly() -> None:
    cs = [
        con("s", 0, 0),
        con("v", 0, 0),
        con("a", 0, 0),
        con("a", 0.3, 0),
        con("s", 1, 1),
        con("v", 1, 0),
        con("a", 1, 0),
        con("j", 1, 0),
    ]
    p = solve(cs)
    for c in cs:
        d = p.exact
        val = sum(
            d[i]
            * Fraction(np.prod(range(i - c.order + 1, i + 1)) if c.order else 1)
            * c.time ** (i - c.order)
            for i in range(c.order, len(d))
        )
        assert val == c.value


def test_singular_square_system_falls_back_to_the_lowest_consistent_degree() -> None:
    """s(0) = 0, v(1/2) = 1, s(1) = 1: the quadratic system is singular (v(1/2) = s(1) - s(0) for
    any quadratic) but consistent, and the line s = t meets it uniquely."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        p = solve([con("s", 0, 0), con("v", "1/2", 1), con("s", 1, 1)])
    assert p.exact == (0, 1)


def test_inconsistent_square_system_goes_up_a_degree() -> None:
    """s(0) = 0, v(1/2) = 0, s(1) = 1: no quadratic (v(1/2) would be 1); a cubic does, but not
    uniquely."""
    with pytest.warns(UserWarning, match="unique"):
        p = solve([con("s", 0, 0), con("v", "1/2", 0), con("s", 1, 1)])
    assert p.degree == 3
    assert p(np.array([0.0, 1.0])).tolist() == [0.0, 1.0] and abs(float(p(0.5, 1))) < 1e-15


def test_inconsistent_constraints_raise() -> None:
    with pytest.raises(ValueError, match="no polynomial"):
        solve([con("s", 0, 0), con("s", 0, 1)], extra_degree=2)


def test_float_solver_matches_exact_and_warns_when_ill_conditioned() -> None:
    cs = [
        con("s", 0, 0),
        con("v", 0, 0),
        con("a", 0, 0),
        con("s", 1, 1),
        con("v", 1, 0),
        con("a", 1, 0),
    ]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        f = solve(cs, method="float")
    assert np.allclose(f.coeffs, solve(cs).coeffs, atol=1e-10)
    crowded = [
        con("s", t, t**2) for t in np.linspace(0.0, 1.0, 45)
    ]  # a parabola sampled at 45 points
    with pytest.warns(IllConditionedWarning):
        solve(crowded, method="float")
    assert monomial_condition(crowded[:12]) > 1e8


def test_bad_kind_names_itself() -> None:
    with pytest.raises(ValueError, match="kind"):
        con("x", 0, 0)
    with pytest.raises(ValueError, match="order"):
        con(9, 0, 0)
