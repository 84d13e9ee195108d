"""Formula 38 as printed, and what it measures on the independent plant."""

from __future__ import annotations

import math

import numpy as np
import pytest

from bench.estimates.formula38 import (
    mode1_shape_factor,
    phi_formula38,
    phi_mode1_corrected,
    phi_two_point,
)
from bench.plant.level_sensors import LevelSensorPair, LevelSensorSpec
from bench.plant.liquid import G0, MultiModeSlosh
from bench.replication.checks import formula38 as check

R, H, BP = 0.073, 0.10, 0.12
IDEAL = LevelSensorSpec(noise_std=0.0, resolution=0.0)
ZERO = (0.0, 0.0, 0.0)


def test_formula38_is_the_printed_expression() -> None:
    assert phi_formula38(0.100, 0.106, 0.12) == pytest.approx(math.atan(0.006 / 0.06))
    assert phi_two_point(0.100, 0.106, 0.12) == pytest.approx(math.atan(0.006 / 0.12))
    assert phi_formula38([0.1, 0.1], [0.1, 0.09], 0.12) == pytest.approx([0.0, math.atan(-1 / 6)])


def test_on_a_plane_formula38_doubles_the_slope_and_the_two_point_angle_is_exact() -> None:
    for a in (0.3, -1.2):
        plant = MultiModeSlosh(R, H)
        plant.step(1e5, (a, 0.0, G0), ZERO, ZERO)
        dp1, dp2 = LevelSensorPair(plant, H, BP, IDEAL).sample(0.0).levels
        slope = plant.surface_slope()[0]
        assert slope == pytest.approx(-a / G0, rel=1e-12)
        assert math.tan(phi_formula38(dp1, dp2, BP)) == pytest.approx(2 * slope, rel=1e-12)
        assert phi_two_point(dp1, dp2, BP) == pytest.approx(math.atan(slope), rel=1e-12)
        # a mode-1 correction is wrong here: it over-reads a quasi-static tilt by 1/0.7398
        assert math.tan(phi_mode1_corrected(dp1, dp2, BP, R)) / slope == pytest.approx(
            1 / 0.739788, rel=1e-5
        )


def test_mode1_shape_factor_and_its_correction_on_free_mode1_sloshing() -> None:
    assert mode1_shape_factor(0.06, 0.073) == pytest.approx(0.739788, abs=1e-6)
    plant = MultiModeSlosh(R, H)
    plant.set_modal_state([[2e-3, 0, 0], [0, 0, 0]], np.zeros((2, 3)))
    pair = LevelSensorPair(plant, H, BP, IDEAL)
    for _ in range(7):
        plant.step(0.037, (0.0, 0.0, G0), ZERO, ZERO)
        dp1, dp2 = pair.sample(plant.time).levels
        s = plant.surface_slope()[0]
        assert ((dp2 - dp1) / BP) / s == pytest.approx(0.739788, rel=1e-6)
        assert math.tan(phi_formula38(dp1, dp2, BP)) / s == pytest.approx(2 * 0.739788, rel=1e-6)
        assert math.tan(phi_mode1_corrected(dp1, dp2, BP, R)) == pytest.approx(s, rel=1e-9)


def test_on_the_papers_segment1_the_sensors_see_mostly_mode1_and_phi38_overstates_by_half() -> None:
    run = check.segment1_run(seconds=3.0)
    share = np.max(np.abs(run["two_point"] - run["mode1"])) / np.max(np.abs(run["two_point"]))
    assert 0.005 < share < 0.05  # modes 2-3 and the quasi-static rest are a few % at r = 0.06 m
    ratio = np.max(np.abs(np.tan(run["phi38"]))) / np.max(np.abs(run["true"]))
    assert 1.4 < ratio < 1.7  # between the mode-1 factor 1.48 and the plane factor 2


def test_replication_entries_state_what_formula38_measures() -> None:
    by_id = {e.id: e for e in check.entries()}
    assert by_id["eq38.factor_vs_true_slope"].computed_value == pytest.approx(2.0, rel=1e-9)
    assert by_id["eq38.factor_vs_true_slope"].agrees is False
    assert by_id["eq38.factor_vs_true_slope_mode1"].computed_value == pytest.approx(
        1.47958, rel=1e-5
    )
    assert by_id["eq38.mode1_shape_factor"].agrees is None
    assert by_id["eq38.bottom_pressure_mode1_gain"].computed_value == pytest.approx(
        0.1595, abs=1e-4
    )


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda: phi_formula38(0.1, 0.1, 0.0), "Bp"),
        (lambda: phi_two_point(0.1, 0.1, -1.0), "Bp"),
        (lambda: mode1_shape_factor(0.08, 0.073), "r = "),
        (lambda: phi_mode1_corrected(0.1, 0.1, 0.2, 0.073), "r = "),
    ],
)
def test_bad_geometry_is_refused(call, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        call()
