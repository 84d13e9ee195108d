"""A value in a scenario file may carry its unit, with the grammar `--set` takes (`"100 mm"`,
`"[40, -130, -90, 130, 90, 50] deg"`), converted once to SI; a bare number keeps the unit the schema
states; an unknown unit or one of another quantity is refused naming the key; and an error of a
value `--set` gave names that `--set`, not the file."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

import scenarios
from scenarios import ScenarioError

ROOT = Path(__file__).resolve().parents[2]
TANK = (ROOT / "scenarios" / "water_tank.toml").read_text()


def _with(old: str, new: str) -> str:
    assert old in TANK
    return TANK.replace(old, new)


def test_a_value_with_its_unit_is_converted_once() -> None:
    sc = scenarios.loads(_with("fill_depth = 0.100        # m", 'fill_depth = "60 mm"'), "w.toml")
    assert sc.container.fill_depth == 0.06
    sc = scenarios.loads(_with("fill_depth = 0.100        # m", 'fill_depth = "0.06m"'), "w.toml")
    assert sc.container.fill_depth == 0.06


def test_a_list_with_its_unit_and_a_bare_list_agree() -> None:
    seed = "ik_seed = [40.0, -130.0, -90.0, 130.0, 90.0, 50.0]"
    bare = scenarios.loads(TANK, "w.toml").arm.ik_seed
    rad = [math.radians(v) for v in (40, -130, -90, 130, 90, 50)]
    written = _with(seed, f'ik_seed = "[{", ".join(repr(r) for r in rad)}] rad"')
    assert scenarios.loads(written, "w.toml").arm.ik_seed == pytest.approx(bare, abs=1e-15)
    in_deg = _with(seed, 'ik_seed = "[40, -130, -90, 130, 90, 50] deg"')
    assert scenarios.loads(in_deg, "w.toml").arm.ik_seed == bare


def test_a_bare_number_keeps_the_schema_unit() -> None:
    with pytest.raises(ScenarioError, match=r"container\.fill_depth = 100\.0 m: must be in"):
        scenarios.loads(_with("fill_depth = 0.100        # m", "fill_depth = 100  # mm"), "w.toml")


@pytest.mark.parametrize(
    ("text", "why"),
    [
        ('"60 parsec"', "unknown unit 'parsec'"),
        ('"60 s"', "s is not a unit of container.fill_depth (written in m)"),
    ],
)
def test_a_wrong_unit_is_refused_naming_key_and_unit(text: str, why: str) -> None:
    with pytest.raises(ScenarioError) as exc:
        scenarios.loads(_with("fill_depth = 0.100        # m", f"fill_depth = {text}"), "w.toml")
    assert str(exc.value).startswith(f"w.toml: container.fill_depth = {text.strip(chr(34))}: ")
    assert why in str(exc.value)


def test_an_out_of_range_value_with_its_unit_is_shown_as_written() -> None:
    with pytest.raises(ScenarioError) as exc:
        scenarios.loads(
            _with("sensor_rate = 100.0       # Hz", 'sensor_rate = "20000 Hz"'), "w.toml"
        )
    assert "bench.sensor_rate = 20000 Hz: must be in" in str(exc.value)
    assert str(exc.value).rstrip().endswith("Hz")


def test_an_error_in_a_value_set_names_the_set() -> None:
    with pytest.raises(ScenarioError) as exc:
        scenarios.load("water_tank", ["arm.ik_seed=[40,-130,-90,130,90,500]deg"])
    assert str(exc.value).startswith(
        "--set arm.ik_seed=[40,-130,-90,130,90,500]deg: arm.ik_seed[5]"
    )
    with pytest.raises(ScenarioError) as exc:
        scenarios.load("pouring", ["path_plan.goal=[-65,-300]"])
    assert str(exc.value) == (
        "--set path_plan.goal=[-65,-300]: path_plan.goal = [-65.0, -300.0] mm: oz = -300 mm must "
        "be in [-825, -425] mm (the paper's sec. 2 workspace the planner searches)"
    )
