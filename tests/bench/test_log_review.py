"""`bench review`: a bus log back into what the drives did. The bench's own CAN run is the
reference (its joint CSV and its master's slosh figures were written by the run, not by the
review); logs rewritten by third-party writers (python-can's ASC/BLF, cantools encoding a moved
mapping), cut, or missing a node are reviewed or refused by name."""

from __future__ import annotations

import dataclasses
import json
import shutil
from pathlib import Path

import can
import numpy as np
import pytest

import scenarios
from bench.cli import main
from bench.review.bus_review import LogReviewError, review_log
from bench.review.log_review import ReviewRequest, review, write_review
from drivers.can.files.bus_log import read_log
from drivers.can.files.log_events import EMCY_BASE, emcy_meaning
from drivers.can.pdo.layout import SYNC_ID, BusLayout
from drivers.can.pdo.map import PdoMap

EDS = Path("drivers/can/files/cia402_csp_drive.eds")


def _run(out: Path, *extra: str, code: int) -> Path:
    got = main(
        ["run", "water_tank", "--driver", "can", "--channel", "virtual", "--out", str(out), *extra]
    )
    assert got == code
    return out / "water_tank" / "latest"


@pytest.fixture(scope="module")
def can_run(run_of) -> Path:
    return run_of("water_tank", "can").folder


@pytest.fixture(scope="module")
def fault_run(tmp_path_factory) -> Path:
    """The injected EMCY quick-stops the drives 0.1 s into the motion: exit 1, no_fault failed
    naming it, and the container left behind the plan (0.77 mm, beyond tracking_error's 0.1 mm);
    the other gates hold."""
    folder = _run(tmp_path_factory.mktemp("fault"), "--inject", "emcy:2", code=1)
    summary = json.loads((folder / "summary.json").read_text())
    failed = {g["gate"]: g["note"] for g in summary["verdict"]["gates"] if not g["passed"]}
    assert set(failed) == {"no_fault", "tracking_error"}, failed
    assert (
        summary["faults"] == [failed["no_fault"]] and "(node 2): EMCY 0x2310" in failed["no_fault"]
    )
    return folder


@pytest.fixture(scope="module")
def beside(can_run):
    return review(ReviewRequest(log=can_run / "bus.log", scenario=scenarios.load("water_tank")))


def _counts(layout: BusLayout) -> np.ndarray:
    return np.array([a.counts_per_unit for a in layout.axes])


def test_review_reproduces_the_runs_actual_positions_to_a_count(can_run) -> None:
    rev = review_log(can_run / "bus.log")
    csv = np.loadtxt(can_run / "joint_trajectory.csv", delimiter=",", skiprows=1)
    run_actual = csv[:, 7:13]
    half = 0.5 / _counts(rev.layout)
    # the run's row k is one SYNC of the log; find which (the bring-up's cycles come first)
    fits = [
        j
        for j in range(len(rev.t) - len(run_actual) + 1)
        if np.all(np.abs(rev.actual[j : j + len(run_actual)] - run_actual) <= half + 1e-8)
    ]
    assert len(fits) == 1, fits
    j = fits[0]
    # and its time: the run's clock is the bench's cycle, the review's SYNC k at k cycles
    assert np.allclose(np.diff(rev.t[j : j + len(run_actual)]), np.diff(csv[:, 0]), atol=1e-9)
    assert rev.clock == "cycles" and rev.warnings == []


def test_review_reproduces_the_masters_slosh_figures(can_run, beside) -> None:
    rev, sc, slosh, sim = beside
    run = json.loads((can_run / "summary.json").read_text())
    moving = rev.levels_t <= sim.arrival
    got_peak = float(np.max(np.abs(slosh["formula38"][moving])))
    got_residual = float(np.max(np.abs(slosh["formula38"][~moving])))
    assert got_peak == pytest.approx(run["slosh_from_bus_rad"]["formula38_peak"], abs=1e-12)
    assert got_residual == pytest.approx(run["slosh_from_bus_rad"]["formula38_residual"], abs=1e-12)


