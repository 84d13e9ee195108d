"""JUnit XML for CI systems that read test reports rather than exit codes (Jenkins, GitLab,
GitHub Actions' reporters): `bench run --junit FILE` writes one testcase per gate of the verdict,
`bench campaign --junit FILE` one testcase per point. Written with the standard library from what
the run or campaign already returned (summary.json's verdict, the campaign's rows); a command that
refused its input (exit 2) writes none.

A gate not held is a <failure> whose message carries the measured value, the limit and the unit (SI,
as in summary.json) with the margin (negative: beyond the limit, `GateRow.margin`); a check that
could not be made (a point that raised, a run stopped by a signal) is an <error>; a point a stopped
campaign never ran is <skipped>.
"""

from __future__ import annotations

import math
import re
import signal
import xml.etree.ElementTree as ET
from dataclasses import dataclass, replace
from datetime import UTC, datetime
from pathlib import Path

from bench.run.signals import EXIT_CODES

#: exit code of a run stopped by a signal -> the signal
SIGNAL_OF_EXIT = {code: signal.Signals(s) for s, code in EXIT_CODES.items()}
OUTCOMES = ("passed", "failure", "error", "skipped")


@dataclass(frozen=True)
class Case:
    """One <testcase>: passed, or with a failure, an error or skipped, its one-line message, a
    type (what kind of failure) and a body (the details behind the message)."""

    name: str
    classname: str
    time: float = 0.0
    outcome: str = "passed"  # one of OUTCOMES
    message: str = ""
    kind: str = ""
    text: str = ""


def number(x: float | None) -> str:
    """A value in a message: six significant digits, SI as summary.json has it."""
    if x is None:
        return "—"
    return f"{x:.6g}"


def gate_text(
    measured: float | None,
    limit: float | None,
    unit: str | None,
    margin: float | None,
    note: str = "",
) -> str:
    """One gate's numbers in one line: measured, limit, unit, margin (and why, if noted)."""
    u = "" if unit in (None, "", "1") else f" {unit}"
    got = "not measured" if measured is None else f"measured {number(measured)}{u}"
    text = f"{got}, limit {number(limit)}{u}"
    if margin is not None and math.isfinite(margin):
        text += f" (margin {number(margin)}{u})"
    return text + (f": {note}" if note else "")


def suite_element(
    name: str, cases: list[Case], time: float, properties: dict[str, object]
) -> ET.Element:
    """A <testsuites> holding one <testsuite> of `cases`; the counts are those of the cases."""
    counts = {o: sum(c.outcome == o for c in cases) for o in OUTCOMES}
    attrs = {
        "tests": str(len(cases)),
        "failures": str(counts["failure"]),
        "errors": str(counts["error"]),
        "skipped": str(counts["skipped"]),
        "time": f"{time:.3f}",
    }
    root = ET.Element("testsuites", {"name": _clean(name), **attrs})
    suite = ET.SubElement(
        root,
        "testsuite",
        {
            "name": _clean(name),
            **attrs,
            "timestamp": datetime.now(UTC).isoformat(timespec="seconds"),
        },
    )
    props = ET.SubElement(suite, "properties")
    for key, value in properties.items():
        ET.SubElement(props, "property", {"name": key, "value": _clean(str(value))})
    for c in cases:
        case = ET.SubElement(
            suite,
            "testcase",
            {"classname": _clean(c.classname), "name": _clean(c.name), "time": f"{c.time:.3f}"},
        )
        if c.outcome != "passed":
            child = ET.SubElement(
                case, c.outcome, {"message": _clean(c.message), "type": _clean(c.kind)}
            )
            if c.text:
                child.text = _clean(c.text)
    return root


def write(path: str | Path, root: ET.Element) -> Path:
    """The document as UTF-8 with its declaration, indented for a reader."""
    tree = ET.ElementTree(root)
    ET.indent(tree)
    p = Path(path)
    with p.open("wb") as f:
        tree.write(f, encoding="utf-8", xml_declaration=True)
        f.write(b"\n")
    return p


#: what XML 1.0 cannot carry: most control characters, surrogates, U+FFFE and U+FFFF
_NOT_XML = re.compile("[^\t\n\r\x20-\ud7ff\ue000-\ufffd\U00010000-\U0010ffff]")


def _clean(text: str) -> str:
    """A name or a reason may hold characters XML cannot carry: shown escaped (as `repr` does)."""
    return _NOT_XML.sub(lambda m: repr(m.group())[1:-1], text)


# --- bench run ---------------------------------------------------------------------------------


def run_cases(scenario: str, code: int, summary: dict | None) -> list[Case]:
    """A run's testcases: one per gate, a fault the verdict has no no_fault gate for, and a signal
    that stopped the run (an error); a run stopped before its motion is that error alone."""
    classname = f"bench.run.{scenario}"
    stopped = SIGNAL_OF_EXIT.get(code)
    if summary is None:
        if stopped is None:
            return []
        why = f"stopped by {stopped.name} before the motion started; nothing written"
        return [Case("interrupted", classname, 0.0, "error", why, stopped.name)]
    faults = list(summary.get("faults") or [])
    cases = [_gate_case(classname, g, summary) for g in summary["verdict"]["gates"]]
    if faults and not any(g["gate"] == "no_fault" for g in summary["verdict"]["gates"]):
        cases.append(
            Case("fault", classname, 0.0, "failure", _fault_line(faults), "fault", _faults(summary))
        )
    if stopped is not None:
        why = (
            f"stopped by {stopped.name} at t = {summary.get('duration_s', 0.0):.3f} s; drives "
            "quick-stopped, outputs complete"
        )
        cases.append(Case("interrupted", classname, 0.0, "error", why, stopped.name))
    wall = summary.get("total_wall_time_s") or 0.0
    spread = wall / len(cases) if cases else 0.0  # the gates share one run: its time, evenly
    return [replace(c, time=spread) for c in cases]


