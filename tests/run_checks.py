"""Checks every run folder must pass, whatever the run kind: shared by the run tests."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest


def assert_run_folder(run_dir: Path, files: set[str]) -> None:
    """The folder holds `files` and one recording, and the staging folder is gone (written
    whole)."""
    names = {p.name for p in run_dir.iterdir()}
    assert files <= names, files - names
    assert len(list(run_dir.glob("*.rrd"))) == 1
    assert not list(run_dir.parent.glob(".staging-*")), "the staging folder must be gone"


def assert_on_the_bench_clock(run_dir: Path, sc) -> dict:
    """One cycle per control period over the scenario's duration, this scenario's hash, no fault."""
    s = json.loads((run_dir / "summary.json").read_text())
    assert s["cycles"] == round(sc.meta.duration / sc.bench.control_period)
    assert s["duration_s"] == pytest.approx(sc.meta.duration, abs=1e-9)
    assert s["scenario_sha256"] == sc.sha256 and s["faults"] == []
    return s


def verify_rrd(rrd: Path) -> None:
    """rerun's own verifier loads and interprets the whole file."""
    rerun_cli = Path(sys.executable).parent / "rerun"
    r = subprocess.run(
        [str(rerun_cli), "rrd", "verify", str(rrd)], capture_output=True, text=True, timeout=120
    )
    assert r.returncode == 0, r.stderr
