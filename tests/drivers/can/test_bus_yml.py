"""A ros2_canopen bus.yml drives the bench: the shipped ones (scenarios/bus/<robot>.yml) run each
robot, the drives end up configured as lely's own dcfgen (the tool ros2_canopen builds its master
configuration with) says the file configures them, the bus log and DBC follow the file's PDOs and
COB-IDs (pouring on its numbered ones across processes: tests/drivers/can/test_bridge.py), and every
key the bench cannot run as written is refused by file, device and key."""

from __future__ import annotations

import json
import shutil
import struct
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import scenarios
from bench.cli import main
from bench.rigs.base import rig_for
from drivers.base import DriverError
from drivers.can import cia402 as c
from drivers.can.files.bus_log import read_log
from drivers.can.files.bus_plan import plan_bus
from drivers.can.files.bus_yml import BusFileError, load_bus_file
from drivers.can.files.dbc_import import layout_from_dbc
from drivers.can.files.drive_file import twin_values
from drivers.can.files.eds import SHIPPED_EDS, EdsError, load_eds
from drivers.can.pdo.layout import BusLayout
from drivers.can.setup import open_local_pair
from drivers.sim.servo_plant import ServoPlant
from tests.drivers.can.conftest import fresh_channel

pytestmark = pytest.mark.filterwarnings("ignore::UserWarning")

BUS_DIR = Path(scenarios.__file__).parent / "bus"
SCENARIOS = sorted(p.stem for p in Path(scenarios.__file__).parent.glob("*.toml"))


def axes_of(name: str):
    sc = scenarios.load(name)
    return sc, rig_for(sc).robot.axes


def shipped(name: str) -> Path:
    """The bus file of a scenario's robot."""
    return BUS_DIR / f"{scenarios.load(name).meta.robot}.yml"


@pytest.mark.parametrize("name", SCENARIOS)
def test_every_shipped_scenario_has_a_bus_file_that_fits(name: str) -> None:
    sc, axes = axes_of(name)
    plan = plan_bus(load_bus_file(shipped(name)), axes, sc.bench.control_period, sensor_id=32)
    assert plan.node_ids == list(range(1, len(axes) + 1))
    assert [d.name for d in plan.drives] == [a.name for a in axes]  # mapped by name
    assert not any("file order" in n for n in plan.notes)
    values, _ = twin_values(load_eds(SHIPPED_EDS, 1, simulated=True))
    for d, a in zip(plan.drives, axes, strict=True):  # they count as the shipped drives do
        want = c.counts_per_unit(a.unit, *(values[k] for k in c.POSITION_SCALING))
        assert d.counts_per_unit == pytest.approx(want, rel=1e-15)
    assert plan.mode == "csp"


def _run(tmp_path: Path, name: str, *extra: str) -> Path:
    out = tmp_path / "runs"
    argv = ["run", name, "--driver", "can", "--channel", fresh_channel(), "--no-plots"]
    code = main([*argv, "--bus", str(shipped(name)), "--quiet", "--out", str(out), *extra])
    assert code == 0
    return next(out.glob(f"{name}/*/"))


def test_water_tank_runs_on_the_shipped_bus_file_in_its_pdo_layout(tmp_path: Path) -> None:
    run = _run(tmp_path, "water_tank")
    layout = BusLayout.load(run / "bus.layout.json")
    assert [[e.index for e in s.entries] for s in layout.rpdos] == [[0x6040, 0x6060], [0x607A]]
    assert [[e.index for e in s.entries] for s in layout.tpdos] == [
        [0x6041, 0x6061],
        [0x6064, 0x606C],
        [0x60F4],
    ]
    assert layout_from_dbc(run / "bus.dbc") == layout
    frames = list(read_log(run / "bus.log"))
    control = [f for f in frames if f.arbitration_id == 0x201]
    target = [f for f in frames if f.arbitration_id == 0x301]
    assert control and target and len(control) == len(target)
    assert {f.data[2] for f in control} == {c.MODE_CSP}  # 0x6060 rides in every RPDO1
    # the setpoints travel in RPDO2, in the counts scale_pos_to_dev gives
    a = layout.node(1)
    q = np.array([struct.unpack("<i", bytes(f.data))[0] for f in target]) / a.counts_per_unit
    assert np.all(q >= a.axis.lower) and np.all(q <= a.axis.upper) and np.ptp(q) > 0.05
    assert main(["replay", str(run)]) == 0  # the log decodes in the file's layout
    assert main(["review", str(run), "--out", str(tmp_path / "review")]) == 0


