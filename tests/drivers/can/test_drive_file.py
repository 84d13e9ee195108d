"""A drive whose file lacks what the reference drive has: neither end refuses it. The master skips
what the drive does not have, each skip with its consequence; the simulated twin takes the
reference drive's value where the file gives none, each named. Files shaped like public drive
files (no cycle period, no consumer heartbeat, no quick-stop or fault-reaction code, no gear or
feed, a vendor position unit, an encoder without a default)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from bench.cli import main
from drivers.can.files.drive_file import twin_values
from drivers.can.files.eds import load_eds
from tests.drivers.can.conftest import fresh_channel, servo_pair
from tests.drivers.can.test_eds_input import SHIPPED, with_key, without_key, without_section

pytestmark = pytest.mark.filterwarnings("ignore::UserWarning")

LACKING = ("1006", "1016(?:sub.)?", "605A", "605E", "6091(?:sub.)?", "6092(?:sub.)?")


def sparse_eds(tmp_path: Path, increments: int | None = None) -> Path:
    """The shipped EDS without the objects in LACKING, 0x60A8 at a vendor unit (0x00B50000), and
    0x608F:1 without a default (or `increments` per revolution)."""
    text = SHIPPED
    for section in LACKING:
        text = without_section(text, section)
    text = with_key(text, "60A8", "DefaultValue", "0x00B50000")
    text = (
        without_key(text, "608Fsub1", "DefaultValue")
        if increments is None
        else with_key(text, "608Fsub1", "DefaultValue", f"0x{increments:08X}")
    )
    p = tmp_path / "sparse.eds"
    p.write_text(text)
    return p


def test_the_twin_names_each_value_it_assumes(tmp_path: Path) -> None:
    values, assumed = twin_values(load_eds(sparse_eds(tmp_path), 1, simulated=True))
    named = {(a.index, a.subindex): a for a in assumed}
    assert set(named) == {
        (0x60A8, 0),
        (0x608F, 1),
        (0x6091, 1),
        (0x6091, 2),
        (0x6092, 1),
        (0x6092, 2),
        (0x605A, 0),
        (0x605E, 0),
    }
    assert named[(0x608F, 1)].why == "has no DefaultValue" and values[(0x608F, 1)] == 2**20
    assert named[(0x6091, 1)].why == "not in the file"
    assert named[(0x60A8, 0)].why == "DefaultValue 0x00B50000 is neither rad nor m"
    assert values[(0x6065, 0)] == 0xFFFFFFFF  # the file's own default where it has one


def test_a_sparse_drive_runs_end_to_end_and_the_skips_are_named(tmp_path: Path) -> None:
    driver, rack = servo_pair(eds=sparse_eds(tmp_path))
    try:
        # both ends scale with the reference drive's 2^20 increments per revolution (rad axis)
        assert driver.layout.axes[0].counts_per_unit == pytest.approx(2**20 / (2 * math.pi))
        assert rack.drives[0].counts_per_unit == driver.layout.axes[0].counts_per_unit
        q = driver.enable().position
        for k in range(1, 21):
            driver.write(q + 1e-4 * k)
            fb = driver.sync()
        assert fb.enabled and not fb.faults
        np.testing.assert_allclose(fb.position, q + 2e-3, atol=2e-3)
        notes = driver.diagnostics().notes
    finally:
        driver.close()
    assert rack.errors == []
    master = [n for n in notes if n.startswith("node 1 (axis rot): ")]
    assert {n.split(": ")[1].split(" ")[0] for n in master} == {
        "0x1006",
        "0x1016:1",
        "0x605A",
        "0x6091:1",
        "0x6091:2",
        "0x6092:1",
        "0x6092:2",
    }
    assert any(
        "0x1016:1 not in the file: the drive does not watch the master's heartbeat" in n
        for n in master
    )
    twin = [n for n in notes if n.startswith("simulated drive 1: ")]
    assert any(
        "0x60A8 (SI unit position)" in n and "the twin uses 0x00100000, the rad axis's" in n
        for n in twin
    )
    # the linear axis's twin took the m code: the two ends agree on the unit of each axis
    assert rack.drives[1].unit == "m"


def test_a_coarse_encoder_starts_the_stream_without_a_spike(tmp_path: Path, capsys) -> None:
    """2000 increments per revolution: the axes read up to half an increment (1.6 mrad) from the
    plan's start at enable; that offset is no step of the stream (the start check bounds it), so
    the run streams and is judged by its gates (the arm's frame then tracks within 2-3 mm, and the
    steps of whole counts freeze the liquid model)."""
    eds = sparse_eds(tmp_path, increments=2000)
    out = tmp_path / "runs"
    argv = ["run", "water_tank", "--driver", "can", "--channel", fresh_channel(), "--eds", str(eds)]
    code = main([*argv, "--no-plots", "--quiet", "--out", str(out)])
    s = json.loads(next(out.glob("water_tank/*/summary.json")).read_text())
    assert code == 1 and not s["faults"], capsys.readouterr().err  # streamed whole, a gate failed
    gates = {g["gate"]: g for g in s["verdict"]["gates"]}
    assert [g for g, row in gates.items() if not row["passed"]] == [
        "tracking_error",
        "spill_margin",
    ]
    # a count of 3.1 mrad per cycle shakes the container beyond what the liquid model holds: the
    # plant froze, and the spill gate says its margin is not known rather than passing
    assert s["liquid_model_invalid"].startswith("liquid model invalid from t = ")
    assert gates["spill_margin"]["note"].endswith("the freeboard after that is not known")
    assert 1e-3 < s["peak_container_error_m"] < 5e-3  # a 3.1 mrad increment at ~0.8 m reach
    notes = s["drive_file_notes"]
    assert not [n for n in notes if "0x608F:1" in n]  # the file's own 2000 increments
    assert [n for n in notes if "0x6091:1 not in the file" in n]


def test_a_drive_that_cannot_map_velocity_or_following_error_runs_on_its_own_tpdos(
    tmp_path: Path, capsys
) -> None:
    """A file without 0x606C and 0x60F4 (its TPDO2 default still names 0x60F4, as a public
    test-slave file does): the master maps status and position only, derives the velocity from
    0x6064, and the bus log, DBC, layout and replay follow that mapping."""
    import cantools

    from drivers.can.files.bus_log import read_log
    from drivers.can.pdo.layout import BusLayout

    text = without_section(without_section(SHIPPED, "60F4"), "606C")
    eds = tmp_path / "no_velocity.eds"
    eds.write_text(text)
    out = tmp_path / "runs"
    argv = ["run", "water_tank", "--driver", "can", "--channel", fresh_channel(), "--eds", str(eds)]
    assert main([*argv, "--no-plots", "--quiet", "--out", str(out)]) == 0, capsys.readouterr().err
    run = next(out.glob("water_tank/*/"))
    s = json.loads((run / "summary.json").read_text())
    left_out = [n for n in s["drive_file_notes"] if "cannot be mapped" in n]
    assert len(left_out) == 12  # two objects on each of six drives
    layout = BusLayout.load(run / "bus.layout.json")
    assert [[e.index for e in t.entries] for t in layout.tpdos] == [[0x6041, 0x6064, 0x6061]]
    db = cantools.database.load_file(run / "bus.dbc")
    assert not [s.name for m in db.messages for s in m.signals if "Velocity" in s.name]
    frames = [f for f in read_log(run / "bus.log") if f.arbitration_id == 0x181]
    assert frames and all(len(f.data) == 7 for f in frames)  # 16 + 32 + 8 bits, nothing more
    mid = db.decode_message(0x181, bytes(frames[len(frames) // 2].data))
    assert mid["Statusword_1"] & 0x6F == 0x27  # operation enabled while streaming
    assert not [f for f in read_log(run / "bus.log") if f.arbitration_id == 0x281]
    assert main(["replay", str(run)]) == 0


def test_a_scale_too_coarse_is_refused_and_a_user_scale_runs_it(tmp_path: Path, capsys) -> None:
    """One increment per revolution (a DCF's placeholder 0x608F:1 = 1): a count of 6.28 rad is
    coarser than any following-error window, refused before any bus; `--scale` gives both ends
    the counts per unit instead, and the run says so."""
    eds = sparse_eds(tmp_path, increments=1)
    out = tmp_path / "runs"
    argv = ["run", "water_tank", "--driver", "can", "--channel", fresh_channel(), "--eds", str(eds)]
    assert main([*argv, "--no-plots", "--quiet", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "one count is 6.283 rad, coarser than the axis's following-error window 0.02 rad" in err
    assert err.count("\n") == 1 and not any(out.rglob("*"))  # nothing written
    assert main([*argv, "--scale", "166886", "--no-plots", "--quiet", "--out", str(out)]) == 0
    s = json.loads(next(out.glob("water_tank/*/summary.json")).read_text())
    scaled = [n for n in s["drive_file_notes"] if "from --scale" in n]
    assert len(scaled) == 6 and scaled[0].endswith("counts per rad 166886 from --scale")
    assert s["options"]["scale"] == [[None, 166886.0]]
    for bad, words in (
        ("0", "counts per unit > 0"),
        ("elbow=x", "must be COUNTS or AXIS=COUNTS"),
        ("nope=1000", "unknown axis 'nope'"),
    ):
        assert main([*argv, "--scale", bad, "--no-plots", "--out", str(tmp_path / "x")]) == 2
        err = capsys.readouterr().err
        assert words in err and err.count("\n") == 1, err


def test_the_twin_counts_with_the_users_scale() -> None:
    driver, rack = servo_pair(scales=[None, 5e6])
    try:
        assert rack.drives[1].counts_per_unit == 5e6 == driver.layout.axes[1].counts_per_unit
        assert rack.drives[0].counts_per_unit == driver.layout.axes[0].counts_per_unit != 5e6
        q = driver.enable().position
        for k in range(1, 31):  # 0.1 mm over 10 cycles, then held: the plant settles on it
            driver.write(q + np.array([0.0, 1e-5 * min(k, 10)]))
            fb = driver.sync()
        assert fb.position[1] == pytest.approx(q[1] + 1e-4, abs=1e-6)
    finally:
        driver.close()


def test_bench_drives_prints_what_its_twins_assume(tmp_path: Path, capsys) -> None:
    argv = ["drives", "--channel", fresh_channel(), "--nodes", "1-2", "--duration", "0.2"]
    assert main([*argv, "--eds", str(sparse_eds(tmp_path))]) == 0
    out = capsys.readouterr().out
    assumed = [ln for ln in out.splitlines() if "the simulated drives assume" in ln]
    assert len(assumed) == 8  # one line per assumption of the file, not per drive
    assert any("0x6091:1 (gear ratio motor revolutions) not in the file" in ln for ln in assumed)
