"""The project's import graph, read with `ast`: cycles (function-level imports included), private
names imported across modules, CAN imports outside drivers/can/, and how many of the project's
modules one `bench run water_tank --no-plots` imports (`python -X importtime`).

    python benchmarks/imports.py            # the figures, exit 1 if a cycle or a stray import is
    found python benchmarks/imports.py --no-run   # the static figures only
"""

from __future__ import annotations

import argparse
import ast
import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PACKAGES = ("bench", "robots", "planner", "drivers", "scenarios")
CAN_LIBRARIES = ("can", "canopen", "cantools")


def module_files(root: Path = ROOT) -> dict[str, Path]:
    """Dotted module name -> file, for every module of the five packages."""
    found: dict[str, Path] = {}
    for pkg in PACKAGES:
        for path in sorted((root / pkg).rglob("*.py")):
            parts = list(path.relative_to(root).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts = parts[:-1]
            found[".".join(parts)] = path
    return found


def _absolute(module: str, node: ast.ImportFrom, is_package: bool) -> str:
    if node.level == 0:
        return node.module or ""
    base = module.split(".")
    if not is_package:
        base = base[:-1]
    base = base[: len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def imports_of(module: str, path: Path, modules: dict[str, Path]) -> list[tuple[str, str, int]]:
    """(imported project module, imported name or '', line) for every import statement in the file,
    wherever it stands (top level, function, `if TYPE_CHECKING`)."""
    tree = ast.parse(path.read_text(), filename=str(path))
    is_package = path.name == "__init__.py"
    out: list[tuple[str, str, int]] = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name in modules:
                    out.append((alias.name, "", node.lineno))
        elif isinstance(node, ast.ImportFrom):
            target = _absolute(module, node, is_package)
            for alias in node.names:
                sub = f"{target}.{alias.name}"
                if sub in modules:
                    out.append((sub, "", node.lineno))
                elif target in modules:
                    out.append((target, alias.name, node.lineno))
    return out


def external_imports(path: Path) -> set[str]:
    """Top-level names of the libraries a file imports."""
    tree = ast.parse(path.read_text(), filename=str(path))
    names: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(a.name.split(".")[0] for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names.add(node.module.split(".")[0])
    return names


def graph(modules: dict[str, Path]) -> dict[str, set[str]]:
    """Module -> the project modules it imports. Importing `a.b.c` also runs `a` and `a.b`, so a
    package's `__init__` is an edge too."""
    edges: dict[str, set[str]] = {m: set() for m in modules}
    for mod, path in modules.items():
        for target, _name, _line in imports_of(mod, path, modules):
            parts = target.split(".")
            for i in range(1, len(parts) + 1):
                parent = ".".join(parts[:i])
                if parent in modules and parent != mod and not mod.startswith(parent + "."):
                    edges[mod].add(parent)
    return edges


def cycles(edges: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components of more than one module (Tarjan, iterative)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    out: list[list[str]] = []
    counter = 0
    for root in sorted(edges):
        if root in index:
            continue
        work = [(root, iter(sorted(edges[root])))]
        index[root] = low[root] = counter
        counter += 1
        stack.append(root)
        on_stack.add(root)
        while work:
            node, it = work[-1]
            nxt = next(it, None)
            if nxt is not None:
                if nxt not in index:
                    index[nxt] = low[nxt] = counter
                    counter += 1
                    stack.append(nxt)
                    on_stack.add(nxt)
                    work.append((nxt, iter(sorted(edges[nxt]))))
                elif nxt in on_stack:
                    low[node] = min(low[node], index[nxt])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[node])
            if low[node] == index[node]:
                comp = []
                while True:
                    w = stack.pop()
                    on_stack.discard(w)
                    comp.append(w)
                    if w == node:
                        break
                if len(comp) > 1:
                    out.append(sorted(comp))
    return out


def private_imports(modules: dict[str, Path]) -> list[str]:
    """`from a import _name` across modules: a private name is its module's own business."""
    out = []
    for mod, path in modules.items():
        for target, name, line in imports_of(mod, path, modules):
            if name.startswith("_") and not name.startswith("__"):
                out.append(f"{path.relative_to(ROOT)}:{line}: {target}.{name}")
    return out


def can_outside(modules: dict[str, Path]) -> list[str]:
    """Modules outside drivers/can/ that import python-can, canopen or cantools."""
    out = []
    for mod, path in modules.items():
        if mod == "drivers.can" or mod.startswith("drivers.can."):
            continue
        if external_imports(path) & set(CAN_LIBRARIES):
            out.append(str(path.relative_to(ROOT)))
    return out


def pybullet_outside(modules: dict[str, Path]) -> list[str]:
    """Modules outside robots/physics/pybullet/ that import pybullet: the physics seam's one
    engine folder."""
    out = []
    for mod, path in modules.items():
        if mod.startswith("robots.physics.pybullet"):
            continue
        if external_imports(path) & {"pybullet", "pybullet_data"}:
            out.append(str(path.relative_to(ROOT)))
    return out


_CHILD = """
import sys
sys.argv = ["bench", "run", sys.argv[1], "--no-plots", "--out", sys.argv[2], "--quiet"]
import bench.cli
code = bench.cli.main(sys.argv[1:])
ours = sorted(m for m in sys.modules if m.split(".")[0] in {packages!r})
print("MODULES", len(ours), len(sys.modules), " ".join(ours), file=sys.stderr)
sys.exit(code)
"""


#: where a robot's or a driver's own code lives, and the registries that name them: the rest is
#: generic
OWN = (
    "robots/arm/",
    "robots/upu/",
    "robots/stage/",
    "bench/rigs/arm/",
    "bench/rigs/upu/",
    "bench/rigs/stage/",
    "drivers/can/",
    "drivers/sim/",
    "drivers/registry.py",
    "bench/rigs/base.py",
    "scenarios/robots.py",
)
NAMES = "arm|upu|stage|can|sim"
BRANCH = re.compile(
    rf"""(==|!=|\bin\b)\s*[(\[{{]?\s*["']({NAMES})["']|["']({NAMES})["']\s*(==|!=)"""
)


def name_branches(modules: dict[str, Path]) -> list[str]:
    """Lines of generic modules that compare with a robot's or a driver's name (`robot ==
    "arm"`)."""
    out = []
    for path in modules.values():
        rel = str(path.relative_to(ROOT))
        if rel.startswith(OWN):
            continue
        for k, line in enumerate(path.read_text().splitlines(), start=1):
            if BRANCH.search(line.split("#", 1)[0]):
                out.append(f"{rel}:{k}: {line.strip()}")
    return out


def run_module_count(scenario: str = "water_tank") -> dict[str, float]:
    """What one `bench run SCENARIO --no-plots` imports of the project: the modules `-X
    importtime` lists (it does not see `importlib.import_module`, which loads the subcommand, the
    rig, the scenario's sections and the driver), every project module in `sys.modules` at the
    end, and their import time (self, ms)."""
    with tempfile.TemporaryDirectory() as tmp:
        env = dict(os.environ, PYTHONPATH=str(ROOT))
        code = _CHILD.format(packages=set(PACKAGES))
        proc = subprocess.run(
            [sys.executable, "-X", "importtime", "-c", code, scenario, tmp],
            capture_output=True,
            text=True,
            cwd=ROOT,
            env=env,
            check=False,
        )
    if proc.returncode != 0:
        raise SystemExit(f"bench run {scenario} failed ({proc.returncode}):\n{proc.stderr[-2000:]}")
    listed, self_us = set(), 0
    for line in proc.stderr.splitlines():
        if line.startswith("import time:") and "|" in line and "self [us]" not in line:
            name = line.rsplit("|", 1)[-1].strip()
            if name.split(".")[0] in PACKAGES:
                listed.add(name)
                self_us += int(line.split(":", 1)[1].split("|", 1)[0])
        if line.startswith("MODULES"):
            _, ours, total, *_names = line.split()
    return {"listed": len(listed), "loaded": int(ours), "all": int(total), "self_ms": self_us / 1e3}


def per_module_overhead(n: int = 40, repeat: int = 20) -> float:
    """Seconds one more (empty, byte-compiled) module costs to import: the floor of a module's
    cost."""
    with tempfile.TemporaryDirectory() as tmp:
        pkg = Path(tmp) / "emptypkg"
        pkg.mkdir()
        (pkg / "__init__.py").write_text("")
        for k in range(n):
            (pkg / f"m{k}.py").write_text(f"X = {k}\n")
        probe = (
            f"import compileall, importlib, sys, time; compileall.compile_dir({str(pkg)!r}, "
            f"quiet=1); sys.path.insert(0, {tmp!r}); best = 1e9\nfor _ in range({repeat}):\n    "
            "[sys.modules.pop(m) for m in list(sys.modules) if m.startswith('emptypkg')]\n    "
            "importlib.invalidate_caches(); t = time.perf_counter()\n    "
            f"[importlib.import_module(f'emptypkg.m{{k}}') for k in range({n})]\n    best = "
            f"min(best, time.perf_counter() - t)\nprint(best / {n})"
        )
        out = subprocess.run(
            [sys.executable, "-c", probe], capture_output=True, text=True, check=True
        )
    return float(out.stdout.strip())


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--no-run", action="store_true", help="skip the bench run")
    args = ap.parse_args(argv)
    modules = module_files()
    edges = graph(modules)
    found = cycles(edges)
    private = private_imports(modules)
    stray = can_outside(modules)
    engine = pybullet_outside(modules)
    print(f"project modules: {len(modules)}")
    print(f"import cycles (function-level imports included): {len(found)}")
    for comp in found:
        print("  cycle: " + " <-> ".join(comp))
    print(f"private names imported across modules: {len(private)}")
    for line in private:
        print("  " + line)
    print(f"modules outside drivers/can/ importing can/canopen/cantools: {len(stray)}")
    for line in stray:
        print("  " + line)
    print(f"modules outside robots/physics/pybullet/ importing pybullet: {len(engine)}")
    for line in engine:
        print("  " + line)
    branches = name_branches(modules)
    print(f"robot or driver names branched on in generic modules: {len(branches)}")
    for line in branches:
        print("  " + line)
    bad = bool(found or private or stray or engine or branches)
    if not args.no_run:
        got = run_module_count()
        floor = per_module_overhead()
        print(
            f"`bench run water_tank --no-plots` imports {got['loaded']} project modules "
            f"({got['all']} in all); -X importtime lists {got['listed']} of them, "
            f"{got['self_ms']:.1f} ms of their own import time"
        )
        print(
            f"one more (empty) module costs {floor * 1e6:.0f} us to import: 35 modules fewer would "
            f"save {35 * floor * 1e3:.1f} ms"
        )
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
