"""Runs on the host: boots the qemu guest (see guest.py) and checks what it reports."""

from __future__ import annotations

import json

import numpy as np
import pytest
import vcan_guest
from test_remote_plant import (
    pouring_cycles,
    scaled_cycles,
    short_water_tank,
)  # the half-speed runs the guest ran
from test_socketcan_basics import check_candump_log


def test_vcan_tests_pass_in_the_guest(guest_run):
    code = guest_run.exit_code
    summary = "\n".join(guest_run.command_output[-15:])
    assert code == 0, (
        f"pytest -m vcan in the guest exited {code} (its output: 'vcan guest' section "
        f"below):\n{summary}"
    )
    counts = guest_run.junit_counts()
    assert counts is not None, "the guest's pytest wrote no junit report"
    # every vcan test this host session collected ran in the guest (the guest may find more)
    assert counts["tests"] >= len(vcan_guest.HOST_VCAN_ITEMS), counts


def test_candump_log_from_the_guest_reads_back_on_the_host(guest_run):
    """The guest wrote a candump log of frames received on its vcan0; parse it here, on the host."""
    log = guest_run.results_dir / "candump-vcan0.log"
    expected = guest_run.results_dir / "candump-vcan0.json"
    assert log.exists() and expected.exists(), (
        f"the guest left no candump log in {guest_run.results_dir}"
    )
    check_candump_log(log, json.loads(expected.read_text()))


@pytest.mark.parametrize("scenario", ["water_tank", "pouring"])
def test_remote_plant_bus_log_from_the_guest_reads_back_on_the_host(
    guest_run, scenario: str, tmp_path
):
    """The short water_tank and pouring runs over vcan0 (master there, plant in a second process)
    left their bus logs and summaries in the results share: every SYNC of a log has its RPDOs
    before and its TPDOs after, cantools decodes every PDO frame with the run's DBC, and `bench
    replay` reads the log back."""
    import cantools

    from bench.cli import main
    from drivers.can.files.bus_log import read_log
    from drivers.can.files.log_decode import decode_cycles
    from drivers.can.pdo.layout import BusLayout, layout_path

    run = guest_run.results_dir / f"{scenario}_remote" / scenario / "latest"
    log = run / "bus.log"
    assert log.exists(), f"the guest left no {scenario} bus log in {run}"
    summary = json.loads((run / "summary.json").read_text())
    layout = BusLayout.load(layout_path(log))
    decoded = decode_cycles(read_log(log), layout)
    cycles = (
        scaled_cycles(short_water_tank(tmp_path / "water_tank.toml"))
        if scenario == "water_tank"
        else pouring_cycles()
    )
    # every cycle of the motion has its RPDOs before and TPDOs after the SYNC (bring-up and the NMT
    # stop at the end may leave a SYNC whose answers were cut off)
    assert summary["faults"] == [] and summary["cycles"] == cycles, (
        summary["faults"],
        summary["cycles"],
    )
    assert sum(cy.complete(layout) for cy in decoded) >= cycles
    assert len(summary["dry_run"]["axes"]) == {"water_tank": 6, "pouring": 4}[scenario]
    db = cantools.database.load_file(str(run / "bus.dbc"))
    frames = [m for m in read_log(log) if 0x180 <= m.arbitration_id < 0x580]  # TPDOs, RPDOs
    assert frames and {m.arbitration_id for m in frames} <= {f.frame_id for f in db.messages}
    for m in frames:
        assert db.decode_message(m.arbitration_id, bytes(m.data))
    assert main(["replay", str(log)]) == 0


def test_bench_review_of_the_guests_candump_capture_matches_the_benchs_bus_log(guest_run):
    """can-utils' candump captured vcan0 in the guest during the two-process run: `bench review`
    of that capture (with the run's layout file) gives the same cycles, actual positions, levels
    and drive states as the bench's own bus log of the run."""
    from bench.review.bus_review import review_log

    base = guest_run.results_dir / "water_tank_remote"
    run = base / "water_tank" / "latest"
    capture = base / "candump.log"
    assert capture.exists(), f"the guest left no candump capture in {base}"
    ref = review_log(run / "bus.log")
    got = review_log(capture, layout_file=run / "bus.layout.json")
    assert ref.warnings == [] and got.warnings == []
    n = len(ref.t)
    assert len(got.t) >= n > 50
    finite = np.isfinite(ref.actual)
    assert np.array_equal(np.isfinite(got.actual[:n]), finite)
    assert np.array_equal(got.actual[:n][finite], ref.actual[finite])
    assert np.array_equal(got.levels[: len(ref.levels)], ref.levels)
    for node in ref.node_ids:  # each drive's state sequence (the capture may run longer)
        seq = [s.after for s in ref.states if s.node_id == node]
        assert [s.after for s in got.states if s.node_id == node][: len(seq)] == seq, node
