"""Every number `bench replicate` reports is pinned: a fresh run against bench/replication/golden.json.

One computation of the registry (about 90 s, most of it the timing study) is shared by every test here. A
failure names each entry that moved and how; if the move is meant, `bench replicate --update` rewrites the
golden file and the commit message says why.
"""

from __future__ import annotations

import json

import pytest

from bench.cli import cmd_replicate, main
from bench.replication import collect, golden


@pytest.fixture(scope="module")
def entries():
    return collect()


def test_no_entry_moved_from_the_golden_file(entries) -> None:
    moved = golden.moved(entries, golden.load())
    assert not moved, (f"{len(moved)} replication entries moved from {golden.GOLDEN} (if meant: `bench replicate "
                       "--update`, with the reason in the commit message):\n" + "\n".join(moved))


def test_bench_replicate_prints_one_screen_and_writes_the_whole_report(entries, tmp_path, monkeypatch,
                                                                        capsys) -> None:
    monkeypatch.setattr(cmd_replicate, "collect", lambda: entries)
    out = tmp_path / "rep"
    assert main(["replicate", "--out", str(out)]) == 0
    data = json.loads((out / "report.json").read_text())
    assert [d["id"] for d in data] == [e.id for e in entries]
    assert set(data[0]) == {"id", "quantity", "paper_value", "computed_value", "unit", "agrees", "input", "note",
                            "pin"}
    md = (out / "report.md").read_text()
    assert all(f"`{d['id']}`" in md for d in data)
    screen = capsys.readouterr().out
    assert len(screen.splitlines()) <= 40 and len(screen) < 4000, screen
    c = cmd_replicate.counts(entries)
    assert c["reproduced"] + c["flagged"] + c["reference-only"] == len(entries)
    for key in ("reproduced", "flagged", "reference-only"):
        assert f"{key} {c[key]:5d}".replace("  ", " ") in " ".join(screen.split()) or str(c[key]) in screen
    flagged = [e.id for e in entries if e.agrees is False]
    assert all(i in screen for i in flagged) and f"flagged ({len(flagged)})" in screen
    assert "every entry within its pin" in screen and " s\n" in screen.splitlines()[0] + "\n"


def test_update_rewrites_the_golden_file_from_this_run(entries, tmp_path, monkeypatch, capsys) -> None:
    monkeypatch.setattr(cmd_replicate, "collect", lambda: entries)
    path = tmp_path / "golden.json"
    assert main(["replicate", "--out", str(tmp_path / "rep"), "--golden", str(path)]) == 0
    assert "missing" in capsys.readouterr().out
    assert main(["replicate", "--out", str(tmp_path / "rep"), "--golden", str(path), "--update"]) == 0
    assert "rewritten" in capsys.readouterr().out
    assert list(golden.load(path)) == [e.id for e in entries] and golden.moved(entries, golden.load(path)) == []