def _concise(path: Path) -> dict[tuple[int, int], bytes]:
    """A concise DCF (CiA 302-3: count, then index u16, sub u8, size u32, data) folded into the
    value each object ends with."""
    data = path.read_bytes()
    (count,), pos, out = struct.unpack_from("<I", data), 4, {}
    for _ in range(count):
        index, sub, size = struct.unpack_from("<HBI", data, pos)
        out[(index, sub)] = data[pos + 7 : pos + 7 + size]
        pos += 7 + size
    assert pos == len(data)
    return out


def _dcfgen(bus: Path, out: Path) -> Path:
    """lely's dcfgen on `bus` (ros2_canopen's nodes/defaults form expanded first, as its cogen
    does: here no node repeats a default, so the order of the merge does not matter)."""
    top = yaml.safe_load(bus.read_text())
    if "nodes" in top:
        flat = {"options": top.get("options", {}), "master": top["master"]}
        for name, cfg in top["nodes"].items():
            assert not set(cfg) & set(top.get("defaults", {}))
            flat[name] = {**top.get("defaults", {}), **cfg}
        bus = out / "bus.yml"
        bus.write_text(yaml.safe_dump(flat))
    dcfgen = shutil.which("dcfgen", path=str(Path(sys.executable).parent))
    assert dcfgen is not None, "dcf-tools (lely's dcfgen) is a dev dependency"
    subprocess.run([dcfgen, "-S", "-d", str(out), str(bus)], cwd=BUS_DIR, check=True)
    return out


@pytest.mark.parametrize("name", ["water_tank", "pouring"])
def test_the_drives_end_up_as_lely_dcfgen_configures_them(tmp_path: Path, name: str) -> None:
    """Every object lely's concise DCF writes (PDO communication and mapping, the SDO list)
    reads, in each simulated drive after the bench's bring-up, the bytes dcfgen gives it."""
    sc, axes = axes_of(name)
    plan = plan_bus(load_bus_file(shipped(name)), axes, sc.bench.control_period)
    generated = _dcfgen(shipped(name), tmp_path)
    plant = ServoPlant(len(axes), 1e-3, initial=np.zeros(len(axes)))
    driver = open_local_pair(plant, axes, sc.bench.control_period, bus_plan=plan)
    try:
        checked = 0
        for drive, d in zip(driver.rack.drives, plan.drives, strict=True):
            want = _concise(generated / f"{d.name}.bin")
            assert {(w.index, w.subindex) for w in d.sdo} <= set(want)  # the SDO list too
            for (index, sub), value in want.items():
                assert drive.node.get_data(index, sub, check_readable=False) == value, (
                    f"{d.name} 0x{index:04X}:{sub}"
                )
                checked += 1
        assert checked >= 15 * len(axes)
    finally:
        driver.close()


# --- what the bench refuses, by name -------------------------------------------------------------

BASE = {
    "master": {"node_id": 127, "sync_period": 4000},
    "rail": {
        "node_id": 1,
        "dcf": str(SHIPPED_EDS),
        "scale_pos_to_dev": 104857600.0,
        "rpdo": {
            1: {
                "enabled": True,
                "cob_id": "auto",
                "mapping": [{"index": 0x6040, "sub_index": 0}, {"index": 0x607A}],
            }
        },
        "tpdo": {
            1: {
                "enabled": True,
                "cob_id": "auto",
                "transmission": 1,
                "mapping": [{"index": 0x6041}, {"index": 0x6064}],
            }
        },
    },
}


