"""The paper's search method: the largest segment acceleration that keeps the slosh below
phi_max."""

from __future__ import annotations

import pytest

from planner.paper.profiles import piecewise_profile
from planner.paper.search import search_path, search_segment
from planner.slosh.params import paper_params
from planner.slosh.path import path_response, segment_response

P = paper_params()
LENGTHS = (0.103, 0.014, 0.016, 0.044)
ANGLES = (1.221, 1.954, 0.139, 0.872)


def test_search_finds_the_boundary() -> None:
    c = search_segment(P, piecewise_profile, 0.103, 1.221, 0.08, 0.08, rel_tol=1e-4)
    assert c.feasible and c.run.peak <= 0.08 and c.run.residual <= 0.08
    above = segment_response(P, piecewise_profile(0.103, c.a_max * 1.001), 1.221)
    assert max(above.peak, above.residual) > 0.08  # a hair faster breaks the limit


def test_path_search_carries_the_state_and_respects_limits() -> None:
    r = search_path(P, piecewise_profile, LENGTHS, ANGLES, 0.08, phi_res=0.05)
    assert r.feasible
    run = path_response(P, r.profiles, ANGLES, tail=1.0)
    assert run.peak_motion <= 0.08 + 1e-9 and run.residual <= 0.05 + 1e-9
    fresh = search_segment(P, piecewise_profile, LENGTHS[1], ANGLES[1], 0.08, 0.08)
    assert fresh.a_max != pytest.approx(
        r.a_max[1], rel=1e-2
    )  # the carried slosh changes the answer


def test_horizontal_segments_must_be_slower() -> None:
    """The slosh sees a cos(theta_a): the same segment horizontal allows less acceleration than
    at 70 deg."""
    steep = search_segment(P, piecewise_profile, 0.05, 1.221, 0.08, 0.08)
    flat = search_segment(P, piecewise_profile, 0.05, 0.0, 0.08, 0.08)
    assert flat.a_max < 0.6 * steep.a_max


def test_bad_limits_name_themselves() -> None:
    with pytest.raises(ValueError, match="phi_max"):
        search_segment(P, piecewise_profile, 0.1, 0.0, -0.1, 0.1)