def test_beside_the_simulated_run_the_difference_is_the_counts(beside) -> None:
    from bench.review.beside_plan import differences

    rev, _, slosh, sim = beside
    carried = _carried(rev)
    d = differences(rev, sim, carried, slosh)
    counts = _counts(rev.layout)
    for k, a in enumerate(rev.axes):
        assert d["axes"][a.name]["max_abs"] <= 2.0 / counts[k], (a.name, d["axes"][a.name])
    assert d["carried_frame_max_m"] < 1e-5
    for name in ("formula38", "two_point"):
        row = d["slosh"][name]
        assert row["measured"]["peak"] == pytest.approx(row["simulated"]["peak"], rel=0.01)
    osc = d["slosh"]["residual_oscillation"]
    assert osc["measured"]["frequency_hz"] == pytest.approx(
        osc["simulated"]["frequency_hz"], rel=0.01
    )


def _carried(rev):
    from bench.rigs.base import rig_for

    return rig_for(scenarios.load("water_tank")).robot.carried_pose(rev.filled_actual())[:, :3, 3]


def test_the_fault_log_shows_the_emcy_and_the_state_change_at_their_cycles(fault_run) -> None:
    """Independently of the decoder: count the SYNCs before the EMCY frame and before the first
    TPDO of node 2 whose statusword says fault reaction active (0x..1F pattern: bits 0-3 and 5
    set, bit 6 clear)."""
    rev = review_log(fault_run / "bus.log")
    frames = list(read_log(fault_run / "bus.log"))
    syncs = 0
    emcy_at = fra_at = None
    for m in frames:
        if m.arbitration_id == SYNC_ID:
            syncs += 1
        elif m.arbitration_id == EMCY_BASE + 2 and emcy_at is None:
            emcy_at = syncs - 1
        elif (
            m.arbitration_id == 0x182
            and fra_at is None
            and int.from_bytes(m.data[:2], "little") & 0x4F == 0x0F
        ):
            fra_at = syncs - 1
    assert emcy_at is not None and fra_at is not None
    cycle = rev.layout.cycle_time
    [e] = rev.emcy
    assert (e.node_id, e.code) == (2, 0x2310) and e.time == pytest.approx(
        emcy_at * cycle, abs=1e-12
    )
    assert "current" in e.meaning
    change = next(s for s in rev.states if s.node_id == 2 and s.after == "fault_reaction_active")
    assert (
        change.time == pytest.approx(fra_at * cycle, abs=1e-12)
        and change.before == "operation_enabled"
    )
    assert any(
        s.node_id == 2 and s.before == "fault_reaction_active" and s.after == "fault"
        for s in rev.states
    )


@pytest.mark.parametrize("suffix", [".asc", ".blf", ".trc"])
def test_logs_rewritten_by_python_can_writers_review_alike(can_run, tmp_path, suffix) -> None:
    """The same frames through python-can's ASC / BLF / PCAN-TRC writer, decoded with the run's
    DBC (cantools)."""
    out = tmp_path / f"bus{suffix}"
    with can.Logger(str(out)) as w:
        for m in read_log(can_run / "bus.log"):
            w.on_message_received(m)
    ref = review_log(can_run / "bus.log")
    got = review_log(out, dbc=can_run / "bus.dbc")
    assert got.warnings == [] and len(got.t) == len(ref.t)
    assert np.array_equal(np.isnan(got.actual), np.isnan(ref.actual))
    assert np.allclose(np.nan_to_num(got.actual), np.nan_to_num(ref.actual), atol=1e-12, rtol=0)
    assert np.allclose(got.levels, ref.levels, atol=1e-12, rtol=0)


def _swapped_eds(tmp_path: Path) -> Path:
    """The shipped EDS with TPDO1's mapping reordered: position actual first, then the
    statusword."""
    text = EDS.read_text()
    a, b = "DefaultValue=0x60410010", "DefaultValue=0x60640020"
    i, j = text.index(a, text.index("[1A00sub1]")), text.index(b, text.index("[1A00sub2]"))
    text = text[:i] + b + text[i + len(a) : j] + a + text[j + len(b) :]
    out = tmp_path / "swapped.eds"
    out.write_text(text)
    return out