def _plan(tmp_path: Path, top: dict, cycle: float = 0.004):
    p = tmp_path / "bus.yml"
    p.write_text(yaml.safe_dump(top, sort_keys=False))
    return plan_bus(load_bus_file(p), axes_of("linear_stage")[1], cycle, sensor_id=32)


def _with(path: tuple, value) -> dict:
    top = yaml.safe_load(yaml.safe_dump(BASE, sort_keys=False))
    node = top
    for key in path[:-1]:
        node = node[key]
    if value is None:
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return top


def test_the_base_file_plans(tmp_path: Path) -> None:
    plan = _plan(tmp_path, BASE)
    assert plan.mode == "csp" and plan.node_ids == [1] and plan.master_id == 127
    # no RPDO transmission given: the file's default (255), as dcfgen keeps it
    assert plan.drives[0].com == {("rx", 1): (0x201, 255), ("tx", 1): (0x181, 1)}


@pytest.mark.parametrize(
    "path, value, message",
    [
        (("rail", "heartbeat_producer"), 100, "device rail.heartbeat_producer: not supported"),
        (("rail", "node_idd"), 1, "device rail.node_idd: unknown key"),
        (("master", "sync_window"), 10, "master.sync_window: not supported"),
        (("master", "sync_period"), 10000, "master.sync_period: 10000 us, while the scenario's"),
        (("rail", "tpdo", 1, "transmission"), 255, "tpdo.1.transmission: 255: the master reads"),
        (("rail", "tpdo", 1, "event_timer"), 10, "tpdo.1.event_timer: 10: not supported"),
        (
            ("rail", "rpdo", 1, "mapping"),
            [{"index": 0x6040}, {"index": 0x60FF}],
            "rpdo.1.mapping[1]: 0x60FF is not in cia402_csp_drive.eds",
        ),
        (
            ("rail", "tpdo", 1, "mapping"),
            [{"index": 0x6041}],
            "tpdo: no TPDO maps 0x6064",
        ),
        (("rail", "rpdo", 1, "cob_id"), 0x601, "rpdo.1.cob_id: 0x601: a PDO goes in"),
        (("rail", "tpdo", 1, "cob_id"), 0x1A0, "COB-ID 0x1A0 of rail's tpdo 1 is also the level"),
        (("rail", "position_mode"), 1, "position_mode: 1: the bench streams 8"),
        (("rail", "scale_pos_from_dev"), 1e-3, "scale_pos_from_dev: 0.001: must be"),
        (("rail", "offset_pos_to_dev"), 5.0, "offset_pos_to_dev: 5: not supported"),
        (("rail", "dcf"), "nowhere.eds", "device rail.dcf: nowhere.eds: no such file"),
        (("rail", "node_id"), 32, "node 32 used twice"),
        (
            ("rail", "sdo"),
            [{"index": 0x1600, "sub_index": 1, "value": 0}],
            "sdo[0]: 0x1600:1: a PDO parameter",
        ),
        (
            ("rail", "sdo"),
            [{"index": 0x605E, "value": 70000}],
            "sdo[0].value: 70000: 0x605E holds [-32768, 32767]",
        ),
        (("extra_axis",), {"node_id": 2, "dcf": str(SHIPPED_EDS)}, "devices: 2 (rail, extra_axis)"),
    ],
)
def test_what_the_bench_cannot_run_as_written_is_named(
    tmp_path: Path, path: tuple, value, message: str
) -> None:
    with pytest.raises(BusFileError) as exc:
        _plan(tmp_path, _with(path, value))
    text = str(exc.value)
    assert text.startswith(f"{tmp_path / 'bus.yml'}: ")
    assert message in text


