"""The water container: defaults, validation, first sloshing mode, masses, inertia and frames."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from scipy.special import jnp_zeros

from robots.tank.container import DEFAULT_CONTAINER, XI_11, ContainerGeometry

C = DEFAULT_CONTAINER


def test_defaults():
    assert (C.inner_radius, C.inner_height, C.wall_thickness, C.fill_depth, C.sensor_spacing) == (
        0.073,
        0.20,
        0.003,
        0.100,
        0.12,
    )
    assert C.wall_density == 1190.0


def test_xi_is_the_first_zero_of_j1_prime():
    assert XI_11 == pytest.approx(jnp_zeros(1, 1)[0], abs=1e-12)


def test_first_mode_matches_the_brief_formula_and_the_paper_pendulum():
    w = C.first_mode_omega()
    k = 1.8412 / C.inner_radius
    assert w == pytest.approx(math.sqrt(9.80665 * k * math.tanh(k * C.fill_depth)), rel=1e-4)
    assert w / (2 * math.pi) == pytest.approx(2.487, abs=0.0005)
    w_paper = math.sqrt(9.81 / 0.04)  # sec. 5.1: l_f = 0.04 m
    assert abs(w / w_paper - 1) < 0.005


def test_first_mode_limits_deep_and_shallow():
    deep = dataclasses.replace(
        C, fill_depth=0.19, inner_height=0.20, inner_radius=0.03, sensor_spacing=0.05
    )
    assert deep.first_mode_omega() == pytest.approx(math.sqrt(9.80665 * XI_11 / 0.03), rel=1e-6)
    shallow = dataclasses.replace(C, fill_depth=0.001)  # long waves: w = k sqrt(g h)
    assert shallow.first_mode_omega() == pytest.approx(
        XI_11 / C.inner_radius * math.sqrt(9.80665 * 0.001), rel=1e-3
    )


def test_equivalent_pendulum_length_is_g_over_w_squared_for_any_g():
    for g in (9.81, 9.80665, 1.62):
        assert C.equivalent_pendulum_length() == pytest.approx(
            g / C.first_mode_omega(g) ** 2, rel=1e-12
        )
    assert C.equivalent_pendulum_length() == pytest.approx(0.0402, abs=5e-5)


def test_masses():
    assert C.water_mass == pytest.approx(998.2 * math.pi * 0.073**2 * 0.100, rel=1e-12)
    assert C.water_mass == pytest.approx(1.671, abs=0.001)
    assert C.wall_mass == pytest.approx(1190 * math.pi * (0.076**2 - 0.073**2) * 0.20, rel=1e-12)
    assert C.bottom_mass == pytest.approx(1190 * math.pi * 0.076**2 * 0.003, rel=1e-12)
    assert C.total_mass == pytest.approx(C.water_mass + C.wall_mass + C.bottom_mass, rel=1e-12)
    assert C.total_mass < 5.0  # within the UR5e payload


def test_mass_properties_agree_with_moments_taken_about_the_origin():
    mass, com, inertia = C.mass_properties()
    assert mass == pytest.approx(C.total_mass, rel=1e-12)
    assert com[0] == com[1] == 0.0 and 0.0 < com[2] < C.fill_depth
    # independent route: second moments about the container origin, then Steiner back to the centre
    # of mass
    t, ri, ro = C.wall_thickness, C.inner_radius, C.outer_radius
    parts = [
        (C.bottom_mass, 0.0, ro, -t, 0.0),
        (C.wall_mass, ri, ro, 0.0, C.inner_height),
        (C.water_mass, 0.0, ri, 0.0, C.fill_depth),
    ]
    ixx_o = sum(
        m * (ra**2 + rb**2) / 4 + m * (z1**2 + z1 * z0 + z0**2) / 3 for m, ra, rb, z0, z1 in parts
    )
    izz = sum(m * (ra**2 + rb**2) / 2 for m, ra, rb, _, _ in parts)
    np.testing.assert_allclose(
        np.diag(inertia), [ixx_o - mass * com[2] ** 2] * 2 + [izz], rtol=1e-12
    )
    ev = np.linalg.eigvalsh(inertia)
    assert ev.min() > 0 and ev[0] + ev[1] >= ev[2]


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("inner_radius", 0.0),
        ("inner_radius", float("nan")),
        ("inner_height", -0.1),
        ("wall_thickness", 0.0),
        ("wall_thickness", 0.08),
        ("fill_depth", 0.0),
        ("fill_depth", 0.20),
        ("sensor_spacing", 0.0),
        ("sensor_spacing", 0.146),
        ("wall_density", 0.0),
        ("liquid_density", -1.0),
    ],
)
def test_validation_names_the_field_and_range(field, value):
    with pytest.raises(ValueError, match=rf"ContainerGeometry\.{field} = .*must be"):
        dataclasses.replace(C, **{field: value})


def test_frames():
    np.testing.assert_array_equal(C.flange_to_container()[:3, 3], [0.0, 0.0, 0.003])
    np.testing.assert_array_equal(C.flange_to_container()[:3, :3], np.eye(3))
    np.testing.assert_array_equal(C.container_to_sensor(1)[:3, 3], [-0.06, 0.0, 0.0])
    np.testing.assert_array_equal(C.container_to_sensor(2)[:3, 3], [0.06, 0.0, 0.0])
    with pytest.raises(ValueError, match="1 or 2"):
        C.container_to_sensor(0)


def test_is_frozen():
    with pytest.raises(dataclasses.FrozenInstanceError):
        C.fill_depth = 0.05  # type: ignore[misc]
    assert ContainerGeometry() == C


def test_replication_entries_agree_with_the_paper_pendulum():
    from bench.replication.checks.container import entries

    got = {e.id: e for e in entries()}
    assert set(got) == {"sec5.1.pendulum_frequency", "sec5.1.equivalent_pendulum_length"}
    assert got["sec5.1.pendulum_frequency"].paper_value == pytest.approx(math.sqrt(9.81 / 0.04))
    assert got["sec5.1.pendulum_frequency"].computed_value == pytest.approx(C.first_mode_omega())
    assert all(e.agrees for e in got.values())
