"""Free and forced dynamics of the multi-mode plant: frequency, damping, statics, g_eff,
exactness, energy."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from bench.plant.liquid import G0, CylinderModes, LiquidModel, MultiModeSlosh, damping_ratio

R, H, DT = 0.073, 0.10, 1e-3
ZERO = (0.0, 0.0, 0.0)


def _free_decay(plant: MultiModeSlosh, seconds: float, g: float = G0) -> np.ndarray:
    """Mode-1 cos amplitude sampled every step after a 1 mm initial displacement of mode 1 alone."""
    a = np.zeros((2, plant.modes.n))
    a[0, 0] = 1e-3
    plant.set_modal_state(a, np.zeros_like(a))
    out = np.empty(int(round(seconds / DT)))
    for i in range(out.size):
        plant.step(DT, (0.0, 0.0, g), ZERO, ZERO)
        out[i] = plant.amplitudes[0, 0]
    return out


def _period(x: np.ndarray) -> float:
    i = np.nonzero((x[:-1] < 0) & (x[1:] >= 0))[0]
    t = (i + x[i] / (x[i] - x[i + 1])) * DT  # upward zero crossings, linear interpolation
    return float(np.mean(np.diff(t)))


def test_plant_satisfies_the_liquid_model_protocol() -> None:
    assert isinstance(MultiModeSlosh(), LiquidModel)


def test_mode_one_free_oscillation_has_the_potential_flow_frequency() -> None:
    w_theory = np.sqrt(G0 * (1.8412 / R) * np.tanh(1.8412 * H / R))
    w = 2 * np.pi / _period(_free_decay(MultiModeSlosh(R, H), 6.0))
    assert w == pytest.approx(w_theory, rel=1e-3)
    assert w == pytest.approx(15.626, abs=2e-3)


def test_free_decay_damping_matches_the_boundary_layer_estimate() -> None:
    plant = MultiModeSlosh(R, H)
    x = _free_decay(plant, 30.0)
    i = np.nonzero((x[1:-1] > x[:-2]) & (x[1:-1] >= x[2:]))[0] + 1
    y0, y1, y2 = np.log(x[i - 1]), np.log(x[i]), np.log(x[i + 1])
    peak = y1 - 0.25 * (y2 - y0) ** 2 / (y2 - 2 * y1 + y0)  # parabolic peak of log amplitude
    t = (i + 0.5 * (y0 - y2) / (y0 - 2 * y1 + y2)) * DT
    sigma = -np.polyfit(t, peak, 1)[0]
    m = CylinderModes.build(R, H, 1)
    zeta_est = damping_ratio(m.xi, R, H, m.omega(G0), 1.0e-6)[0]
    assert sigma / m.omega(G0)[0] == pytest.approx(zeta_est, rel=0.01)
    assert zeta_est == pytest.approx(2.31e-3, rel=2e-3)


def test_free_decay_energy_never_increases() -> None:
    plant = MultiModeSlosh(R, H, 3)
    plant.set_modal_state([[1e-3, -5e-4, 2e-4], [3e-4, 0, 1e-4]], [[0, 0.01, 0], [0, 0, -0.02]])
    e = []
    for _ in range(3000):
        plant.step(DT, (0.0, 0.0, G0), ZERO, ZERO)
        e.append(plant.energy())
    e = np.array(e)
    assert np.all(np.diff(e) <= 1e-15 * e[0])
    assert e[-1] < 0.99 * e[0]


def test_vertical_acceleration_scales_the_frequency_as_sqrt_g_eff() -> None:
    base = _period(_free_decay(MultiModeSlosh(R, H), 4.0))
    for g_eff in (G0 - 1.3, G0 + 1.3, 2 * G0):
        ratio = base / _period(_free_decay(MultiModeSlosh(R, H), 4.0, g=g_eff))
        assert ratio == pytest.approx(np.sqrt(g_eff / G0), rel=1e-4)


@pytest.mark.parametrize("a", [1.39, -0.5])
def test_constant_lateral_acceleration_settles_to_slope_a_over_g(a: float) -> None:
    # heavy damping (glycerine-like) so that 10 s at 1 kHz settles; statics do not depend on damping
    plant = MultiModeSlosh(R, H, 3, damping_ratio=0.2)
    for _ in range(10000):
        plant.step(DT, (a, 0.0, G0), ZERO, ZERO)
    sx, sy = plant.surface_slope()
    assert sx == pytest.approx(-a / G0, rel=5e-3)  # liquid piles up at the back: slope -a/g
    assert abs(sy) < 1e-15
    x = np.array([[0.06, 0.0], [-0.03, 0.02], [0.0, 0.07]])
    assert plant.elevation(x) == pytest.approx(-a / G0 * x[:, 0], rel=5e-3, abs=1e-12)  # a plane


def test_three_mode_truncation_without_static_correction_overstates_the_centre_slope() -> None:
    # the exact step settles in one long step (e^{s dt} ~ 0)
    for n, centre, sensor in ((3, 1.196929, 1.030097), (2000, 0.992095, 1.0)):
        # modes above ~300 are viscously overdamped by the estimate: give all one damping ratio
        plant = MultiModeSlosh(R, H, n, static_correction=False, damping_ratio=0.5)
        plant.step(1e5, (1.0, 0.0, G0), ZERO, ZERO)
        assert -plant.surface_slope()[0] * G0 == pytest.approx(centre, rel=1e-4)
        assert -plant.elevation([[0.06, 0.0]])[0] * G0 / 0.06 == pytest.approx(
            sensor, rel=1e-4, abs=1e-4
        )
    corrected = MultiModeSlosh(R, H, 3)
    corrected.step(1e5, (1.0, 0.0, G0), ZERO, ZERO)
    assert -corrected.surface_slope()[0] * G0 == pytest.approx(1.0, rel=1e-12)


def _reference_ode(plant: MultiModeSlosh, inputs: list[tuple[float, tuple, tuple]]) -> np.ndarray:
    """The same modal ODE, written out again and integrated by DOP853 interval by interval."""
    m = plant.modes
    y = np.concatenate([plant.amplitudes.ravel(), plant.rates.ravel()])
    for dt, f, al in inputs:
        w = m.omega(f[2])
        zeta = damping_ratio(m.xi, m.radius, m.depth, w, plant.nu)
        force = np.stack(
            [-m.c * m.lam * (f[0] + m.lever * al[1]), -m.c * m.lam * (f[1] - m.lever * al[0])]
        ).ravel()
        w2, c2 = np.tile(w**2, 2), np.tile(2 * zeta * w, 2)

        def rhs(_t: float, s: np.ndarray, w2=w2, c2=c2, force=force) -> np.ndarray:
            a, v = np.split(s, 2)
            return np.concatenate([v, force - c2 * v - w2 * a])

        y = solve_ivp(rhs, (0.0, dt), y, method="DOP853", rtol=1e-12, atol=1e-16).y[:, -1]
    return y


def test_exact_step_equals_dop853_of_the_same_ode() -> None:
    rng = np.random.default_rng(7)
    plant = MultiModeSlosh(R, H, 3, g_rtol=0.0)
    inputs = [
        (
            0.004,
            (rng.normal(0, 1.5), rng.normal(0, 0.5), G0 + rng.normal(0, 1.3)),
            (rng.normal(0, 2.0), rng.normal(0, 2.0), 0.0),
        )
        for _ in range(100)
    ]
    ref = _reference_ode(plant, inputs)
    for dt, f, al in inputs:
        plant.step(dt, f, ZERO, al)
    got = np.concatenate([plant.amplitudes.ravel(), plant.rates.ravel()])
    assert np.max(np.abs(got - ref)) < 1e-9 * np.max(np.abs(ref))


def test_held_g_eff_within_tolerance_keeps_the_frequency_within_half_the_tolerance() -> None:
    g = G0 * (1 + 0.9e-4)  # inside the default g_rtol = 1e-4: the discretisation is reused
    plant = MultiModeSlosh(R, H)
    ratio = _period(_free_decay(plant, 4.0)) / _period(_free_decay(MultiModeSlosh(R, H), 4.0, g=g))
    assert abs(ratio - 1) < 1e-4 / 2 + 1e-6


def test_mean_elevation_is_zero_volume_is_conserved() -> None:
    plant = MultiModeSlosh(R, H, 3)
    for i in range(400):  # arbitrary forced motion, tilt acceleration and spin included
        plant.step(
            DT,
            (np.sin(i / 30), 0.4 * np.cos(i / 17), G0 + 0.8 * np.sin(i / 50)),
            (0, 0, 0.3),
            (0.5 * np.cos(i / 20), 0.2, 0.0),
        )
    xg, wg = np.polynomial.legendre.leggauss(64)
    r = 0.5 * R * (xg + 1)
    th = np.linspace(0, 2 * np.pi, 128, endpoint=False)
    rr, tt = np.meshgrid(r, th, indexing="ij")
    eta = plant.elevation(np.stack([rr * np.cos(tt), rr * np.sin(tt)], axis=-1))
    area_w = (0.5 * R * wg * r)[:, None] * (2 * np.pi / th.size)
    mean = np.sum(eta * area_w) / (np.pi * R**2)
    rms = np.sqrt(np.sum(eta**2 * area_w) / (np.pi * R**2))
    assert rms > 1e-4
    assert abs(mean) < 1e-12 * rms


def test_overdamped_high_modes_are_refused_by_name() -> None:
    with pytest.raises(ValueError, match="n_modes = 1000: mode 314"):
        MultiModeSlosh(R, H, 1000)
