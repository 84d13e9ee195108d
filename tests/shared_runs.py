"""One `bench run SCENARIO --driver sim|can` (CAN: `--channel virtual`) per test session,
scenario and driver, for the modules that read a run's folder or record (test_can_run,
test_log_review, test_pouring_run, test_bench_run, test_bench_clock): a full pouring run costs
~10-15 s, so each run is shared (four runs, not eight). The run goes through the CLI
(`bench.cli.main`, exit 0 asserted); the `RunResult` the pipeline gave the CLI is kept beside the
folder for the tests that compare records in memory."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import pytest

from bench.cli import main
from bench.run import pipeline
from bench.run.pipeline import RunResult


@dataclass(frozen=True)
class SharedRun:
    folder: Path  # runs/<scenario>/<id>/ of the run
    result: RunResult  # what run_scenario returned inside that `bench run`


def bench_run(name: str, driver: str, out: Path) -> SharedRun:
    got: list[RunResult] = []
    real = pipeline.run_scenario

    def keep(*args, **kwargs) -> RunResult:
        got.append(real(*args, **kwargs))
        return got[-1]

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(pipeline, "run_scenario", keep)
        bus = ["--channel", "virtual"] if driver == "can" else []
        assert main(["run", name, "--driver", driver, *bus, "--out", str(out)]) == 0
    [result] = got
    return SharedRun((out / name / "latest").resolve(), result)
