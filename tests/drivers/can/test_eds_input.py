"""A drive's EDS as input: the shipped one passes the check, a broken one is one `EdsError`
naming the object, a vendor's copy drives the bus end to end (both ends built from it), and the
CLI refuses a bad file in one line with exit 2 before anything is written."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

from bench.cli import main
from drivers.base import Feedback
from drivers.can.files.drive_file import twin_values
from drivers.can.files.eds import NEEDS, SHIPPED_EDS, EdsError, check_eds, load_eds
from drivers.can.master.driver import CanDriver
from drivers.can.setup import local_can_pair
from drivers.sim.servo_plant import ServoPlant
from tests.drivers.can.conftest import AXES, CYCLE, START, drives_command_in_thread, fresh_channel

SHIPPED = SHIPPED_EDS.read_text()


def without_section(text: str, section: str) -> str:
    """The EDS text with [section] (header and keys) removed; a regex, e.g. 1A01(sub.)? for an
    object whole."""
    return re.sub(rf"^\[(?:{section})\]\n(?:[^\[\n][^\n]*\n|\n)*", "", text, flags=re.M)


def without_key(text: str, section: str, key: str) -> str:
    pattern = rf"(^\[{section}\]\n(?:[^\[\n][^\n]*\n|\n)*?){key}=[^\n]*\n"
    out, n = re.subn(pattern, r"\g<1>", text, count=1, flags=re.M)
    assert n == 1, (section, key)
    return out


def with_key(text: str, section: str, key: str, value: str) -> str:
    pattern = rf"(^\[{section}\]\n(?:[^\[\n][^\n]*\n|\n)*?){key}=[^\n]*\n"
    out, n = re.subn(pattern, rf"\g<1>{key}={value}\n", text, count=1, flags=re.M)
    assert n == 1, (section, key)
    return out


def vendor_eds(tmp_path: Path, increments: int = 2**17) -> Path:
    """A vendor's copy: another vendor and product, and an encoder of 2^17 increments per
    revolution."""
    text = with_key(SHIPPED, "DeviceInfo", "VendorName", "Acme Motion GmbH")
    text = with_key(text, "DeviceInfo", "ProductName", "AM-402 servo")
    text = with_key(text, "608Fsub1", "DefaultValue", f"0x{increments:08X}")
    p = tmp_path / "acme_am402.eds"
    p.write_text(text)
    return p


def write(tmp_path: Path, text: str, name: str = "vendor.eds") -> Path:
    p = tmp_path / name
    p.write_text(text)
    return p


def test_the_shipped_eds_has_everything_the_bench_needs() -> None:
    check_eds(SHIPPED_EDS, simulated=True)
    od = load_eds(None, 3, simulated=True)
    assert {n.index for n in NEEDS} <= set(od.indices)
    assert od[0x1800][1].default == 0x183  # $NODEID resolved for the node
    assert {
        0x6040,
        0x6041,
        0x607A,
        0x6064,
        0x606C,
        0x6060,
        0x6061,
        0x60C2,
        0x6065,
        0x607D,
        0x1017,
        0x1016,
    } <= {n.index for n in NEEDS}


def test_an_eds_without_either_setpoint_fails_naming_both_modes(tmp_path: Path) -> None:
    p = write(tmp_path, without_section(without_section(SHIPPED, "607A"), "60C1(?:sub.)?"))
    with pytest.raises(EdsError) as exc:
        check_eds(p)
    assert str(exc.value) == (
        f"{p}: no position mode to stream in: csp (cyclic synchronous position): object 0x607A "
        "(TargetPosition) is missing; ip (interpolated position): object 0x60C1:1 "
        "(InterpolationData) is missing"
    )


def test_an_eds_without_0x607a_streams_in_interpolated_position(tmp_path: Path) -> None:
    from drivers.can.files.eds import file_modes

    p = write(tmp_path, without_section(SHIPPED, "607A"))
    check_eds(p, simulated=True)
    assert [m.name for m in file_modes(load_eds(p, 1, simulated=True))] == ["ip"]
    text = with_key(SHIPPED, "6502", "DefaultValue", "0x00000080")  # CSP alone
    q = write(tmp_path, without_section(text, "607A"), "csp_only.eds")
    with pytest.raises(EdsError, match=r"ip \(interpolated position\): 0x6502 DefaultValue "):
        check_eds(q, simulated=True)


@pytest.mark.parametrize(
    ("section", "key", "value", "message"),
    [
        (
            "6064",
            "DataType",
            "0x0007",
            "object 0x6064 (PositionActual): data type UNSIGNED32, the bench needs INTEGER32",
        ),
        ("6040", "AccessType", "ro", "object 0x6040 (Controlword): access 'ro' is not writable"),
        ("6064", "PDOMapping", "0", "object 0x6064 (PositionActual): PDOMapping=0"),
        (
            "6060",
            "AccessType",
            "ro",
            "object 0x6060 (modes of operation): access 'ro' is not writable",
        ),
        (
            "1800sub2",
            "AccessType",
            "ro",
            "object 0x1800:2 (TPDO1 transmission type): access 'ro' is not writable",
        ),
        (
            "1017",
            "DataType",
            "0x0007",
            "object 0x1017 (producer heartbeat time): data type UNSIGNED32",
        ),
    ],
)
def test_a_wrong_type_or_access_names_the_object(
    tmp_path: Path, section, key, value, message
) -> None:
    p = write(tmp_path, with_key(SHIPPED, section, key, value))
    with pytest.raises(EdsError, match=re.escape(message)):
        check_eds(p)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (
            without_section(SHIPPED, "1A01(?:sub.)?"),
            "object 0x1A01 (TPDO2 mapping parameter) is missing (0x1801 is there)",
        ),
        (without_section(SHIPPED, "1017"), "object 0x1017 (producer heartbeat time) is missing"),
        (
            with_key(SHIPPED, "1017", "ObjectType", "0x9"),
            "object 0x1017 (producer heartbeat time) is a record, the bench needs a variable",
        ),
        (
            without_section(SHIPPED, "6502"),
            "object 0x6502 (supported drive modes) is missing",
        ),
        (without_section(SHIPPED, "1A01"), "not a usable EDS (KeyError: '0x1A01 was not found"),
        ("[1000\nParameterName=x\n", "not a usable EDS (MissingSectionHeaderError"),
        (
            SHIPPED.replace("[6041]\n", "[6041]\nDataType=0x0006\n", 1),
            "not a usable EDS (DuplicateOptionError",
        ),
        (with_key(SHIPPED, "6041", "DataType", "sixteen"), "not a usable EDS (ValueError"),
    ],
)
def test_a_malformed_file_is_one_named_error(tmp_path: Path, text: str, message: str) -> None:
    p = write(tmp_path, text)
    with pytest.raises(EdsError, match=re.escape(f"{p}: {message}")):
        check_eds(p)


def test_a_simulated_drive_also_needs_the_defaults_that_say_what_it_is(tmp_path: Path) -> None:
    p = write(tmp_path, without_key(SHIPPED, "6502", "DefaultValue"))
    check_eds(p)  # a master only reads it
    # the twin assumes the mode of the file's own IP data record, and says so
    values, assumed = twin_values(load_eds(p, 1, simulated=True))
    assert values[(0x6502, 0)] == 0x40
    assert [a.text for a in assumed if a.index == 0x6502] == [
        "0x6502 (supported drive modes) has no DefaultValue: the twin uses 0x00000040, "
        "interpolated position alone, the mode of the file's 0x60C1:1"
    ]
    no_setpoint = without_section(without_section(SHIPPED, "607A"), "60C1(?:sub.)?")
    p = write(tmp_path, without_key(no_setpoint, "6502", "DefaultValue"), "none.eds")
    with pytest.raises(EdsError, match="no position mode to stream in"):
        check_eds(p, simulated=True)
    p = write(tmp_path, with_key(SHIPPED, "1000", "DefaultValue", "0x00020191"), "v2.eds")
    with pytest.raises(EdsError, match="0x1000 .* low word must be 402"):
        check_eds(p, simulated=True)


def test_not_a_file_and_not_text(tmp_path: Path) -> None:
    with pytest.raises(EdsError, match="no such EDS file"):
        check_eds(tmp_path / "none.eds")
    p = tmp_path / "bin.eds"
    p.write_bytes(b"\xff\xfe[1000]\n")
    with pytest.raises(EdsError, match="not a text file"):
        check_eds(p)


def _vendor_encoder_and_a_short_move(
    driver: CanDriver, steps: int, step: float
) -> tuple[np.ndarray, Feedback]:
    """The master read the vendor's encoder over SDO (2^17 counts per revolution, not the shipped
    2^20), and `steps` cycles of a move by `step` per cycle end enabled, without a fault: (start,
    last feedback)."""
    assert driver.layout.axes[0].counts_per_unit == pytest.approx(2**17 / (2 * math.pi), rel=1e-12)
    start = driver.enable().position
    for k in range(1, steps + 1):
        driver.write(start + step * k * np.array([1.0, 0.5]))
        fb = driver.sync()
    assert fb.enabled and not fb.faults
    return start, fb


def test_a_vendor_eds_drives_the_bus_end_to_end(tmp_path: Path) -> None:
    eds = vendor_eds(tmp_path)
    driver, rack = local_can_pair(
        2,
        ServoPlant(2, 1e-3, initial=START.copy()),
        AXES,
        CYCLE,
        channel=fresh_channel(),
        heartbeat_ms=20,
        eds=eds,
        log_path=tmp_path / "bus.log",
    )
    try:
        assert (
            rack.drives[0].node.object_dictionary.device_information.vendor_name
            == "Acme Motion GmbH"
        )
        assert driver._nodes[0].object_dictionary.device_information.product_name == "AM-402 servo"
        q, fb = _vendor_encoder_and_a_short_move(driver, 20, 1e-4)
        np.testing.assert_allclose(fb.position, q + 2e-3 * np.array([1.0, 0.5]), atol=2e-3)
    finally:
        driver.close()
    assert rack.errors == []
    assert main(["replay", str(tmp_path / "bus.log")]) == 0


def test_a_bad_eds_is_refused_before_any_bus_is_opened(tmp_path: Path) -> None:
    p = write(tmp_path, without_section(SHIPPED, "60C1(?:sub.)?|607A"))
    with pytest.raises(EdsError, match="0x607A"):
        local_can_pair(
            2,
            ServoPlant(2, 1e-3, initial=START.copy()),
            AXES,
            CYCLE,
            channel=fresh_channel(),
            eds=p,
        )
    with pytest.raises(EdsError, match="0x607A"):
        CanDriver(AXES, CYCLE, channel=fresh_channel(), eds=p)


def test_a_scaling_too_fine_for_the_axes_travel_is_refused_before_any_bus(tmp_path: Path) -> None:
    """2^31 - 1 increments per revolution put the rotary axis's quick-stop deceleration (30
    rad/s^2) at 1.0e10 counts/s^2, beyond 0x6085's uint32 (the fuzz test found the like on
    0x607D): the pair refuses the file by name instead of failing half-way through a bring-up."""
    p = write(tmp_path, with_key(SHIPPED, "608Fsub1", "DefaultValue", "0x7FFFFFFF"))
    check_eds(p, simulated=True)  # the file alone is well-formed
    message = (
        r"position scaling: node 1 \(axis rot\): 0x6085 quick stop deceleration = "
        r"1025347\d{4}\.\d+ counts"
    )
    with pytest.raises(EdsError, match=message):
        local_can_pair(
            2,
            ServoPlant(2, 1e-3, initial=START.copy()),
            AXES,
            CYCLE,
            channel=fresh_channel(),
            eds=p,
        )


def _one_line(capsys) -> str:
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err, err
    return err.strip()


def test_cli_bad_eds_is_one_line_exit_2_and_writes_no_run_folder(tmp_path: Path, capsys) -> None:
    p = write(tmp_path, without_section(SHIPPED, "60C1(?:sub.)?|607A"))
    out = tmp_path / "runs"
    assert main(["drives", "--channel", fresh_channel(), "--eds", str(p), "--out", str(out)]) == 2
    missing = (
        "no position mode to stream in: csp (cyclic synchronous position): object 0x607A "
        "(TargetPosition) is missing; ip (interpolated position): object 0x60C1:1 "
        "(InterpolationData) is missing"
    )
    assert _one_line(capsys) == f"bench drives: {p}: {missing}"
    for drives in ("local", "remote"):
        assert (
            main(
                [
                    "run",
                    "water_tank",
                    "--driver",
                    "can",
                    "--drives",
                    drives,
                    "--eds",
                    str(p),
                    "--out",
                    str(out),
                ]
            )
            == 2
        )
        assert _one_line(capsys) == f"bench run: --eds {p}: {missing}"
    assert main(["run", "water_tank", "--eds", str(SHIPPED_EDS), "--out", str(out)]) == 2
    assert _one_line(capsys).startswith(f"bench run: --eds {SHIPPED_EDS}: needs --driver can")
    assert (
        main(
            [
                "run",
                "water_tank",
                "--driver",
                "can",
                "--eds",
                str(tmp_path / "none.eds"),
                "--out",
                str(out),
            ]
        )
        == 2
    )
    assert "no such EDS file" in _one_line(capsys)
    assert not out.exists()


def test_bench_drives_from_a_vendor_eds_serves_a_master_from_it(tmp_path: Path, capsys) -> None:
    eds, channel = vendor_eds(tmp_path), fresh_channel()
    t, result = drives_command_in_thread(channel, capsys, "--eds", str(eds))
    driver = CanDriver(
        AXES, CYCLE, channel=channel, node_ids=[1, 2], sensor_id=0x20, heartbeat_ms=20, eds=eds
    )
    driver.configure()
    try:
        _vendor_encoder_and_a_short_move(driver, 10, 1e-3)
    finally:
        driver.close()
    t.join(5.0)
    assert not t.is_alive() and result == [0]


def test_a_drive_request_with_an_eds_builds_both_ends_of_the_local_pair_from_it(
    tmp_path: Path,
) -> None:
    """`bench run --driver can --eds F` asks the registry for a local pair whose both ends come
    from F."""
    from drivers.registry import DriveRequest, open_driver

    request = DriveRequest(
        axes=tuple(AXES),
        cycle_time=CYCLE,
        physics_dt=1e-3,
        plant=ServoPlant(2, 1e-3, initial=START.copy()),
        eds=vendor_eds(tmp_path),
    )
    driver = open_driver("can", request)
    try:
        assert driver.layout.axes[0].counts_per_unit == pytest.approx(
            2**17 / (2 * math.pi), rel=1e-12
        )
        assert (
            driver._nodes[1].object_dictionary.device_information.vendor_name == "Acme Motion GmbH"
        )
        assert driver.enable().enabled
    finally:
        driver.close()


def test_each_load_of_an_eds_is_a_dictionary_of_its_own_and_an_edited_file_is_read_again(
    tmp_path: Path,
) -> None:
    """load_eds parses a file once per text and node id (a bring-up asked twice per drive); every
    caller still gets its own dictionary, and a changed file is parsed anew."""
    from drivers.can.files.eds import SHIPPED_EDS, load_eds

    p = tmp_path / "drive.eds"
    text = SHIPPED_EDS.read_text()
    p.write_text(text)
    a, b = load_eds(p, 3), load_eds(p, 3)
    assert a is not b and a[0x6065].default == b[0x6065].default == 0xFFFFFFFF
    assert a[0x1800][1].default == b[0x1800][1].default == 0x183  # $NODEID resolved per node id
    a[0x6065].default = 7
    assert b[0x6065].default == load_eds(p, 3)[0x6065].default == 0xFFFFFFFF
    assert load_eds(p, 4)[0x1800][1].default == 0x184
    p.write_text(
        text.replace(
            "ParameterName=Following error window\nObjectType=0x7\nDataType=0x0007\n"
            "AccessType=rw\nDefaultValue=0xFFFFFFFF",
            "ParameterName=Following error window\n"
            "ObjectType=0x7\nDataType=0x0007\nAccessType=rw\nDefaultValue=1000",
        )
    )
    assert load_eds(p, 3)[0x6065].default == 1000


def test_every_fault_of_a_file_is_named_in_one_attempt(tmp_path: Path, capsys) -> None:
    """Five faults of four kinds (no position mode, missing objects, access, a default): one
    refusal lists them all, grouped by kind, so a user learns every reason from one attempt."""
    text = without_section(SHIPPED, "60C1(?:sub.)?|607A")
    text = without_section(text, "6064")
    text = without_section(text, "6061")
    text = with_key(text, "6040", "AccessType", "ro")
    text = with_key(text, "1000", "DefaultValue", "0x00020191")
    p = write(tmp_path, text)
    with pytest.raises(EdsError) as exc:
        check_eds(p, simulated=True)
    head, *groups = str(exc.value).split(" | ")
    assert head == f"{p}: 5 faults" and "\n" not in str(exc.value)
    body = dict(group.split(": ", 1) for group in groups)
    assert set(body) == {"position mode", "missing", "access", "default"}
    assert "object 0x607A (TargetPosition) is missing" in body["position mode"]
    assert "object 0x60C1:1 (InterpolationData) is missing" in body["position mode"]
    for index in ("0x6064", "0x6061"):
        assert f"object {index} (" in body["missing"]
    assert "0x6040 (Controlword)" in body["access"]
    assert "0x1000 (device type) DefaultValue 0x00020191" in body["default"]
    argv = ["run", "water_tank", "--driver", "can", "--channel", fresh_channel(), "--eds", str(p)]
    assert main([*argv, "--out", str(tmp_path / "runs")]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and err.count("\n") == 1 and "5 faults | " in err
    assert not (tmp_path / "runs").exists()
