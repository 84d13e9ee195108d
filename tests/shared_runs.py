"""One `bench run SCENARIO --driver can --channel virtual` per test session and scenario, for the modules that
read a CAN run's folder (test_can_run, test_log_review): a full pouring run costs ~15 s, and three modules ran
their own. The run goes through the CLI (`bench.cli.main`, exit 0 asserted); the `RunResult` the pipeline gave
the CLI is kept beside the folder for the tests that compare records in memory."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import pytest

from bench.cli import main
from bench.run import pipeline
from bench.run.pipeline import RunResult


@dataclass(frozen=True)
class CanRun:
    folder: Path           # runs/<scenario>/<id>/ of the run
    result: RunResult      # what run_scenario returned inside that `bench run`


def can_run(name: str, out: Path) -> CanRun:
    got: list[RunResult] = []
    real = pipeline.run_scenario

    def keep(*args, **kwargs) -> RunResult:
        got.append(real(*args, **kwargs))
        return got[-1]

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(pipeline, "run_scenario", keep)
        assert main(["run", name, "--driver", "can", "--channel", "virtual", "--out", str(out)]) == 0
    [result] = got
    return CanRun((out / name / "latest").resolve(), result)
