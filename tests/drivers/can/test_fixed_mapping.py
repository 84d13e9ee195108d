"""A drive whose PDO mapping is fixed (its mapping parameters read-only): the bench uses the
mapping as the file gives it. RPDO1 here carries the controlword, the target and the modes of
operation (a common fixed layout), TPDO1 the statusword and the position actual; the master fills
the mode byte with its mode, writes only the PDOs' communication parameters, and the bus log, DBC,
layout and replay follow the drive's own mapping."""

from __future__ import annotations

import json
import re
from pathlib import Path

import cantools
import pytest

from bench.cli import main
from drivers.can.files.bus_log import read_log
from drivers.can.files.dbc_import import layout_from_dbc
from drivers.can.files.eds import EdsError, check_eds, file_rpdos, file_tpdos, load_eds
from drivers.can.pdo.layout import BusLayout
from tests.drivers.can.conftest import fresh_channel
from tests.drivers.can.test_eds_input import SHIPPED, with_key

pytestmark = pytest.mark.filterwarnings("ignore::UserWarning")


def fixed(text: str, record: str, entries: list[str]) -> str:
    """`record` (e.g. 1600) made read-only, mapping `entries` (mapping values)."""
    text = with_key(text, f"{record}sub0", "AccessType", "const")
    text = with_key(text, f"{record}sub0", "DefaultValue", str(len(entries)))
    for k in range(1, 9):
        value = entries[k - 1] if k <= len(entries) else "0x00000000"
        text = with_key(text, f"{record}sub{k}", "DefaultValue", value)
        text = with_key(text, f"{record}sub{k}", "AccessType", "ro")
    return text


def fixed_eds(tmp_path: Path, rpdo: list[str] | None = None) -> Path:
    text = fixed(SHIPPED, "1600", rpdo or ["0x60400010", "0x607A0020", "0x60600008"])
    text = fixed(text, "1A00", ["0x60410010", "0x60640020"])
    p = tmp_path / "fixed.eds"
    p.write_text(text)
    return p


def test_the_files_fixed_mapping_is_the_layout(tmp_path: Path) -> None:
    od = load_eds(fixed_eds(tmp_path), 1, simulated=True)
    (rx,) = file_rpdos(od, "csp")
    assert [(e.index, e.bits, e.name) for e in rx.entries] == [
        (0x6040, 16, "Controlword"),
        (0x607A, 32, "TargetPosition"),
        (0x6060, 8, "ModesOfOperation"),
    ]
    tx1, tx2 = file_tpdos(od)
    assert [e.index for e in tx1.entries] == [0x6041, 0x6064]  # as fixed: no 0x6061
    assert [e.index for e in tx2.entries] == [0x606C, 0x60F4]  # the bench's own, mappable


def test_a_fixed_mapping_without_what_the_bench_streams_is_refused(tmp_path: Path) -> None:
    p = fixed_eds(tmp_path, ["0x60400010", "0x60FF0020"])  # controlword + target velocity
    with pytest.raises(EdsError) as exc:
        check_eds(p, simulated=True)
    text = str(exc.value)
    assert "object 0x1600 (RPDO1 mapping parameter) is fixed and maps 0x6040 0x60FF" in text
    assert "the fixed RPDO1 mapping (0x6040 0x60FF) lacks 0x607A" in text


def test_a_fixed_mapping_drive_runs_end_to_end(tmp_path: Path, capsys) -> None:
    out = tmp_path / "runs"
    argv = ["run", "water_tank", "--driver", "can", "--channel", fresh_channel()]
    code = main(
        [*argv, "--eds", str(fixed_eds(tmp_path)), "--no-plots", "--quiet", "--out", str(out)]
    )
    assert code == 0, capsys.readouterr().err
    run = next(out.glob("water_tank/*/"))
    layout = BusLayout.load(run / "bus.layout.json")
    assert [e.index for e in layout.rpdos[0].entries] == [0x6040, 0x607A, 0x6060]
    assert layout_from_dbc(run / "bus.dbc") == layout
    db = cantools.database.load_file(run / "bus.dbc")
    rx = [f for f in read_log(run / "bus.log") if f.arbitration_id == 0x201]
    assert rx and all(len(f.data) == 7 for f in rx)
    decoded = [db.decode_message(0x201, bytes(f.data)) for f in rx]
    assert {d["ModesOfOperation_1"] for d in decoded} == {8}  # the mode, never 0
    tx = [f for f in read_log(run / "bus.log") if f.arbitration_id == 0x181]
    assert tx and all(len(f.data) == 6 for f in tx)
    # no SDO write to the fixed mapping parameters 0x1600 / 0x1A00 (download: 0x2F/0x2B/0x23)
    writes = [
        f
        for f in read_log(run / "bus.log")
        if f.arbitration_id == 0x601 and f.data[0] & 0xE0 == 0x20
    ]
    assert writes and not [f for f in writes if f.data[1:3] in (b"\x00\x16", b"\x00\x1a")]
    s = json.loads((run / "summary.json").read_text())
    assert any(
        re.search(r"0x6061 \(ModesDisplay\) cannot be mapped", n) for n in s["drive_file_notes"]
    )
    assert main(["replay", str(run)]) == 0
    assert main(["replay", str(run / "bus.log"), "--dbc", str(run / "bus.dbc")]) == 0
