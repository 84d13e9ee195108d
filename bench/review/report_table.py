"""The table `bench report` prints: one column per run, one row per figure of its summary.json."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from bench.run.summary import slosh_figure, spill_margins

# (label, summary key, scale, unit): the fixed rows, in reading order; a run without a key shows a
# dash. The keys are those of `bench.run.summary.Summary`. The slosh rows come from each run's
# "slosh_rad" with the labels its summary gives them (model and equation named).
HEAD_ROWS: tuple[tuple[str, str, float, str], ...] = (
    ("robot", "robot", 1.0, ""),
    ("driver", "driver", 1.0, ""),
    ("--set", "overrides", 1.0, ""),
    ("cycles", "cycles", 1.0, ""),
    ("simulated", "duration_s", 1.0, "s"),
    ("timing", "timing_method", 1.0, ""),
    ("planned arrival", "arrival_s", 1.0, "s"),
    ("motion time", "motion_time_s", 1.0, "s"),
    (
        "peak phi, the min-time plan in its own model (eq. 18)",
        "min_time_plan.peak_phi_rad",
        1.0,
        "rad",
    ),
    (
        "residual phi, the min-time plan in its own model (eq. 18)",
        "min_time_plan.residual_phi_rad",
        1.0,
        "rad",
    ),
    ("peak tracking error, carried frame (simulated)", "peak_container_error_m", 1e3, "mm"),
    ("final tracking error, carried frame (simulated)", "final_container_error_m", 1e3, "mm"),
)
TAIL_ROWS: tuple[tuple[str, str, float, str], ...] = (
    ("real-time factor (unpaced loop)", "real_time_factor", 1.0, "x"),
    ("faults", "faults", 1.0, ""),
)


class ReportError(ValueError):
    """A run folder without a readable summary.json."""


def load_summary(run_dir: Path) -> dict[str, Any]:
    path = Path(run_dir) / "summary.json"
    try:
        return json.loads(path.read_text())
    except FileNotFoundError:
        raise ReportError(f"{run_dir}: no summary.json (not a run folder?)") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise ReportError(f"{path}: not valid JSON: {exc}") from None


def _cell(value: Any, scale: float) -> str:
    if value is None:
        return "—"
    if isinstance(value, list):
        return (
            str(len(value))
            if all(isinstance(v, str) for v in value)
            else f"{max(value) * scale:.4g}"
        )
    if isinstance(value, float):
        return f"{value * scale:.4g}"
    return str(value)


def _slosh_rows(summaries: list[tuple[str, dict[str, Any]]]) -> list[tuple[str, list[str]]]:
    names: list[str] = []
    for _, s in summaries:
        names += [n for n in (s.get("slosh_rad") or {}) if n not in names]
    rows = []
    for n in names:
        label = next(
            (
                s.get("slosh_labels", {}).get(n)
                for _, s in summaries
                if s.get("slosh_labels", {}).get(n)
            ),
            n,
        )
        for what in ("peak", "residual"):
            cells = [_cell((slosh_figure(s, n) or {}).get(what), 1.0) for _, s in summaries]
            rows.append((f"{what} phi, {label} [rad]", cells))
    return rows


def _verdict(s: dict[str, Any]) -> str:
    v = s.get("verdict")
    if v is None:
        return "—"
    failed = [g["gate"] for g in v.get("gates", []) if not g.get("passed")]
    return "PASS" if not failed else "FAIL: " + ", ".join(failed)


def _special(key: str, s: dict[str, Any]) -> Any:
    if "." in key:  # a nested figure: "section.key"
        head, rest = key.split(".", 1)
        inner = s.get(head)
        return _special(rest, inner) if isinstance(inner, dict) else None
    if key == "overrides":
        return " ".join(s.get("overrides") or []) or None
    if key == "real_time_factor" and s.get("options", {}).get("realtime"):
        return "paced"
    return s.get(key)


def render(summaries: list[tuple[str, dict[str, Any]]]) -> str:
    """A markdown table: rows are figures, columns are runs (named by folder)."""
    header = "| | " + " | ".join(name for name, _ in summaries) + " |"
    lines = [header, "|---" * (len(summaries) + 1) + "|"]

    def add(label: str, unit: str, cells: list[str]) -> None:
        if all(c == "—" for c in cells):
            return
        lines.append(f"| {label}{f' [{unit}]' if unit else ''} | " + " | ".join(cells) + " |")

    for label, key, scale, unit in HEAD_ROWS:
        add(label, unit, [_cell(_special(key, s), scale) for _, s in summaries])
    for label, cells in _slosh_rows(summaries):
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    add(
        "min spill margin, plant at the wall",
        "mm",
        [_cell(spill_margins(s)[0], 1e3) for _, s in summaries],
    )
    for label, key, scale, unit in TAIL_ROWS:
        add(label, unit, [_cell(_special(key, s), scale) for _, s in summaries])
    add("verdict ([accept] gates)", "", [_verdict(s) for _, s in summaries])
    return "\n".join(lines)
