"""The table `bench report` prints: one column per run, one row per figure of its summary.json."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

# (label, summary key, scale, unit): the rows, in reading order; a run without a key shows a dash.
ROWS: tuple[tuple[str, str, float, str], ...] = (
    ("driver", "driver", 1.0, ""),
    ("cycles", "cycles", 1.0, ""),
    ("simulated", "duration_s", 1.0, "s"),
    ("arrival", "arrival_s", 1.0, "s"),
    ("peak tracking error", "peak_container_error_m", 1e3, "mm"),
    ("final tracking error", "final_container_error_m", 1e3, "mm"),
    ("peak phi, pendulum model", "peak_phi_model_rad", 1.0, "rad"),
    ("peak phi, formula 38", "peak_phi_formula38_rad", 1.0, "rad"),
    ("peak phi, true slope", "peak_phi_true_rad", 1.0, "rad"),
    ("residual phi, true slope", "residual_phi_true_rad", 1.0, "rad"),
    ("real-time factor", "real_time_factor", 1.0, "x"),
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
        return str(len(value)) if all(isinstance(v, str) for v in value) else f"{max(value) * scale:.4g}"
    if isinstance(value, float):
        return f"{value * scale:.4g}"
    return str(value)


def render(summaries: list[tuple[str, dict[str, Any]]]) -> str:
    """A markdown table: rows are figures, columns are runs (named by folder)."""
    header = "| | " + " | ".join(name for name, _ in summaries) + " |"
    lines = [header, "|---" * (len(summaries) + 1) + "|"]
    for label, key, scale, unit in ROWS:
        if not any(key in s for _, s in summaries):
            continue
        name = f"{label} [{unit}]" if unit else label
        lines.append(f"| {name} | " + " | ".join(_cell(s.get(key), scale) for _, s in summaries) + " |")
    return "\n".join(lines)


def newest_run(root: Path) -> Path:
    runs = sorted((p.parent for p in Path(root).glob("*/summary.json")), key=lambda p: (p / "summary.json")
                  .stat().st_mtime)
    if not runs:
        raise ReportError(f"{root}: no run folders with a summary.json")
    return runs[-1]