def test_ros_side_keys_are_listed_not_refused(tmp_path: Path) -> None:
    top = _with(("rail", "driver"), "ros2_canopen::Cia402Driver")
    top["master"]["package"] = "canopen_master_driver"
    plan = _plan(tmp_path, top)
    assert "ignored (ROS-side only): master.package, every device's driver" in plan.notes[0]


def test_a_node_key_wins_over_its_default_and_devices_map_in_file_order(tmp_path: Path) -> None:
    rail = dict(BASE["rail"])
    top = {
        "master": BASE["master"],
        "defaults": {k: v for k, v in rail.items() if k != "node_id"} | {"scale_pos_to_dev": 1e6},
        "nodes": {"carriage": {"node_id": 5, "scale_pos_to_dev": 2e6}},
    }
    plan = _plan(tmp_path, top)
    assert plan.scales == [2e6] and plan.node_ids == [5]
    assert any("file order: carriage -> rail" in n for n in plan.notes)


def test_devices_must_map_alike(tmp_path: Path) -> None:
    top = {
        "master": BASE["master"],
        "nodes": {
            **{n: dict(BASE["rail"], node_id=k) for k, n in enumerate(["a", "b"], 1)},
        },
    }
    top["nodes"]["b"] = dict(top["nodes"]["b"], tpdo={1: dict(BASE["rail"]["tpdo"][1])})
    top["nodes"]["b"]["tpdo"][1]["mapping"] = [{"index": 0x6064}, {"index": 0x6041}]
    p = tmp_path / "bus.yml"
    p.write_text(yaml.safe_dump(top, sort_keys=False))
    sc, axes = axes_of("water_tank")
    with pytest.raises(BusFileError, match=r"device b\.tpdo\.1: maps differently from device a"):
        plan_bus(load_bus_file(p), axes[:2], 0.004)


def test_an_sdo_write_that_undoes_the_benchs_value_is_named_at_bring_up(tmp_path: Path) -> None:
    plan = _plan(tmp_path, _with(("rail", "sdo"), [{"index": 0x6065, "value": 5}]))
    _, axes = axes_of("linear_stage")
    want = r"device rail\.sdo: 0x6065 = 5 contradicts the axis's following-error"
    with pytest.raises(DriverError, match=want):
        open_local_pair(ServoPlant(1, 1e-3, initial=np.zeros(1)), axes, 0.004, bus_plan=plan)


