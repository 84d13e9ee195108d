"""The scenario layer: SI conversion at the edge, every error names file/key/value/range, fuzzed
files raise only ScenarioError."""

from __future__ import annotations

import math
import tomllib

import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

import scenarios
from scenarios import ScenarioError
from scenarios.loader import SHIPPED

WATER = (SHIPPED / "water_tank.toml").read_text()


def test_every_shipped_scenario_loads() -> None:
    names = scenarios.shipped_names()
    assert "water_tank" in names
    for name in names:
        sc = scenarios.load(name)
        assert sc.name == name, f"{name}.toml must declare scenario.name = {name!r}"


def test_units_are_converted_once_to_si() -> None:
    sc = scenarios.load("water_tank")
    assert sc.bench.control_period == pytest.approx(0.004, abs=1e-15)  # written in ms
    assert sc.arm.ik_seed[1] == pytest.approx(math.radians(-130.0), abs=1e-15)  # written in deg
    assert sc.path.segment_lengths == (0.103, 0.014, 0.016, 0.044)
    assert sc.bench.steps_per_control == 4 and sc.bench.steps_per_sensor == 10


def test_hash_changes_with_content() -> None:
    a = scenarios.loads(WATER, "a.toml")
    b = scenarios.loads(WATER.replace("duration = 5.0", "duration = 5.5"), "a.toml")
    assert a.sha256 != b.sha256 and b.meta.duration == 5.5


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        (
            "fill_depth = 0.100",
            "fill_depth = -0.1",
            "water_tank.toml: container.fill_depth = -0.1 m: must be in (0, inf)",
        ),
        (
            "fill_depth = 0.100",
            "fill_depth = 0.3",
            "water_tank.toml: container.fill_depth = 0.3 m: must be in (0, container.inner_height "
            "= 0.2 m)",
        ),
        (
            "fill_depth = 0.100",
            "fil_depth = 0.1",
            "water_tank.toml: container.fil_depth: unknown key",
        ),
        (
            "start = [0.45, 0.20, 0.35]",
            "start = [0.45, 0.20]",
            "water_tank.toml: path.start = [0.45, 0.2] m: must have exactly 3 entries",
        ),
        (
            "control_period = 4.0",
            "control_period = 4.5",
            "water_tank.toml: bench.control_period = 4.5 ms: must be a whole number of physics "
            "steps",
        ),
        (
            'robot = "arm"',
            'robot = "ar"',
            "water_tank.toml: scenario.robot = 'ar': must be one of arm, upu",
        ),
        (
            "sensor_spacing = 0.12",
            "sensor_spacing = 0.2",
            "water_tank.toml: container.sensor_spacing = 0.2 m: must be in (0, "
            "2*container.inner_radius",
        ),
        ("[arm]", "[armm]", "water_tank.toml: [armm]: unknown section"),
        (
            "segment_peak_acceleration = [1.39, 1.07, 0.24, 0.36]",
            "segment_peak_acceleration = [1.39, 1.07]",
            "must have one entry per path segment (4)",
        ),
        (
            "duration = 5.0",
            'duration = "5"',
            "water_tank.toml: scenario.duration = '5' s: must be a finite number",
        ),
        # a curved path is timed as a whole; the segment methods time straight segments only, and
        # back
        (
            "segment_angles = [1.221, 1.954, 0.139, 0.872]",
            "segment_angles = [1.221, 1.954, 0.139, 0.872]\ncorner_arcs = 5.0",
            "timing.method = 'paper_piecewise': times straight segments rest to rest, but "
            "path.corner_arcs = 5 mm makes the path curved: must be 'min_time_path'",
        ),
        (
            'method = "paper_piecewise"',
            'method = "min_time_path"',
            "timing.method = 'min_time_path': needs a curved path (path.corner_arcs > 0 mm or "
            "path.source = 'path_plan')",
        ),
        (
            "segment_angles = [1.221, 1.954, 0.139, 0.872]",
            'segment_angles = [1.221, 1.954, 0.139, 0.872]\nsource = "path_plan"',
            "[path_plan]: missing section (path.source = 'path_plan' plans the path)",
        ),
        (
            "segment_angles = [1.221, 1.954, 0.139, 0.872]",
            "segment_angles = [1.221, 1.954, 0.139, 0.872]\ncorner_arcs = 120.0",
            "path.corner_arcs = 120.0 mm: must be in [0, 100]",
        ),
        (
            "segment_angles = [1.221, 1.954, 0.139, 0.872]",
            "segment_angles = [1.221, 1.954, 0.139, 0.872]\n"
            'corner_arcs = 5.0\nsource = "path_plan"',
            "path.corner_arcs = 5.0 mm: applies to the segment polyline only: must be 0 with "
            "source = 'path_plan'",
        ),
    ],
)
def test_errors_name_file_key_value_and_range(old: str, new: str, message: str) -> None:
    assert old in WATER
    with pytest.raises(ScenarioError) as exc:
        scenarios.loads(WATER.replace(old, new, 1), "water_tank.toml")
    assert message in str(exc.value)


