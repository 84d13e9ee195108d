"""Mode tables and damping estimate of the cylinder plant, each checked against an independent
computation."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.special import j1, jvp

from bench.plant.liquid import (
    CylinderModes,
    boundary_layer_damping,
    damping_ratio,
    interior_damping,
)

R, H, G, NU = 0.073, 0.10, 9.80665, 1.0e-6


def test_radial_roots_are_the_zeros_of_j1_prime() -> None:
    m = CylinderModes.build(R, H, 3)
    assert m.xi == pytest.approx([1.8412, 5.3314, 8.5363], abs=1e-4)
    assert np.all(np.abs(jvp(1, m.xi)) < 1e-12)


def test_mode_one_frequency_and_pendulum_length_of_the_bench_container() -> None:
    w1 = CylinderModes.build(R, H, 1).omega(G)[0]
    k = 1.8412 / R
    assert w1 == pytest.approx(math.sqrt(G * k * math.tanh(k * H)), rel=1e-4)
    assert w1 / (2 * math.pi) == pytest.approx(
        2.487, abs=1e-3
    )  # within 0.2 % of the paper's l_f = 0.04 m pendulum


def test_dini_series_of_x_converges_to_x_inside_the_disk() -> None:
    m = CylinderModes.build(R, H, 400)
    r = np.array([0.01, 0.03, 0.06, 0.07])
    series = m.radial(r) @ m.c * r  # sum c_m J1(k_m r), on theta = 0
    assert series == pytest.approx(r, rel=2e-4)


def test_pure_truncation_misstates_the_centre_slope_of_a_plane_and_converges_slowly() -> None:
    sums = {
        n: CylinderModes.build(R, H, n).centre_slope_of_plane() for n in (1, 2, 3, 10, 100, 10000)
    }
    assert sums[3] == pytest.approx(1.19693, abs=1e-5)  # 3-mode residual +19.7 %
    assert sums[2] == pytest.approx(0.76233, abs=1e-5)  # alternates about 1
    errs = [abs(sums[n] - 1.0) for n in (3, 10, 100, 10000)]
    assert errs == sorted(errs, reverse=True)
    assert errs[-1] < 0.005  # 10 000 modes to get within 0.5 %: ~ n**-1/2


def test_pitching_lever_equals_the_axial_series_solution_of_the_stokes_joukowski_problem() -> None:
    # Building the rotation potential with cos(j pi z / h) instead of J1(k r) gives, projected on
    # mode m, 8 h sum_{j odd} 1 / ((j pi)^2 (mu_j^2 + k^2)) = (h - (2/k) tanh(k h / 2)) / k^2, mu_j
    # = j pi / h.
    m = CylinderModes.build(R, H, 3)
    j = np.arange(1, 400001, 2, dtype=float)
    for k, lever in zip(m.k, m.lever, strict=True):
        s = 8 * H * np.sum(1.0 / ((j * np.pi) ** 2 * ((j * np.pi / H) ** 2 + k**2)))
        assert s * k**2 == pytest.approx(lever, rel=1e-6)


def _stokes_layer_damping_by_quadrature(xi: float, omega: float) -> float:
    """zeta = <dissipation> / (2 E w), dissipation (rho/2) |U|^2 sqrt(nu w/2) per unit area, unit
    rho."""
    k = xi / R
    phi0 = (
        omega / (k * math.tanh(k * H)) / math.cosh(k * H)
    )  # potential amplitude per unit wave amplitude
    jx = j1(xi)
    wall = (
        math.pi
        * R
        * phi0**2
        * quad(
            lambda z: (jx / R) ** 2 * math.cosh(k * z) ** 2 + (jx * k) ** 2 * math.sinh(k * z) ** 2,
            0,
            H,
        )[0]
    )
    bottom = (
        math.pi
        * phi0**2
        * quad(
            lambda r: ((k * jvp(1, k * r)) ** 2 + (j1(k * r) / r) ** 2) * r, 1e-12, R, limit=200
        )[0]
    )
    energy = 0.5 * G * math.pi * quad(lambda r: j1(k * r) ** 2 * r, 0, R)[0]
    dissipation = 0.5 * math.sqrt(NU * omega / 2) * (wall + bottom)
    return dissipation / (2 * energy * omega)


def test_boundary_layer_formula_equals_the_integrated_stokes_layer_dissipation() -> None:
    m = CylinderModes.build(R, H, 3)
    w = m.omega(G)
    zeta = boundary_layer_damping(m.xi, R, H, w, NU)
    for i in range(3):
        assert zeta[i] == pytest.approx(
            _stokes_layer_damping_by_quadrature(m.xi[i], w[i]), rel=1e-8
        )


def test_damping_numbers_for_water_in_the_bench_container() -> None:
    m = CylinderModes.build(R, H, 3)
    w = m.omega(G)
    assert boundary_layer_damping(m.xi, R, H, w, NU)[0] == pytest.approx(2.229e-3, rel=1e-3)
    assert interior_damping(m.k, w, NU)[0] == pytest.approx(8.14e-5, rel=1e-3)
    assert damping_ratio(m.xi, R, H, w, NU)[0] == pytest.approx(2.310e-3, rel=1e-3)
    # boundary layers scale as nu^1/2: four times the viscosity, twice the wall damping
    assert boundary_layer_damping(m.xi, R, H, w, 4 * NU) == pytest.approx(
        2 * boundary_layer_damping(m.xi, R, H, w, NU)
    )


@pytest.mark.parametrize(
    ("kw", "match"),
    [({"radius": 0.0}, "radius"), ({"depth": -1.0}, "depth"), ({"n": 0}, "n_modes")],
)
def test_bad_geometry_is_refused_with_its_name_and_range(kw: dict, match: str) -> None:
    args = {"radius": R, "depth": H, "n": 3} | kw
    with pytest.raises(ValueError, match=match):
        CylinderModes.build(args["radius"], args["depth"], args["n"])