def test_cli_refusals_are_one_line(tmp_path: Path, capsys) -> None:
    bus = str(shipped("water_tank"))
    argv = ["run", "water_tank", "--driver", "can", "--out", str(tmp_path)]
    assert main([*argv, "--bus", bus, "--eds", str(SHIPPED_EDS)]) == 2
    assert main([*argv, "--bus", str(tmp_path / "none.yml")]) == 2
    assert main([*argv, "--bus", str(BUS_DIR)]) == 2  # a folder
    assert main(["drives", "--bus", bus, "--channel", "virtual"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 4, err
    assert "--eds: --bus" in err[0] and "give one of them" in err[0]
    assert "none.yml" in err[1] and "cannot read" in err[1]
    assert str(BUS_DIR) in err[2] and "cannot read" in err[2]
    assert "--bus: needs --scenario" in err[3]
    assert not list(tmp_path.iterdir())  # nothing written


def test_a_numbered_rpdo_cob_id_carries_the_stream(tmp_path: Path) -> None:
    top = yaml.safe_load(shipped("linear_stage").read_text())
    top["nodes"]["rail"]["dcf"] = str(SHIPPED_EDS)
    top["nodes"]["rail"]["rpdo"][1]["cob_id"] = 0x2A1
    bus = tmp_path / "bus.yml"
    bus.write_text(yaml.safe_dump(top, sort_keys=False))
    out = tmp_path / "runs"
    argv = ["run", "linear_stage", "--driver", "can", "--channel", fresh_channel()]
    assert main([*argv, "--bus", str(bus), "--no-plots", "--quiet", "--out", str(out)]) == 0
    run = next(out.glob("linear_stage/*/"))
    ids = {f.arbitration_id for f in read_log(run / "bus.log")}
    assert 0x2A1 in ids and 0x201 not in ids  # the drive followed the stream on 0x2A1
    assert layout_from_dbc(run / "bus.dbc") == BusLayout.load(run / "bus.layout.json")


@pytest.mark.parametrize("scale, named", [(None, False), (2e6, True)])
def test_the_survey_expects_the_files_scaling(tmp_path: Path, scale, named: bool) -> None:
    """A drive whose 0x608F/0x6091/0x6092 count otherwise than the bus file's scale_pos_to_dev
    would be commanded in the wrong units: the survey names it (encoder_scale)."""
    top = yaml.safe_load(shipped("linear_stage").read_text())
    top["nodes"]["rail"]["dcf"] = str(SHIPPED_EDS)
    if scale is not None:
        top["nodes"]["rail"]["scale_pos_to_dev"] = scale
    bus, report = tmp_path / "bus.yml", tmp_path / "survey.json"
    bus.write_text(yaml.safe_dump(top, sort_keys=False))
    argv = ["drives", "--survey", "--scenario", "linear_stage", "--channel", "virtual"]
    assert main([*argv, "--bus", str(bus), "--json", str(report)]) == 1  # factory limits: open
    nodes = json.loads(report.read_text())["nodes"]
    kinds = {m["kind"] for n in nodes for m in n["mismatches"]}
    assert ("encoder_scale" in kinds) is named


# --- fuzzed: only a named error or a plan, never another exception -------------------------------

_ODD = st.one_of(
    st.sampled_from(
        [None, True, "auto", "0x1A0", "", "x", -1, 0, 1, 7, 8, 255, 0x80000181, 2**40, 0.5, -3]
    ),
    st.integers(-(2**33), 2**33),
    st.floats(allow_nan=True, allow_infinity=True),
    st.lists(st.integers(0, 0xFFFF), max_size=3),
    st.dictionaries(
        st.sampled_from(["index", "sub_index", "value", "x"]), st.integers(), max_size=3
    ),
)


def _paths(node, prefix=()):
    """Every (path) into the nested file, leaves and branches."""
    yield prefix
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _paths(v, (*prefix, k))
    elif isinstance(node, list):
        for k, v in enumerate(node):
            yield from _paths(v, (*prefix, k))


@settings(
    max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(data=st.data())
def test_a_mutated_bus_file_is_a_named_refusal_or_a_plan(tmp_path: Path, data) -> None:
    top = yaml.safe_load(shipped("water_tank").read_text())
    top["defaults"]["dcf"] = str(SHIPPED_EDS)
    for _ in range(data.draw(st.integers(1, 3))):
        paths = [p for p in _paths(top) if p]
        path = data.draw(st.sampled_from(paths))
        parent = top
        for key in path[:-1]:
            parent = parent[key]
        action = data.draw(st.sampled_from(["replace", "delete", "add"]))
        if action == "delete":
            del parent[path[-1]]
        elif action == "add" and isinstance(parent, dict):
            parent[data.draw(st.sampled_from(["bogus", "heartbeat_producer", 3, "mapping"]))] = (
                data.draw(_ODD)
            )
        else:
            parent[path[-1]] = data.draw(_ODD)
    p = tmp_path / "bus.yml"
    p.write_text(yaml.safe_dump(top, sort_keys=False))
    sc, axes = axes_of("water_tank")
    try:
        plan = plan_bus(load_bus_file(p), axes, sc.bench.control_period, sensor_id=32)
    except (BusFileError, EdsError) as exc:
        assert str(exc).startswith(str(p)) or "eds" in str(exc).lower()
        return
    assert len(plan.drives) == len(axes) and plan.mode in ("csp", "ip", "auto")