def test_an_eds_mapping_decodes_by_object_index_not_position(can_run, tmp_path) -> None:
    """A log with TPDO1 laid out as another vendor's EDS says, its frames encoded by cantools
    from a DBC of that layout, decodes to the same positions and states as the bench's own."""
    import cantools

    eds = _swapped_eds(tmp_path)
    pdos = PdoMap.from_eds(eds, range(1, 7))
    assert [e.index for e in pdos.frames[0x181].spec.entries] == [0x6064, 0x6041, 0x6061]
    db = cantools.database.load_string(
        "\n".join(
            [
                'VERSION ""',
                "BU_: D",
                *[
                    f'BO_ {0x180 + n} T{n}: 7 D\n SG_ Pos{n} : 0|32@1- (1,0) [0|0] "" D\n'
                    f' SG_ Sw{n} : 32|16@1+ (1,0) [0|0] "" D\n SG_ Mode{n} : 48|8@1- (1,0) [0|0] '
                    '"" D'
                    for n in range(1, 7)
                ],
            ]
        )
        + "\n",
        "dbc",
    )
    out = tmp_path / "vendor.asc"
    with can.Logger(str(out)) as w:
        for m in read_log(can_run / "bus.log"):
            if 0x181 <= m.arbitration_id <= 0x186:
                n = m.arbitration_id - 0x180
                sw, pos, mode = (
                    int.from_bytes(m.data[:2], "little"),
                    int.from_bytes(m.data[2:6], "little", signed=True),
                    m.data[6],
                )
                data = db.encode_message(f"T{n}", {f"Pos{n}": pos, f"Sw{n}": sw, f"Mode{n}": mode})
                m = can.Message(
                    timestamp=m.timestamp,
                    arbitration_id=m.arbitration_id,
                    data=data,
                    is_extended_id=False,
                )
            w.on_message_received(m)
    sc = scenarios.load("water_tank")
    ref = review_log(can_run / "bus.log")
    got = review(ReviewRequest(log=out, eds=eds, nodes=(1, 2, 3, 4, 5, 6)))[0]
    assert np.allclose(np.nan_to_num(got.actual), np.nan_to_num(ref.actual), atol=1e-12, rtol=0)
    assert [s.after for s in got.states] == [s.after for s in ref.states]
    assert any("EDS defaults" in a for a in got.assumed) and any(
        "median SYNC period" in a for a in got.assumed
    )
    assert sc.name == "water_tank"


def test_the_shipped_eds_defaults_are_the_benchs_layout(can_run) -> None:
    """The EDS's own PDO defaults map what the bench's master configures: same COB-IDs, objects,
    sizes, signs."""
    layout = BusLayout.load(can_run / "bus.layout.json")

    def shape(frames: dict) -> dict:
        return {
            cob: (
                f.node_id,
                f.spec.direction,
                f.spec.number,
                [(e.index, e.subindex, e.bits, e.signed) for e in f.spec.entries],
            )
            for cob, f in frames.items()
            if f.node_id != layout.sensor_id
        }

    ours = shape(PdoMap.from_layout(layout).frames)
    assert (
        len(ours) == 6 * 3
        and shape(PdoMap.from_eds(EDS, [a.node_id for a in layout.axes]).frames) == ours
    )


def _rewrite(src: Path, dst: Path, keep) -> None:
    with can.Logger(str(dst)) as w:
        for m in read_log(src):
            if keep(m):
                w.on_message_received(m)
    shutil.copy(src.with_name("bus.layout.json"), dst.with_name(dst.stem + ".layout.json"))


def test_a_node_that_never_answers_is_named_and_the_rest_reviewed(
    can_run, beside, tmp_path, capsys
) -> None:
    log = tmp_path / "silent.log"
    _rewrite(can_run / "bus.log", log, lambda m: m.arbitration_id not in (0x183, 0x283))
    code = main(["review", str(log), "--out", str(tmp_path / "out")])
    out = capsys.readouterr().out
    assert code == 1 and "node 3 (elbow_joint) never answered" in out
    doc = json.loads(
        (tmp_path / "out" / "review_water_tank" / "latest" / "summary.json").read_text()
    )
    [warning] = doc["warnings"]
    assert warning.startswith("node 3 (elbow_joint) never answered: no TPDO with its statusword"), (
        warning
    )
    # node 3 has no figure; every other axis has exactly the figure of the whole log's review
    whole = np.nanmax(np.abs(beside[0].following_error), axis=0)
    got = {name: v["value"] for name, v in doc["peak_following_error"].items()}
    assert got == {
        a.name: None if a.name == "elbow_joint" else float(v)
        for a, v in zip(beside[0].axes, whole, strict=True)
    }, got
    assert (tmp_path / "out" / "review_water_tank" / "latest" / doc["recording"]).is_file()


