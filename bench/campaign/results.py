"""A campaign's rows as one table (CSV through Python's `csv` module, and Markdown), its summary
(pass/fail counts, the worst runs per gate) and the plots a reviewer wants (each gate's measured
value against the first numeric axis, a line per combination of the other axes)."""

from __future__ import annotations

import math
from pathlib import Path


def table(rows: list[dict]) -> list[dict]:
    """One row per run: the varied values, every gate's measured value and verdict, status,
    times, folder."""
    flat = []
    for r in rows:
        d = {
            "index": r.get("index"),
            **{axis_column(k, v): v for k, v in r.get("values", {}).items()},
            "status": r.get("status"),
            "reason": r.get("reason"),
        }
        for g, v in (r.get("gates") or {}).items():
            d[gate_column(g, v.get("unit"))] = v.get("value")
            d[f"{g}_passed"] = v.get("passed")
        d |= {
            "wall_s": r.get("wall_s"),
            "loop_s": r.get("loop_s"),
            "run": r.get("run"),
            "key": r.get("key"),
        }
        d |= {k: v for k, v in (r.get("seeds") or {}).items()}
        flat.append(d)
    return flat


def columns(flat: list[dict]) -> list[str]:
    out: list[str] = []
    for d in flat:
        out += [k for k in d if k not in out]
    return out


def axis_column(key: str, value) -> str:
    """A numeric scenario axis's column names the unit its values are written in."""
    if not _num(value) or "." not in key:
        return key
    from scenarios.overrides import field_meta

    unit = field_meta(*key.split(".", 1)).get("unit", "1")
    return key if unit == "1" else f"{key} [{unit}]"


def gate_column(gate: str, unit: str | None) -> str:
    return f"{gate} [{unit}]" if unit else gate


def gate_names(rows: list[dict]) -> list[str]:
    names: list[str] = []
    for r in rows:
        for g in r.get("gates") or {}:
            if g not in names:
                names.append(g)
    return names


def gate_unit(rows: list[dict], gate: str) -> str | None:
    """The unit the rows report `gate` in (the first row that has it)."""
    return next(
        (r["gates"][gate].get("unit") for r in rows if gate in (r.get("gates") or {})), None
    )


def summarise(rows: list[dict], worst: int = 3) -> dict:
    counts = {s: sum(r.get("status") == s for r in rows) for s in ("pass", "fail", "error")}
    per_gate = {}
    for g in gate_names(rows):
        # worst first: the smallest margin to the limit, in the verdict's own direction
        # (GateRow.margin)
        have = [
            r
            for r in rows
            if r.get("gates")
            and g in r["gates"]
            and _num(r["gates"][g].get("value"))
            and _num(r["gates"][g].get("margin"))
        ]
        ordered = sorted(have, key=lambda r: r["gates"][g]["margin"])
        per_gate[g] = {
            "failed": sum(
                not r["gates"][g]["passed"] for r in rows if r.get("gates") and g in r["gates"]
            ),
            "unit": gate_unit(rows, g),
            "worst": [
                {
                    "index": r["index"],
                    "values": r["values"],
                    "value": r["gates"][g]["value"],
                    "run": r.get("run"),
                }
                for r in ordered[:worst]
            ],
        }
    errors = [
        {"index": r.get("index"), "values": r.get("values"), "reason": r.get("reason")}
        for r in rows
        if r.get("status") == "error"
    ]
    return {"runs": len(rows), **counts, "gates": per_gate, "errors": errors}


