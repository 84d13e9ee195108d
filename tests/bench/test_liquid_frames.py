"""Frames and inputs of the plant: tilt relative to gravity, spin about the axis, bottom
pressure, bad input."""

from __future__ import annotations

import math

import numpy as np
import pytest

from bench.plant.liquid import G0, MultiModeSlosh, container_inputs

R, H, DT = 0.073, 0.10, 1e-3
ZERO = (0.0, 0.0, 0.0)


def _rot_y(t: float) -> np.ndarray:
    return np.array([[math.cos(t), 0, math.sin(t)], [0, 1, 0], [-math.sin(t), 0, math.cos(t)]])


def _rot_z(t: float) -> np.ndarray:
    return np.array([[math.cos(t), -math.sin(t), 0], [math.sin(t), math.cos(t), 0], [0, 0, 1]])


def test_container_inputs_of_an_upright_and_a_tilted_container_at_rest() -> None:
    f, w, a = container_inputs(ZERO, np.eye(3), ZERO, ZERO)
    assert f == pytest.approx([0, 0, G0]) and not w.any() and not a.any()
    f, w, _ = container_inputs(ZERO, _rot_y(0.1), (0, 0.2, 0), ZERO)
    assert f == pytest.approx([-G0 * math.sin(0.1), 0, G0 * math.cos(0.1)])
    assert w == pytest.approx([0, 0.2, 0])


def test_slowly_tilted_container_keeps_the_surface_level_in_the_world() -> None:
    plant = MultiModeSlosh(R, H, 3, damping_ratio=0.3)
    n, final = 6000, 0.05
    for i in range(
        n
    ):  # smooth tilt about y through the bottom centre (the origin does not accelerate)
        s = min(1.0, (i + 0.5) * DT / 4.0)
        th = final * (10 * s**3 - 15 * s**4 + 6 * s**5)
        thd = final * (30 * s**2 - 60 * s**3 + 30 * s**4) / 4.0 if s < 1 else 0.0
        thdd = final * (60 * s - 180 * s**2 + 120 * s**3) / 16.0 if s < 1 else 0.0
        f, w, a = container_inputs(ZERO, _rot_y(th), (0, thd, 0), (0, thdd, 0))
        plant.step(DT, f, w, a)
    assert plant.surface_slope()[0] == pytest.approx(
        math.tan(final), rel=1e-3
    )  # level in the world


def test_spin_about_the_axis_leaves_the_liquid_where_it_was_in_the_world() -> None:
    still, spun = MultiModeSlosh(R, H), MultiModeSlosh(R, H)
    a0 = np.zeros((2, 3))
    a0[0, 0] = 2e-3
    for p in (still, spun):
        p.set_modal_state(a0, np.zeros_like(a0))
    psi = 0.0
    for _ in range(500):  # a quarter turn in 0.5 s
        still.step(DT, (0, 0, G0), ZERO, ZERO)
        spun.step(DT, (0, 0, G0), (0, 0, math.pi), ZERO)
        psi += math.pi * DT
    sx, sy = still.surface_slope()
    expect = _rot_z(-psi)[:2, :2] @ [sx, sy]
    assert spun.surface_slope() == pytest.approx(expect, abs=1e-15)
    assert spun.elevation([[0.0, -0.05]])[0] == pytest.approx(
        still.elevation([[0.05, 0.0]])[0], rel=1e-12
    )


def test_spinning_container_under_a_world_fixed_lateral_force_settles_to_the_world_plane() -> None:
    plant, a, wz = MultiModeSlosh(R, H, 3, damping_ratio=0.3), 1.0, 0.5
    for i in range(8000):
        psi_mid = wz * (i + 0.5) * DT
        f = _rot_z(psi_mid).T @ [
            a,
            0.0,
            G0,
        ]  # the container-frame view of a world-fixed specific force
        plant.step(DT, f, (0, 0, wz), ZERO)
    psi = wz * 8000 * DT
    assert plant.surface_slope() == pytest.approx(_rot_z(-psi)[:2, :2] @ [-a / G0, 0.0], abs=1e-6)


def test_bottom_pressure_is_hydrostatic_for_a_static_tilted_surface() -> None:
    plant = MultiModeSlosh(R, H)
    plant.step(1e5, (1.2, -0.4, G0 + 1.3), ZERO, ZERO)
    pts = np.array([[0.06, 0.0], [-0.06, 0.0], [0.01, 0.05]])
    expect = plant.density * (G0 + 1.3) * (H + plant.elevation(pts))
    assert plant.bottom_pressure(pts) == pytest.approx(expect, rel=1e-12)


def test_bottom_pressure_sees_free_sloshing_attenuated_by_sech_kh() -> None:
    plant = MultiModeSlosh(R, H)
    a0 = np.zeros((2, 3))
    a0[0] = [2e-3, 1e-3, 5e-4]
    plant.set_modal_state(a0, np.zeros_like(a0))
    plant.step(0.0123, (0, 0, G0), ZERO, ZERO)
    pts = np.array([[0.06, 0.0]])
    head = plant.bottom_pressure(pts)[0] / (plant.density * G0) - H
    m = plant.modes
    expect = np.sum(plant.amplitudes[0] * m.sech * m.radial(np.array([0.06]))[0] * 0.06)
    assert head == pytest.approx(expect, rel=1e-12)
    assert m.sech[0] == pytest.approx(0.1595, abs=1e-4)  # mode 1 reaches the bottom at 16 %


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda p: p.step(0.0, (0, 0, G0), ZERO, ZERO), "dt"),
        (lambda p: p.step(math.nan, (0, 0, G0), ZERO, ZERO), "dt"),
        (lambda p: p.step(DT, (0, 0, 0.0), ZERO, ZERO), r"specific_force\[2\]"),
        (lambda p: p.step(DT, (math.nan, 0, G0), ZERO, ZERO), "finite"),
        (lambda p: p.step(DT, (0, 0, G0), ZERO, (math.inf, 0, 0)), "finite"),
        (lambda p: p.elevation([[0.08, 0.0]]), "radius"),
        (lambda p: p.elevation([0.0, 0.0, 0.0]), "shape"),
        (lambda p: p.set_modal_state(np.zeros(3), np.zeros(3)), "shape"),
    ],
)
def test_bad_input_is_refused_with_its_name(call, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        call(MultiModeSlosh(R, H))


@pytest.mark.parametrize(
    ("kw", "match"),
    [
        ({"nu": 0.0}, "nu"),
        ({"density": -1.0}, "density"),
        ({"damping_ratio": 1.0}, "damping_ratio"),
        ({"n_tail": -1}, "n_tail"),
        ({"g_rtol": 0.5}, "g_rtol"),
    ],
)
def test_bad_parameters_are_refused_with_their_range(kw: dict, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        MultiModeSlosh(R, H, **kw)
