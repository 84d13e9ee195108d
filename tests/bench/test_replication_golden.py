"""Every number `bench replicate` reports is pinned: a fresh run against
bench/replication/golden.json.

One computation of the registry (about 90 s, most of it the timing study) is shared by every test
here. A failure names each entry that moved and how; if the move is meant, `bench replicate
--update` rewrites the golden file and the commit message says why.
"""

from __future__ import annotations

import json
import re

import pytest

from bench.cli import cmd_replicate, main
from bench.replication import collect, golden


@pytest.fixture(scope="module")
def entries():
    return collect()


def test_no_entry_moved_from_the_golden_file(entries) -> None:
    moved = golden.moved(entries, golden.load())
    assert not moved, (
        f"{len(moved)} replication entries moved from {golden.GOLDEN} (if meant: `bench replicate "
        "--update`, with the reason in the commit message):\n" + "\n".join(moved)
    )


def test_bench_replicate_prints_one_screen_and_writes_the_whole_report(
    entries, tmp_path, monkeypatch, capsys
) -> None:
    monkeypatch.setattr(cmd_replicate, "collect", lambda: entries)
    out, path = tmp_path / "rep", tmp_path / "golden.json"
    args = ["replicate", "--out", str(out), "--golden", str(path)]
    assert main(args) == 0
    assert "missing" in capsys.readouterr().out
    assert main([*args, "--update"]) == 0
    assert "rewritten" in capsys.readouterr().out
    assert (
        list(golden.load(path)) == [e.id for e in entries]
        and golden.moved(entries, golden.load(path)) == []
    )
    assert main(args) == 0
    screen = capsys.readouterr().out
    data = json.loads((out / "report.json").read_text())
    assert [d["id"] for d in data] == [e.id for e in entries]
    assert set(data[0]) == {
        "id",
        "quantity",
        "paper_value",
        "computed_value",
        "unit",
        "agrees",
        "input",
        "note",
        "pin",
    }
    md = (out / "report.md").read_text()
    assert all(f"`{d['id']}`" in md for d in data)
    assert len(screen.splitlines()) <= 40 and len(screen) < 4000, screen
    c = cmd_replicate.counts(entries)
    assert c["reproduced"] + c["flagged"] + c["reference-only"] == len(entries)
    for key in ("reproduced", "flagged", "reference-only"):
        assert re.search(rf"^  {key} +{c[key]}\b", screen, re.M), (key, screen)
    flagged = [e.id for e in entries if e.agrees is False]
    assert f"flagged ({len(flagged)}):" in screen and all(i in screen for i in flagged)
    assert "every entry within its pin" in screen
    assert re.match(
        rf"bench replicate: {len(entries)} entries in [0-9.]+ s$", screen.splitlines()[0]
    )