def test_the_runs_layout_decides_the_clock_when_its_stamps_look_paced(can_run, tmp_path) -> None:
    """An unpaced run on a loaded machine can come near the cycle (here SYNC every 1.05 cycles):
    the run's layout says it was not paced, and that decides; without that word (None: a DBC, an
    EDS) the stamps do."""
    layout = BusLayout.load(can_run / "bus.layout.json")
    assert layout.paced is False
    log, k, j = tmp_path / "near.log", -1, 0
    with can.Logger(str(log)) as w:
        for m in read_log(can_run / "bus.log"):
            k, j = (k + 1, 0) if m.arbitration_id == SYNC_ID else (k, j + 1)
            m.timestamp = 1000.0 + max(k, 0) * 1.05 * layout.cycle_time + 1e-6 * j
            w.on_message_received(m)
    said, unknown = tmp_path / "said.layout.json", tmp_path / "unknown.layout.json"
    layout.save(said)
    dataclasses.replace(layout, paced=None).save(unknown)
    by_layout = review_log(log, layout_file=said)
    by_stamps = review_log(log, layout_file=unknown)
    assert by_layout.clock == "cycles" and by_stamps.clock == "stamps"
    n = len(by_layout.t)
    assert np.array_equal(by_layout.t, np.arange(n) * layout.cycle_time)
    assert by_stamps.t[-1] == pytest.approx(
        (n - 1) * 1.05 * layout.cycle_time, abs=2e-6
    )  # candump: us
    assert any("layout says the run was not paced" in a for a in by_layout.assumed)


@pytest.mark.parametrize("suffix", [".log", ".blf"])
def test_a_cut_log_is_reviewed_as_far_as_it_goes_and_named(
    can_run, tmp_path, capsys, suffix
) -> None:
    whole = tmp_path / f"whole{suffix}"
    _rewrite(can_run / "bus.log", whole, lambda m: True)
    cut = tmp_path / f"cut{suffix}"
    data = whole.read_bytes()
    at = len(data) // 2
    if (
        suffix == ".log"
    ):  # 7 bytes into a line: the midpoint itself could fall 7 bytes before a line's end
        at = data.index(b"\n", at) + 1
    cut.write_bytes(data[: at + 7])
    shutil.copy(whole.with_name("whole.layout.json"), cut.with_name("cut.layout.json"))
    code = main(["review", str(cut), "--out", str(tmp_path / "out")])
    out = capsys.readouterr().out
    assert code == 1 and "WARNING: truncated log" in out
    doc = json.loads(
        (tmp_path / "out" / "review_water_tank" / "latest" / "summary.json").read_text()
    )
    assert 0 < doc["cycles"] < len(review_log(can_run / "bus.log").t)


