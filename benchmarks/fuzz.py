"""Fuzz benchmark: the same properties as tests/test_fuzz_*.py with a large budget (>= 1000 cases in
all).

    python benchmarks/fuzz.py [--cases 400]

Each property runs `--cases` hypothesis examples (the fault parser three times as many, the bus
bring-up and the replay through the CLI half as many): mutated bus logs and layouts for `bench
replay`, arbitrary `bench run` arguments, arbitrary `--inject` values, mutated EDS files (`--eds`:
EdsError, or nodes that build and a bus that comes up, enables and cycles) and mutated DBC files
(`bench replay --dbc`: DbcLayoutError or a layout that round-trips; through the CLI, exit 0 or one
line and exit 2). Prints one JSON object: cases, seconds and the first failure (if any) per
property.
"""

from __future__ import annotations

import argparse
import itertools
import json
import sys
import tempfile
import time
import traceback
from pathlib import Path

from hypothesis import HealthCheck, given, settings

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from tests.bench.test_fuzz_cli import (
    check_fault_text,
    check_run_argv,
    faults,
    options,
    scenario_names,
)  # noqa: E402
from tests.bench.test_fuzz_inputs import (  # noqa: E402
    check_dbc_text,
    check_eds_bus,
    check_eds_text,
    check_replay_dbc,
    text_mutations,
)
from tests.bench.test_fuzz_replay import check_replay, mutations, recorded_log  # noqa: E402


def run_property(name: str, cases: int, body, **strategies) -> dict:
    count = itertools.count()

    def counted(**kw):
        next(count)
        body(**kw)

    test = settings(
        max_examples=cases, deadline=None, database=None, suppress_health_check=list(HealthCheck)
    )(given(**strategies)(counted))
    t0 = time.perf_counter()
    failure = None
    try:
        test()
    except Exception as exc:  # noqa: BLE001 - reported, the benchmark goes on
        failure = "".join(traceback.format_exception_only(type(exc), exc)).strip()[-600:]
    return {
        "property": name,
        "cases": next(count),
        "seconds": round(time.perf_counter() - t0, 2),
        "failure": failure,
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", type=int, default=400)
    a = ap.parse_args()
    with tempfile.TemporaryDirectory(prefix="pourbench-fuzz-") as tmp:
        root = Path(tmp)
        log = recorded_log(root)
        results = [
            run_property("fault parser", 3 * a.cases, check_fault_text, value=faults),
            run_property(
                "bench run arguments",
                a.cases,
                lambda scenario, opts: check_run_argv(root, scenario, opts),
                scenario=scenario_names,
                opts=options,
            ),
            run_property(
                "bench replay: mutated log",
                a.cases,
                lambda ops: check_replay(root, log, ops, None),
                ops=mutations(),
            ),
            run_property(
                "bench replay: mutated layout",
                a.cases,
                lambda ops: check_replay(root, log, [], ops),
                ops=mutations(),
            ),
            run_property(
                "--eds: mutated EDS",
                a.cases,
                lambda ops: check_eds_text(root, ops),
                ops=text_mutations(),
            ),
            run_property(
                "--eds: accepted mutated EDS drives the bus",
                a.cases // 2,
                lambda ops: check_eds_bus(root, ops),
                ops=text_mutations(),
            ),
            run_property(
                "--dbc: mutated DBC",
                a.cases,
                lambda ops: check_dbc_text(root, log.with_name("bus.dbc"), ops),
                ops=text_mutations(),
            ),
            run_property(
                "bench replay --dbc: mutated DBC",
                a.cases // 2,
                lambda ops: check_replay_dbc(root, log, ops),
                ops=text_mutations(),
            ),
        ]
    print(
        json.dumps({"total_cases": sum(r["cases"] for r in results), "results": results}, indent=2)
    )


if __name__ == "__main__":
    main()
