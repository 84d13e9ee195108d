"""The plant's two damping laws: the empirical one is Stephens et al.'s value, measured in a free
decay."""

from __future__ import annotations

from dataclasses import fields

import numpy as np
import pytest

import scenarios
from bench.plant.liquid import DAMPING_LAWS, G0, MultiModeSlosh, empirical_damping
from planner.slosh.params import cylinder_zeta
from scenarios import ScenarioError
from scenarios.loader import SHIPPED
from scenarios.sections.liquid import Liquid

R, H, DT = 0.073, 0.100, 1e-3
ZERO = (0.0, 0.0, 0.0)
WATER = (SHIPPED / "water_tank.toml").read_text()


def _decay_zeta(plant: MultiModeSlosh, seconds: float) -> float:
    """sigma / w from the log of the mode-1 amplitude envelope of a free decay."""
    a = np.zeros((2, plant.modes.n))
    a[0, 0] = 1e-3
    plant.set_modal_state(a, np.zeros_like(a))
    t, env = [], []
    for k in range(int(seconds / DT)):
        plant.step(DT, (0.0, 0.0, G0), ZERO, ZERO)
        if k % 50 == 0:
            amp, rate = plant.amplitudes[0, 0], plant.rates[0, 0]
            t.append((k + 1) * DT)
            env.append(np.hypot(amp, rate / plant.omegas[0]))
    sigma = -np.polyfit(t, np.log(env), 1)[0]
    return float(sigma / plant.omegas[0])


def test_empirical_law_is_stephens_value_for_the_tank() -> None:
    # the replication entry sec5_1.cylinder_zeta: 3.35e-3 at the paper's nu (water at 20 C)
    assert empirical_damping(R, 1.0067e-6, G0) == pytest.approx(3.35e-3, rel=1e-3)
    assert empirical_damping(R, 1.0e-6, G0) == pytest.approx(
        cylinder_zeta(R, 1.0e-6, G0), rel=1e-12
    )


def test_free_decay_of_mode_1_follows_the_chosen_law() -> None:
    emp = _decay_zeta(MultiModeSlosh(R, H, 1, damping="empirical"), 20.0)
    bl = _decay_zeta(MultiModeSlosh(R, H, 1, damping="boundary_layer"), 20.0)
    assert emp == pytest.approx(3.34e-3, rel=2e-3)  # nu = 1.0e-6, the plant's default
    assert bl == pytest.approx(2.31e-3, rel=3e-3)


def test_empirical_keeps_the_theory_s_mode_ratios() -> None:
    emp, bl = MultiModeSlosh(R, H, 3, damping="empirical"), MultiModeSlosh(R, H, 3)
    emp.step(DT, (0.0, 0.0, G0), ZERO, ZERO)
    bl.step(DT, (0.0, 0.0, G0), ZERO, ZERO)
    ratio = emp.damping_ratios / bl.damping_ratios
    assert np.allclose(ratio, ratio[0], rtol=1e-12)
    assert ratio[0] == pytest.approx(3.35e-3 / 2.31e-3, rel=5e-3)


def test_unknown_law_is_refused_by_plant_and_scenario() -> None:
    with pytest.raises(
        ValueError, match="damping = 'stokes': must be one of boundary_layer, empirical"
    ):
        MultiModeSlosh(R, H, damping="stokes")
    text = WATER + '\n[liquid]\ndamping = "stokes"\n'
    with pytest.raises(
        ScenarioError, match=r"liquid.damping = 'stokes': must be one of boundary_layer, empirical"
    ):
        scenarios.loads(text, "water_tank.toml")


def test_scenario_choices_are_the_plant_s_laws_and_default_is_empirical() -> None:
    assert Liquid().damping == "empirical"
    sc = scenarios.loads(WATER, "water_tank.toml")
    assert sc.liquid.damping == "empirical"
    meta = {f.name: f.metadata for f in fields(Liquid)}["damping"]
    assert tuple(meta["choices"]) == DAMPING_LAWS
