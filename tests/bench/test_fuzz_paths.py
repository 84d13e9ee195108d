"""Every path and address option of every subcommand, found from the parser itself, given what a
user gets wrong (a missing file, a folder for a file, a file for a folder, a folder under a file,
no such parent folder, not an address): one line naming the option, exit 2, no traceback, nothing
written. A new path option without a checked type fails `test_every_path_option_is_checked`."""

from __future__ import annotations

import argparse
from pathlib import Path

import pytest

from bench.cli import SUBCOMMANDS, build_parser, main
from bench.cli.paths import PathKind

ROOT = Path(__file__).resolve().parents[2]
#: what each subcommand needs besides the option under test (its required positionals)
BASE = {
    "plan": ["timing"],
    "replay": ["x.log"],
    "review": ["x.log"],
    "scenario": ["show"],
    "campaign": [str(ROOT / "campaigns" / "water_tank_fill.toml")],
}
#: option destinations that name a path or an address: each must carry a `PathKind` type
PATHLIKE = {
    "out",
    "root",
    "json",
    "junit",
    "golden",
    "layout",
    "dbc",
    "eds",
    "bus",
    "levels",
    "campaign",
    "scheduler",
}
#: bus options are checked by their driver's registry entry (drivers/can/options.py), not argparse
BUS_CHECKED = {("run", "eds"), ("run", "bus")}


def _subparsers() -> dict[str, argparse.ArgumentParser]:
    parser = build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return dict(sub.choices)


def _path_options() -> list[tuple[str, argparse.Action]]:
    return [
        (name, a)
        for name, p in _subparsers().items()
        for a in p._actions
        if isinstance(a.type, PathKind)
    ]


def _bad_values(kind: str, tmp: Path) -> list[tuple[str, str]]:
    a_file, a_folder = tmp / "a_file.txt", tmp / "a_folder"
    a_file.write_text("x\n")
    a_folder.mkdir(exist_ok=True)
    return {
        "input file": [("missing", str(tmp / "missing.txt")), ("a folder", str(a_folder))],
        "output folder": [("a file", str(a_file)), ("under a file", str(a_file / "sub"))],
        "output file": [("a folder", str(a_folder)), ("no parent", str(tmp / "nope" / "x.json"))],
        "folder": [("a file", str(a_file))],
        "address": [("no port", "tcp://127.0.0.1"), ("no scheme", "127.0.0.1:8786")],
    }[kind]


def test_every_path_option_is_checked() -> None:
    assert set(SUBCOMMANDS) == set(_subparsers())
    unchecked = [
        (name, a.dest)
        for name, p in _subparsers().items()
        for a in p._actions
        if a.dest in PATHLIKE
        and a.nargs != 0  # a flag (`--json`: print JSON) names no path
        and not isinstance(a.type, PathKind)
        and (name, a.dest) not in BUS_CHECKED
    ]
    assert unchecked == []
    assert len(_path_options()) >= 20


@pytest.mark.parametrize(
    ("command", "action"), _path_options(), ids=[f"{c}-{a.dest}" for c, a in _path_options()]
)
def test_a_bad_path_is_one_line_and_exit_2_and_writes_nothing(
    command: str, action: argparse.Action, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    for label, value in _bad_values(action.type.kind, tmp_path):
        before = sorted(p.name for p in tmp_path.rglob("*"))
        if action.option_strings:
            argv = [command, *BASE.get(command, []), action.option_strings[0], value]
        else:  # a positional path: it is the value itself
            argv = [command, value]
        code = main(argv)
        err = capsys.readouterr().err.strip()
        name = action.option_strings[0] if action.option_strings else action.dest
        assert code == 2, (argv, err)
        assert len(err.splitlines()) == 1 and "Traceback" not in err, (label, err)
        assert err.startswith(f"bench {command}: argument {name}") and value in err, (label, err)
        assert sorted(p.name for p in tmp_path.rglob("*")) == before, (label, "wrote something")


def test_an_io_error_after_the_checks_is_one_line(monkeypatch, tmp_path: Path, capsys) -> None:
    """A path that fails later (permissions, a disk) still ends in one named line, no traceback."""
    from bench.cli import cmd_runs

    def broken(args):
        raise PermissionError(13, "Permission denied", str(tmp_path / "locked"))

    monkeypatch.setattr(cmd_runs, "run", broken)
    assert main(["runs", "--root", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert err == f"bench runs: {tmp_path / 'locked'}: Permission denied"
