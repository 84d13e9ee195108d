"""The layout's promises, read from the code itself (benchmarks/imports.py): no import cycle,
function-level imports included; no private name imported across modules; python-can, canopen and
cantools only under drivers/can/; pybullet only under robots/physics/pybullet/; and a robot is
its two folders plus a registry line each in scenarios/robots.py and bench/rigs/base.py (the
linear stage shows it)."""

from __future__ import annotations

import importlib.util
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
_spec = importlib.util.spec_from_file_location(
    "project_imports", ROOT / "benchmarks" / "imports.py"
)
imports = importlib.util.module_from_spec(_spec)
sys.modules["project_imports"] = imports
_spec.loader.exec_module(imports)
MODULES = imports.module_files(ROOT)


def test_the_graph_reader_sees_function_level_imports(tmp_path: Path) -> None:
    pkg = tmp_path / "bench"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "a.py").write_text("def f():\n    from bench import b\n")
    (pkg / "b.py").write_text("from bench.a import f\n")
    mods = {"bench": pkg / "__init__.py", "bench.a": pkg / "a.py", "bench.b": pkg / "b.py"}
    assert imports.cycles(imports.graph(mods)) == [["bench.a", "bench.b"]]


def test_no_import_cycle_anywhere() -> None:
    assert imports.cycles(imports.graph(MODULES)) == []


def test_no_private_name_is_imported_across_modules() -> None:
    assert imports.private_imports(MODULES) == []


def test_can_libraries_only_under_drivers_can_and_pybullet_only_under_its_engine_folder() -> None:
    assert len(MODULES) > 200
    assert imports.can_outside(MODULES) == []
    assert imports.pybullet_outside(MODULES) == []


def test_the_planner_imports_no_robot() -> None:
    edges = imports.graph(MODULES)
    assert {
        (m, t)
        for m, ts in edges.items()
        if m.startswith("planner")
        for t in ts
        if t.startswith("robots")
    } == set()


def test_a_robot_is_its_folders_plus_one_registry_line_each() -> None:
    """Outside robots/stage/, bench/rigs/stage/ and its scenario, the stage is named by two
    registry lines."""
    own = ("robots/stage/", "bench/rigs/stage/")
    found = []
    for path in MODULES.values():
        rel = str(path.relative_to(ROOT))
        if rel.startswith(own):
            continue
        for k, line in enumerate(path.read_text().splitlines(), start=1):
            if re.search(r"robots\.stage|rigs\.stage|\"stage\"\s*:", line):
                found.append(f"{rel}:{k}")
    assert [f.rsplit(":", 1)[0] for f in found] == ["bench/rigs/base.py", "scenarios/robots.py"], (
        found
    )


def test_no_generic_module_branches_on_a_robot_or_driver_name() -> None:
    for line in (
        'if sc.meta.robot == "arm":',
        "section = 'ladle' if robot == 'upu' else 'timing'",
        'if values.get("driver") in ("can", "x"):',
        'assert "stage" != robot',
    ):
        assert imports.BRANCH.search(line), line
    for line in ('RIGS = {"arm": "bench.rigs.arm.rig"}', 'name = "can"', 'p.add_argument("stage")'):
        assert not imports.BRANCH.search(line), line
    assert imports.name_branches(MODULES) == []


def test_the_scenario_states_the_planners_workspace() -> None:
    """[path_plan] refuses a start or goal outside the box the planner searches, in the user's mm:
    the same box as planner/path/layout.py's (the scenario layer imports nothing of ours)."""
    from planner.path.layout import OX_RANGE, OZ_RANGE
    from scenarios.sections.path_plan import WORKSPACE_MM

    in_m = tuple(tuple(v * 1e-3 for v in r) for r in WORKSPACE_MM)
    assert in_m == (OX_RANGE, OZ_RANGE)
