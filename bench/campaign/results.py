"""A campaign's rows as one table (CSV through pandas, and Markdown), its summary (pass/fail counts, the worst runs
per gate) and the plots a reviewer wants (each gate's measured value against the first numeric axis, one line
per value of the first word axis)."""

from __future__ import annotations

import math
from pathlib import Path

GATE_WORST = {"spill_margin": min}          # smaller is worse; every other gate: larger is worse


def table(rows: list[dict]):
    """One row per run: the varied values, every gate's measured value and verdict, status, times, folder."""
    import pandas as pd

    flat = []
    for r in rows:
        d = {"index": r.get("index"), **{k: v for k, v in r.get("values", {}).items()},
             "status": r.get("status"), "reason": r.get("reason")}
        for g, v in (r.get("gates") or {}).items():
            d[f"{g}"] = v.get("value")
            d[f"{g}_passed"] = v.get("passed")
        d |= {"wall_s": r.get("wall_s"), "loop_s": r.get("loop_s"), "run": r.get("run"), "key": r.get("key")}
        d |= {k: v for k, v in (r.get("seeds") or {}).items()}
        flat.append(d)
    return pd.DataFrame(flat)


def gate_names(rows: list[dict]) -> list[str]:
    names: list[str] = []
    for r in rows:
        for g in r.get("gates") or {}:
            if g not in names:
                names.append(g)
    return names


def summarise(rows: list[dict], worst: int = 3) -> dict:
    counts = {s: sum(r.get("status") == s for r in rows) for s in ("pass", "fail", "error")}
    per_gate = {}
    for g in gate_names(rows):
        have = [r for r in rows if r.get("gates") and g in r["gates"] and _num(r["gates"][g].get("value"))]
        pick = GATE_WORST.get(g, max)
        ordered = sorted(have, key=lambda r: r["gates"][g]["value"], reverse=pick is max)
        per_gate[g] = {"failed": sum(not r["gates"][g]["passed"] for r in rows if r.get("gates") and g in r["gates"]),
                       "unit": next((r["gates"][g].get("unit") for r in have), None),
                       "worst": [{"index": r["index"], "values": r["values"], "value": r["gates"][g]["value"],
                                  "run": r.get("run")} for r in ordered[:worst]]}
    errors = [{"index": r.get("index"), "values": r.get("values"), "reason": r.get("reason")}
              for r in rows if r.get("status") == "error"]
    return {"runs": len(rows), **counts, "gates": per_gate, "errors": errors}


def _num(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def markdown(rows: list[dict]) -> str:
    df = table(rows)
    if df.empty:
        return "(no runs)\n"
    cols = [c for c in df.columns if c not in ("key", "run") and not str(c).endswith("_passed")]
    gates = gate_names(rows)
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    for _, r in df.iterrows():
        cells = []
        for c in cols:
            v = r[c]
            mark = ""
            if c in gates and f"{c}_passed" in df.columns and r[f"{c}_passed"] is False:
                mark = " FAIL"
            cells.append(_cell(v) + mark)
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def _cell(v) -> str:
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "—"
    if isinstance(v, float):
        return f"{v:.4g}"
    return str(v).replace("|", "\\|")


def write_tables(rows: list[dict], folder: Path) -> tuple[Path, Path]:
    csv, md = folder / "results.csv", folder / "results.md"
    table(rows).to_csv(csv, index=False)
    md.write_text(markdown(rows))
    return csv, md


def plot_gates(rows: list[dict], axes: dict[str, list], path: Path) -> Path | None:
    """Each gate's measured value (with its limit) against the first numeric axis, one line per value of the
    first word axis (e.g. peak slosh and spill margin against fill depth, one line per timing method)."""
    from bench.record.plot_common import plt

    numeric = [k for k, vs in axes.items() if all(_num(v) for v in vs) and len(vs) > 1]
    words = [k for k, vs in axes.items() if k not in numeric]
    gates = [g for g in gate_names(rows) if any(_num((r.get("gates") or {}).get(g, {}).get("value")) for r in rows)]
    if not numeric or not gates:
        return None
    x_key, line_key = numeric[0], (words[0] if words else None)
    fig, axs = plt.subplots(len(gates), 1, figsize=(8, 2.6 * len(gates)), squeeze=False, sharex=True)
    groups = sorted({str(r["values"].get(line_key)) for r in rows}) if line_key else ["all"]
    for ax, g in zip(axs[:, 0], gates, strict=True):
        for name in groups:
            sel = [r for r in rows if (line_key is None or str(r["values"].get(line_key)) == name)
                   and _num((r.get("gates") or {}).get(g, {}).get("value"))]
            sel.sort(key=lambda r: r["values"][x_key])
            if sel:
                ax.plot([r["values"][x_key] for r in sel], [r["gates"][g]["value"] for r in sel], "o-", ms=3,
                        label=f"{line_key} = {name}" if line_key else None)
        limit = next((r["gates"][g]["limit"] for r in rows if r.get("gates") and g in r["gates"]
                      and _num(r["gates"][g].get("limit"))), None)
        if limit is not None:
            ax.axhline(limit, color="k", lw=0.8, ls="--", label="limit")
        unit = next((r["gates"][g].get("unit") for r in rows if r.get("gates") and g in r["gates"]), "")
        ax.set_ylabel(f"{g} [{unit}]")
        ax.grid(alpha=0.3)
    axs[0, 0].legend(fontsize=7, loc="best")
    axs[-1, 0].set_xlabel(f"{x_key} (as written in the scenario)")
    fig.tight_layout()
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)
    return path


def worst_text(summary: dict) -> str:
    lines = [f"{summary['runs']} runs: {summary['pass']} passed, {summary['fail']} failed, {summary['error']} errors"]
    for g, d in summary["gates"].items():
        worst = ", ".join(f"#{w['index']} {_values(w['values'])} = {w['value']:.4g}" for w in d["worst"])
        lines.append(f"  {g:<16} {d['failed']} failed; worst: {worst or '—'} [{d['unit']}]")
    for e in summary["errors"]:
        lines.append(f"  error #{e['index']} {_values(e['values'])}: {e['reason']}")
    return "\n".join(lines)


def _values(v: dict) -> str:
    return "(" + ", ".join(f"{k.split('.')[-1]}={_cell(x)}" for k, x in v.items()) + ")"