def test_missing_file_and_unknown_name_are_named_errors(tmp_path) -> None:
    with pytest.raises(ScenarioError, match="no such scenario"):
        scenarios.load("no_such_scenario")
    with pytest.raises(ScenarioError, match="no such scenario file"):
        scenarios.load(tmp_path / "absent.toml")


_values = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-(10**6), 10**6),
    st.floats(allow_nan=True),
    st.text(max_size=5),
    st.lists(st.floats(-10, 10), max_size=5),
)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_mutated_scenarios_raise_only_the_named_error(data: st.DataObject) -> None:
    """Replace one value (or delete one key, or add one) anywhere in the file: only ScenarioError
    escapes."""
    doc = tomllib.loads(WATER)
    table = data.draw(st.sampled_from(sorted(doc)))
    key = data.draw(st.sampled_from(sorted(doc[table])))
    action = data.draw(st.sampled_from(["replace", "delete", "add"]))
    if action == "replace":
        doc[table][key] = data.draw(_values.filter(lambda v: v is not None))
    elif action == "delete":
        del doc[table][key]
    else:
        doc[table][key + "_x"] = 1.0
    text = _dump(doc)
    try:
        sc = scenarios.loads(text, "mutated.toml")
    except ScenarioError as exc:
        assert str(exc).startswith("mutated.toml: ")
    else:
        assert sc.meta.duration > 0 and sc.container.fill_depth < sc.container.inner_height


@settings(max_examples=100, deadline=None)
@given(st.binary(max_size=200))
@example(b"")  # valid TOML, no [scenario]: a missing required key
@example(b"\xff\xfe[scenario")  # not TOML at all
@example(b"[nonsense]\nx = 1")  # TOML, an unknown section
def test_garbage_bytes_raise_only_the_named_error(blob: bytes) -> None:
    """Whatever the bytes, the loader raises ScenarioError (nothing else) and its message starts
    with the file."""
    text = blob.decode("utf-8", "replace")
    try:
        sc = scenarios.loads(text, "garbage.toml")
    except ScenarioError as exc:
        assert str(exc).startswith("garbage.toml: "), str(exc)
    # bytes that happen to be a whole scenario ([scenario] name, robot, duration: ~40 bytes) load as
    # one
    else:
        assert (
            sc.file == "garbage.toml" and sc.meta.duration > 0 and sc.meta.robot in ("arm", "upu")
        ), text


def _dump(doc: dict) -> str:
    """Minimal TOML writer for the fuzz test (tables of scalars and lists)."""

    def val(v):
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, str):
            return '"' + v.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'
        if isinstance(v, float):
            return {math.inf: "inf", -math.inf: "-inf"}.get(v, "nan" if v != v else repr(v))
        if isinstance(v, list):
            return "[" + ", ".join(val(x) for x in v) + "]"
        return repr(v)

    out = []
    for t, kv in doc.items():
        out.append(f"[{t}]")
        out += [f"{k} = {val(v)}" for k, v in kv.items()]
    return "\n".join(out) + "\n"