def _gate_case(classname: str, g: dict, summary: dict) -> Case:
    if g["passed"]:
        return Case(g["gate"], classname)
    if g["gate"] == "no_fault":
        faults = list(summary.get("faults") or [])
        message = _fault_line(faults) if faults else (g.get("note") or "the run did not finish")
        return Case(g["gate"], classname, 0.0, "failure", message, "fault", _faults(summary))
    message = gate_text(g["measured"], g["limit"], g["unit"], g.get("margin"), g.get("note", ""))
    return Case(g["gate"], classname, 0.0, "failure", message, "gate", g["model"])


def _fault_line(faults: list[str]) -> str:
    return f"{len(faults)} fault{'s' if len(faults) != 1 else ''}: {faults[0]}"


def _faults(summary: dict) -> str:
    """Every fault of the run, and where an injected one was sent and detected."""
    lines = list(summary.get("faults") or [])
    f = summary.get("fault")
    if f and f.get("detected"):
        lines.append(
            f"injected {f['fault']} at SYNC {f['injected']['sync']}, detected at SYNC "
            f"{f['detected']['sync']}: {f['detected']['reason']}"
        )
    stopped = f"interrupted by {summary['interrupted_by']}" if summary.get("interrupted_by") else ""
    if stopped and stopped not in lines:  # the loop logs its interruption as a fault
        lines.append(stopped)
    return "\n".join(lines)


def write_run(
    path: str | Path, scenario: str, code: int, summary: dict | None, run_dir: Path | None = None
) -> Path:
    """`bench run --junit`: one testsuite named after the scenario."""
    cases = run_cases(scenario, code, summary)
    props: dict[str, object] = {"exit_code": code}
    if summary is not None:
        props |= {"scenario_file": summary.get("scenario_file"), "driver": summary.get("driver")}
    if run_dir is not None:
        props["run"] = run_dir
    wall = (summary or {}).get("total_wall_time_s") or 0.0
    return write(path, suite_element(scenario, cases, wall, props))


# --- bench campaign ----------------------------------------------------------------------------


def point_name(index: int, values: dict) -> str:
    """`#3 container.fill_depth=0.06 driver=can`: the point's index and its values as written."""

    def text(v) -> str:
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, float):
            return f"{v:.12g}"  # 0.09, not linspace's 0.09000000000000001
        return str(v)

    return " ".join([f"#{index}", *(f"{k}={text(v)}" for k, v in values.items())])


def point_case(classname: str, index: int, values: dict, row: dict | None) -> Case:
    """One point: passed, failed (which gates, their values and limits, or the run's reason),
    an error (its reason), or skipped when it has no row (the campaign was stopped first)."""
    name = point_name(index, values)
    if row is None:
        return Case(name, classname, 0.0, "skipped", "not run: the campaign was interrupted")
    time = row.get("wall_s") or 0.0
    where = f"run {row['run']}" if row.get("run") else ""
    gates = row.get("gates") or {}
    lines = [
        f"{g}: {'PASS' if v['passed'] else 'FAIL'} "
        + gate_text(v.get("value"), v.get("limit"), v.get("unit"), v.get("margin"))
        for g, v in gates.items()
    ]
    body = "\n".join([where, *lines, *(row.get("faults") or [])]).strip()
    status = row.get("status")
    if status == "pass":
        return Case(name, classname, time)
    if status == "error":
        return Case(name, classname, time, "error", row.get("reason") or "error", "error", body)
    failed = [
        f"{g}: " + gate_text(v.get("value"), v.get("limit"), v.get("unit"), v.get("margin"))
        for g, v in gates.items()
        if not v["passed"]
    ]
    message = ("gates failed: " + "; ".join(failed)) if failed else (row.get("reason") or "failed")
    return Case(name, classname, time, "failure", message, "gate" if failed else "fault", body)


def write_campaign(path: str | Path, campaign, result) -> Path:
    """`bench campaign --junit`: one testsuite named after the campaign, a testcase per point in
    the campaign's order, and an error when the campaign was interrupted."""
    classname = f"bench.campaign.{campaign.name}"
    rows = {r["index"]: r for r in result.rows}
    cases = [point_case(classname, p.index, p.values, rows.get(p.index)) for p in campaign.points]
    if result.interrupted:
        missing = len(campaign.points) - len(rows)
        why = (
            f"interrupted by SIGINT: {missing} of {len(campaign.points)} points not run; run the "
            "same command to go on"
        )
        cases.append(Case("interrupted", classname, 0.0, "error", why, "SIGINT"))
    props = {
        "campaign_file": campaign.file,
        "points": len(campaign.points),
        "ran": result.ran,
        "cached": result.cached,
        "folder": result.folder,
    }
    return write(path, suite_element(campaign.name, cases, result.wall_s, props))