def test_a_log_of_unknown_layout_and_a_file_that_is_no_log_are_one_line_each(
    can_run, tmp_path, capsys
) -> None:
    log = tmp_path / "bare.log"
    shutil.copy(can_run / "bus.log", log)
    assert main(["review", str(log), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert (
        "unknown layout" in err
        and "--eds" in err
        and "Traceback" not in err
        and err.count("\n") == 1
    )
    junk = tmp_path / "junk.asc"
    junk.write_bytes(b"\x00\xffnot a log\n" * 10)
    assert main(["review", str(junk), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert "junk.asc" in err and err.count("\n") == 1
    assert not (tmp_path / "out").exists() or not any((tmp_path / "out").rglob("summary.json"))
    with pytest.raises(LogReviewError, match="--nodes"):
        review_log(log, eds=EDS)


def test_a_level_csv_takes_the_place_of_the_bus_sensor(can_run, beside, tmp_path) -> None:
    from bench.review.levels_csv import read_levels_csv

    rev = beside[0]
    csv = tmp_path / "daq.csv"
    rows = np.column_stack([rev.levels_t * 1e3, rev.levels * 1e3])
    np.savetxt(csv, rows, delimiter=",", header="time [ms],dp1_mm,dp2_mm", comments="", fmt="%.9f")
    levels = read_levels_csv(csv)
    assert levels.units == ("ms", "mm") and levels.gaps == []
    got, _, slosh, _ = review(ReviewRequest(log=can_run / "bus.log", levels=levels))
    assert got.levels_source == "CSV daq.csv"
    assert np.allclose(slosh["formula38"], beside[2]["formula38"], atol=1e-9)
    run_dir, doc = write_review(
        ReviewRequest(log=can_run / "bus.log", levels=levels), tmp_path / "out"
    )
    assert doc["levels"]["source"] == "CSV daq.csv" and (run_dir / "slosh_phi.png").is_file()


def test_level_csv_checks_name_the_problem(tmp_path) -> None:
    from bench.review.levels_csv import LevelsCsvError, read_levels_csv

    def write(text: str) -> Path:
        p = tmp_path / "l.csv"
        p.write_text(text)
        return p

    with pytest.raises(LevelsCsvError, match="names no time unit"):
        read_levels_csv(write("t,dp1_mm,dp2_mm\n0,1,2\n1,1,2\n"))
    assert read_levels_csv(write("t,dp1,dp2\n0,1,2\n1,1,2\n"), "s", "mm").levels[
        0, 1
    ] == pytest.approx(2e-3)
    with pytest.raises(LevelsCsvError, match="time goes back"):
        read_levels_csv(write("t_s,dp1_m,dp2_m\n0,1,2\n0.2,1,2\n0.1,1,2\n"))
    with pytest.raises(LevelsCsvError, match="different units"):
        read_levels_csv(write("t_s,dp1_m,dp2_mm\n0,1,2\n1,1,2\n"))
    with pytest.raises(LevelsCsvError, match="non-finite"):
        read_levels_csv(write("t_s,dp1_m,dp2_m\n0,1,2\n1,,2\n"))
    gaps = read_levels_csv(
        write("t_s,dp1_m,dp2_m\n" + "".join(f"{t},0,0\n" for t in (0, 0.01, 0.02, 0.03, 0.5, 0.51)))
    ).gaps
    assert len(gaps) == 1 and gaps[0].startswith("t = 0.03 s: 0.47 s without a sample")


def test_emcy_meanings_follow_cia_301_and_402() -> None:
    assert (
        emcy_meaning(0x8611) == "following error beyond the window 0x6065 (positioning controller)"
    )
    assert emcy_meaning(0x2310).endswith("(current)")
    assert emcy_meaning(0x3210) == "voltage" and emcy_meaning(0xFF42) == "device specific"
    assert emcy_meaning(0x0000) == "error reset or no error"


def test_residual_oscillation_recovers_a_damped_sine() -> None:
    from bench.estimates.residual_slosh import residual_oscillation

    f, zeta = 1.9, 0.004
    wn = 2 * np.pi * f / np.sqrt(1 - zeta**2)
    t = np.arange(0, 6, 0.004)
    phi = 0.1 * np.exp(-zeta * wn * t) * np.sin(2 * np.pi * f * t + 0.3)
    got = residual_oscillation(t, phi, after=1.0)
    assert got["frequency_hz"] == pytest.approx(f, rel=1e-3)
    assert got["zeta"] == pytest.approx(zeta, rel=0.05)
    assert residual_oscillation(t, phi, after=5.5)["zeta"] is None


def test_bench_view_renders_a_reviewed_log_and_its_checks_hold(can_run, tmp_path) -> None:
    """The real headless viewer on a review folder: every view there, none reports an error, the
    timeline spans the log, and the carried frame in the 3D view stands where the actual
    positions end."""
    from bench.review.checks import review_run

    run_dir, doc = write_review(ReviewRequest(log=can_run / "bus.log"), tmp_path / "out")
    rev = review_run(run_dir, times=[doc["peak_slosh_time_s"]], views=["3D scene"])
    assert rev.failures == []
    assert rev.end_pose_error is not None and rev.end_pose_error < 1e-3


def test_commanded_vs_actual_is_a_panel_per_axis(beside) -> None:
    """Each panel names its series once in its legend: an axis's commanded, actual and simulated
    positions (18 series in one panel had 3 legend rows in view)."""
    from bench.review.log_recording import shown_slosh, view_names

    rev, _, slosh, sim = beside
    names = view_names(rev, shown_slosh(slosh, sim), sim is not None)
    assert [n for n in names if "commanded vs actual" in n] == [
        f"{a.name}: commanded vs actual [deg]" for a in rev.axes
    ]
    assert len(rev.axes) == 6 and sim is not None
