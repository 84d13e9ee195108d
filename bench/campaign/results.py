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


LINE_STYLES = ("-", "--", ":", "-.")
MARKERS = ("o", "s", "^", "D", "v", "P")


def plot_gates(rows: list[dict], axes: dict[str, list], path: Path) -> Path | None:
    """`gates_figure` saved to `path` (None: nothing to plot)."""
    from bench.record.plot_common import plt

    fig = gates_figure(rows, axes)
    if fig is None:
        return None
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)
    return path


def gates_figure(rows: list[dict], axes: dict[str, list]):
    """Each measured gate (with its limit) against the first numeric axis, its unit on the x
    label; one line per combination of the other axes: a colour per value of the first of them,
    a line style and an open marker per value of the second (a third takes the markers), so
    lines that lie on each other stay told apart (e.g. peak slosh and spill margin against fill
    depth, a colour per timing method, a dash and marker per damping law). The legend names each
    value once, by its axis. Count gates (no_fault) are the table's."""
    from itertools import product

    from matplotlib.lines import Line2D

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
    by_marker = 2 if len(others) > 2 else 1  # the axis whose values the markers tell apart

    def style(combo: tuple) -> dict:
        colour = f"C{levels[0].index(combo[0]) % 10}" if combo else "C0"
        dash = LINE_STYLES[levels[1].index(combo[1]) % len(LINE_STYLES)] if len(combo) > 1 else "-"
        m = levels[by_marker].index(combo[by_marker]) if len(combo) > by_marker else 0
        return {"color": colour, "ls": dash, "marker": MARKERS[m % len(MARKERS)]}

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
            ax.plot(
                [r["values"][x_key] for r in sel],
                [r["gates"][g]["value"] for r in sel],
                ms=6,
                mfc="none",
                lw=1.2,
                label=", ".join(f"{_short(k)} = {v}" for k, v in zip(others, combo, strict=True))
                or None,
                **style(combo),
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
    if others:  # a column per axis, each value once (blank rows even the columns out)
        rows_n = max(len(lv) for lv in levels)
        handles = []
        for i, k in enumerate(others):
            for j, v in enumerate(levels[i]):
                kind = {"color": f"C{j % 10}", "ls": "-"} if i == 0 else {"color": "0.35"}
                if i == 1:
                    kind["ls"] = LINE_STYLES[j % len(LINE_STYLES)]
                if i == by_marker:
                    kind |= {"marker": MARKERS[j % len(MARKERS)], "mfc": "none", "ms": 6}
                handles.append(Line2D([], [], lw=1.2, label=f"{_short(k)} = {v}", **kind))
            handles += [Line2D([], [], alpha=0.0, label=" ")] * (rows_n - len(levels[i]))
        fig.legend(
            handles=handles,
            loc="lower center",
            bbox_to_anchor=(0.5, 1.0),
            ncol=len(others),
            fontsize=8,
            handlelength=4,
            frameon=False,
        )
    axs[-1, 0].set_xlabel(axis_column(x_key, rows[0]["values"][x_key]) if rows else x_key)
    fig.tight_layout()
    return fig


def _short(key: str) -> str:
    return key.split(".")[-1]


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
