"""One folder per run: `runs/<scenario>/<run id>/`, written whole, with `latest` links; and finding
a run again.

A run id is the UTC time of the run and a short hash of what was run (the scenario's text and
overrides, the options), so two runs never share a folder and the same run asked twice is
recognisable. Files go into a hidden staging folder beside it and are renamed into place only when
every one was written, so an error while writing leaves no half-written run.
`runs/<scenario>/latest` and `runs/latest` link to the newest complete run.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

LATEST = "latest"


class RunFolderError(ValueError):
    """A path that is not a run folder, a file inside one, a scenario's runs, or `latest`."""


def run_id(fingerprint: dict, stamp: str | None = None) -> str:
    """`20261218T093000Z-1a2b3c4d`: the UTC time and the first 8 hex digits of the fingerprint's
    SHA-256."""
    stamp = stamp or time.strftime("%Y%m%dT%H%M%SZ", time.gmtime())
    digest = hashlib.sha256(
        json.dumps(fingerprint, sort_keys=True, default=str).encode()
    ).hexdigest()[:8]
    return f"{stamp}-{digest}"


def _link(link: Path, target: str) -> None:
    """Point `link` at `target` (relative), replacing an older link atomically."""
    tmp = link.with_name(f".{link.name}.tmp-{os.getpid()}")
    if tmp.is_symlink() or tmp.exists():
        tmp.unlink()
    tmp.symlink_to(target)
    os.replace(tmp, link)


@contextmanager
def staged_run_folder(out_root: Path, name: str, rid: str) -> Iterator[tuple[Path, str]]:
    """Yields (staging folder, the run id); on success the files are `out_root/name/<run id>/`
    and the `latest` links point there."""
    scenario_dir = Path(out_root) / name
    scenario_dir.mkdir(parents=True, exist_ok=True)
    stage = final = None
    for n in range(1, 1000):  # the same run twice within a second, in one process or several
        final = scenario_dir / (rid if n == 1 else f"{rid}-{n}")
        if final.exists():
            continue
        stage = scenario_dir / f".staging-{final.name}"
        try:
            stage.mkdir()  # atomic: the process that makes it owns the name
        except FileExistsError:
            continue
        break
    else:
        raise RunFolderError(f"{scenario_dir}: no free run folder name for {rid}")
    try:
        yield stage, final.name
        os.replace(stage, final)
        _link(scenario_dir / LATEST, final.name)
        _link(Path(out_root) / LATEST, f"{name}/{final.name}")
    finally:
        if stage.exists():
            shutil.rmtree(stage, ignore_errors=True)
        if scenario_dir.is_dir() and not any(scenario_dir.iterdir()):
            scenario_dir.rmdir()  # a first run that failed leaves no empty folder behind


def resolve_run(arg: str | Path, root: str | Path = "runs") -> Path:
    """The run folder a user means: a run folder, a file inside one, a scenario's folder (its
    latest run), `latest` (the newest run under `root`), or a path through a `latest` link."""
    p = Path(arg)
    if str(arg) == LATEST and not p.exists():
        p = Path(root) / LATEST
    if not p.exists() and not p.is_symlink():
        raise RunFolderError(
            f"{arg}: no such run folder or file (give a run folder, a file inside one, "
            f"runs/<scenario>, or 'latest')"
        )
    if p.is_file():
        p = p.parent
    if (p / "summary.json").is_file():
        return p.resolve()
    if (p / LATEST).exists():
        return (p / LATEST).resolve()
    raise RunFolderError(f"{arg}: not a run folder (it has no summary.json and no '{LATEST}' run)")


@dataclass(frozen=True)
class RunEntry:
    scenario: str
    folder: Path
    summary: dict

    @property
    def verdict(self) -> str:
        if (
            self.summary.get("kind") == "review"
        ):  # a reviewed log: whole, or incomplete (its warnings say why)
            return "partial" if self.summary.get("warnings") else "whole"
        v = self.summary.get("verdict")
        if v is None:
            return "—"
        return "PASS" if v.get("passed") else "FAIL"


def _age(run: Path) -> tuple[str, float]:
    """A run's place in time: its id's UTC second, then (runs of one second, whose ids end in
    different hashes) when its summary was written."""
    try:
        written = (run / "summary.json").stat().st_mtime
    except OSError:
        written = 0.0
    return run.name.split("-")[0], written


def list_runs(root: str | Path) -> list[RunEntry]:
    """Every complete run under `root`, oldest first per scenario."""
    out = []
    for scenario_dir in sorted(
        p for p in Path(root).glob("*") if p.is_dir() and not p.is_symlink()
    ):
        for run in sorted(
            (
                p
                for p in scenario_dir.iterdir()
                if p.is_dir() and not p.is_symlink() and not p.name.startswith(".")
            ),
            key=_age,
        ):
            try:
                summary = json.loads((run / "summary.json").read_text())
            except (OSError, ValueError):
                continue
            if summary.get("campaign") is not None and "recording" not in summary:
                continue  # a campaign's folder (`bench report` reads it), not a run
            out.append(RunEntry(scenario_dir.name, run, summary))
    return out


def clean_runs(root: str | Path, keep: int) -> list[Path]:
    """Remove all but the newest `keep` runs of each scenario (and leftover staging folders);
    returns what went."""
    if keep < 0:
        raise ValueError(f"--keep {keep}: must be >= 0")
    gone = []
    by_scenario: dict[str, list[RunEntry]] = {}
    for e in list_runs(root):
        by_scenario.setdefault(e.scenario, []).append(e)
    for entries in by_scenario.values():
        for e in entries[: max(0, len(entries) - keep)]:
            shutil.rmtree(e.folder)
            gone.append(e.folder)
    for stale in Path(root).glob("*/.staging-*"):
        shutil.rmtree(stale, ignore_errors=True)
        gone.append(stale)
    for link in [*Path(root).glob(f"*/{LATEST}"), Path(root) / LATEST]:
        if link.is_symlink() and not link.exists():
            link.unlink()
    return gone
