"""Every repository path the project's text names exists: README.md, docs/, benchmarks/ notes,
and the comments and docstrings of the code. A moved or deleted file leaves no dead reference
behind."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
TOP = (
    "bench",
    "robots",
    "planner",
    "drivers",
    "scenarios",
    "tests",
    "benchmarks",
    "docs",
    "campaigns",
)
PATH = re.compile(r"(?<![\w./<-])((?:" + "|".join(TOP) + r")/[A-Za-z0-9_./-]*[A-Za-z0-9_/])")
TEXTS = [
    "README.md",
    "Makefile",
    ".ci/run",
    "pyproject.toml",
    "docs/*.md",
    "benchmarks/*.md",
    "tests/vcan/README.md",
    "bench/**/*.py",
    "robots/**/*.py",
    "planner/**/*.py",
    "drivers/**/*.py",
    "scenarios/**/*.py",
    "scenarios/*.toml",
    "campaigns/*.toml",
    "tests/**/*.py",
    "benchmarks/*.py",
]


def named_paths(text: str) -> list[str]:
    """Repository paths in a text: words starting with a top-level folder; globs and templates
    left out."""
    out = []
    for m in PATH.finditer(text):
        p = m.group(1).rstrip(".")
        if any(
            c in text[m.end() : m.end() + 1] for c in "*<{"
        ):  # a glob or a template (cmd_*.py, runs/<id>)
            continue
        out.append(p)
    return out


def _files() -> list[Path]:
    seen: dict[Path, None] = {}
    for pattern in TEXTS:
        for f in sorted(ROOT.glob(pattern)):
            if f.is_file() and ".venv" not in f.parts and "__pycache__" not in f.parts:
                seen[f] = None
    return list(seen)


def test_the_path_finder_finds_paths_and_skips_globs() -> None:
    text = (
        "see `robots/arm/urdf.py`, bench/rigs/ and drivers/can/files/cia402_csp_drive.eds. "
        "Not bench/cli/cmd_*.py"
    )
    assert named_paths(text) == [
        "robots/arm/urdf.py",
        "bench/rigs/",
        "drivers/can/files/cia402_csp_drive.eds",
    ]


def test_every_named_path_exists() -> None:
    files = _files()
    assert len(files) > 300 and ROOT / "README.md" in files  # the texts were found
    dead = {}
    for path in files:
        missing = sorted(
            {p for p in named_paths(path.read_text(encoding="utf-8")) if not (ROOT / p).exists()}
        )
        if missing:
            dead[str(path.relative_to(ROOT))] = missing
    assert not dead, f"paths named but not in the repository: {dead}"


HISTORY = re.compile(
    r"issue #?\d+|\(#\d+\)|this session|older commit|interleaved with|goal not met|the issue'?s",
    re.IGNORECASE,
)


def test_the_text_speaks_of_the_software_not_of_its_making() -> None:
    """README, docs and code comments describe what the software does; dated measurements and the
    story of how a number was reached belong in benchmarks/RESULTS.md."""
    found = {}
    for path in _files():
        if path.name == "RESULTS.md" or path == Path(__file__).resolve():
            continue
        hits = [m.group(0) for m in HISTORY.finditer(path.read_text(encoding="utf-8"))]
        if hits:
            found[str(path.relative_to(ROOT))] = hits
    assert not found, f"development history in the project's text: {found}"
