"""`bench replicate`: the project's replication report of the paper (report.md and report.json),
summarised.

The full report goes to its files; the terminal gets one screen: counts of reproduced / flagged /
reference-only entries, the flagged ids, whether the golden file still holds, and how long it took.
"""

from __future__ import annotations

import argparse
import json
import textwrap
import time
from pathlib import Path

from bench.cli.paths import output_file, output_folder
from bench.replication import golden
from bench.replication.registry import Entry, collect


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--out", type=output_folder(), default="runs/replication", help="output folder")
    p.add_argument(
        "--update",
        action="store_true",
        help="rewrite the golden file with this run (a deliberate act: say why in the commit "
        "message)",
    )
    p.add_argument(
        "--golden",
        type=output_file("golden file"),
        default=str(golden.GOLDEN),
        help="golden file to compare with or to --update",
    )


def _fmt(v: float | str | None) -> str:
    if v is None:
        return "—"
    if isinstance(v, float):
        return f"{v:.6g}"
    return str(v)


def render_markdown(entries: list[Entry]) -> str:
    verdict = {True: "yes", False: "**no**", None: "n/a"}
    lines = [
        "# Replication report",
        "",
        "Every number the paper prints that this project recomputes, from `bench replicate`.",
        "`agrees` is judged against the tolerance stated in the note; `n/a` where the paper "
        "prints no value;",
        "`input` where the value is one the paper gives and the project takes (never an "
        "agreement).",
        "`pin` is how far the computed value may move before the golden test calls it moved.",
        "",
        "| id | quantity | paper | computed | unit | agrees | note | pin |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for e in entries:
        v = "input" if e.input else verdict[e.agrees]
        lines.append(
            f"| `{e.id}` | {e.quantity} | {_fmt(e.paper_value)} | {_fmt(e.computed_value)} | "
            f"{e.unit} | {v} | {e.note} | {golden._describe(e.pin)} |"
        )
    c = counts(entries)
    lines += [
        "",
        f"{len(entries)} entries: {c['reproduced']} reproduced, {c['flagged']} flagged, "
        f"{c['reference-only']} reference-only ({c['inputs']} of them inputs).",
    ]
    return "\n".join(lines) + "\n"


def counts(entries: list[Entry]) -> dict[str, int]:
    c = {"reproduced": 0, "flagged": 0, "reference-only": 0}
    for e in entries:
        c[e.verdict] += 1
    c["inputs"] = sum(e.input for e in entries)
    return c


def summary(entries: list[Entry], seconds: float, out: Path, golden_lines: list[str]) -> str:
    """The one screen the command prints."""
    c = counts(entries)
    flagged = [e.id for e in entries if e.agrees is False]
    lines = [
        f"bench replicate: {len(entries)} entries in {seconds:.1f} s",
        f"  reproduced      {c['reproduced']:4d}",
        f"  flagged         {c['flagged']:4d}",
        f"  reference-only  {c['reference-only']:4d}  ({c['inputs']} inputs, the rest without a "
        "printed value)",
        f"flagged ({len(flagged)}):",
    ]
    lines += textwrap.wrap(
        ", ".join(flagged), 110, initial_indent="  ", subsequent_indent="  "
    ) or ["  none"]
    lines += golden_lines
    lines.append(f"full report: {out / 'report.md'} and {out / 'report.json'}")
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    t0 = time.perf_counter()
    entries = collect()
    seconds = time.perf_counter() - t0
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "report.json").write_text(json.dumps([e.as_dict() for e in entries], indent=2) + "\n")
    (out / "report.md").write_text(render_markdown(entries))
    path = Path(args.golden)
    if path.is_absolute() and path.is_relative_to(Path.cwd()):
        path = path.relative_to(Path.cwd())
    before = golden.moved(entries, golden.load(path)) if path.exists() else None
    if args.update:
        golden.write(entries, path)
        lines = [
            f"golden file {path} rewritten: {len(before) if before is not None else len(entries)} "
            "entries changed (say why in the commit message)"
        ]
        lines += [f"  {m}" for m in (before or [])[:10]]
    elif before is None:
        lines = [f"golden file {path} missing: `bench replicate --update` writes it"]
    elif before:
        lines = [
            f"golden file {path}: {len(before)} entries moved (accept with --update and a reason):"
        ]
        lines += [f"  {m}" for m in before[:10]] + (
            [f"  ... and {len(before) - 10} more"] if len(before) > 10 else []
        )
    else:
        lines = [f"golden file {path}: every entry within its pin"]
    print(summary(entries, seconds, out, lines))
    return 0