def _num(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def markdown(rows: list[dict]) -> str:
    flat = table(rows)
    if not flat:
        return "(no runs)\n"
    cols = [c for c in columns(flat) if c not in ("key", "run") and not str(c).endswith("_passed")]
    gates = gate_names(rows)
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    for r in flat:
        cells = []
        for c in cols:
            gate = c.split(" [")[0]
            mark = " FAIL" if gate in gates and r.get(f"{gate}_passed") is False else ""
            cells.append(_cell(r.get(c)) + mark)
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def _cell(v) -> str:
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "—"
    if isinstance(v, float):
        return f"{v:.4g}"
    return str(v).replace("|", "\\|")


def write_tables(rows: list[dict], folder: Path) -> tuple[Path, Path]:
    import csv as csv_module

    csv, md = folder / "results.csv", folder / "results.md"
    flat = table(rows)
    with csv.open("w", newline="") as f:
        w = csv_module.DictWriter(f, fieldnames=columns(flat), restval="")
        w.writeheader()
        w.writerows(flat)
    md.write_text(markdown(rows))
    return csv, md


def plot_gates(rows: list[dict], axes: dict[str, list], path: Path) -> Path | None:
    """Each measured gate (with its limit) against the first numeric axis; one line per
    combination of the other axes, coloured by the first of them and dashed by the second (e.g.
    peak slosh and spill margin against fill depth, a colour per timing method, a dash per
    damping law). Count gates (no_fault) are the table's."""
    from itertools import product

    from bench.record.plot_common import plt

    numeric = [k for k, vs in axes.items() if all(_num(v) for v in vs) and len(vs) > 1]
    if not numeric:
        return None
    x_key, others = numeric[0], [k for k in axes if k != numeric[0]]
    gates = [
        g
        for g in gate_names(rows)
        if any(_num((r.get("gates") or {}).get(g, {}).get("value")) for r in rows)
        and gate_unit(rows, g) != "count"
    ]
    if not gates:
        return None
    levels = [sorted({str(r["values"].get(k)) for r in rows}) for k in others]
    styles = ("-", "--", ":", "-.")
    fig, axs = plt.subplots(
        len(gates), 1, figsize=(8, 2.8 * len(gates)), squeeze=False, sharex=True
    )
    for ax, g in zip(axs[:, 0], gates, strict=True):
        for combo in product(*levels) if others else [()]:
            sel = [
                r
                for r in rows
                if all(str(r["values"].get(k)) == v for k, v in zip(others, combo, strict=True))
                and _num((r.get("gates") or {}).get(g, {}).get("value"))
            ]
            if not sel:
                continue
            sel.sort(key=lambda r: r["values"][x_key])
            colour = f"C{levels[0].index(combo[0]) % 10}" if combo else "C0"
            dash = styles[levels[1].index(combo[1]) % len(styles)] if len(combo) > 1 else "-"
            ax.plot(
                [r["values"][x_key] for r in sel],
                [r["gates"][g]["value"] for r in sel],
                marker="o",
                ms=3,
                color=colour,
                ls=dash,
                label=", ".join(
                    f"{k.split('.')[-1]} = {v}" for k, v in zip(others, combo, strict=True)
                )
                or None,
            )
        limit = next(
            (
                r["gates"][g]["limit"]
                for r in rows
                if r.get("gates") and g in r["gates"] and _num(r["gates"][g].get("limit"))
            ),
            None,
        )
        if limit is not None:
            ax.axhline(limit, color="k", lw=0.8, ls="--")
            ax.annotate(
                "limit",
                (1.0, limit),
                xycoords=("axes fraction", "data"),
                ha="right",
                va="bottom",
                fontsize=7,
            )
        ax.set_ylabel(f"{g} [{gate_unit(rows, g) or ''}]")
        ax.grid(alpha=0.3)
    axs[0, 0].legend(
        fontsize=7, loc="upper center", bbox_to_anchor=(0.5, 1.45), ncol=2, frameon=False
    )
    axs[-1, 0].set_xlabel(f"{x_key} (as written in the scenario)")
    fig.tight_layout()
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)
    return path


def worst_text(summary: dict) -> str:
    lines = [
        f"{summary['runs']} runs: {summary['pass']} passed, {summary['fail']} failed, "
        f"{summary['error']} errors"
    ]
    for g, d in summary["gates"].items():
        worst = ", ".join(
            f"#{w['index']} {_values(w['values'])} = {w['value']:.4g}" for w in d["worst"]
        )
        lines.append(f"  {g:<16} {d['failed']} failed; worst: {worst or '—'} [{d['unit']}]")
    for e in summary["errors"]:
        lines.append(f"  error #{e['index']} {_values(e['values'])}: {e['reason']}")
    return "\n".join(lines)


def _values(v: dict) -> str:
    return "(" + ", ".join(f"{k.split('.')[-1]}={_cell(x)}" for k, x in v.items()) + ")"


def write_report(rows: list[dict], axes: dict[str, list], folder: Path) -> tuple[dict, list[Path]]:
    """What `bench campaign` and `bench report CAMPAIGN_DIR` both write: the table (CSV,
    Markdown) and the gates' plot; returns the summary and the files written."""
    csv, md = write_tables(rows, folder)
    plot = plot_gates(rows, axes, folder / "gates.png")
    return summarise(rows), [csv, md] + ([plot] if plot else [])
