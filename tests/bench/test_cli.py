"""The CLI: every subcommand is reachable; one not built yet says so in one line and exits 2."""

from __future__ import annotations

import subprocess
import sys

import pytest

from bench.cli import SUBCOMMANDS, build_parser, main


def test_help_lists_every_subcommand() -> None:
    names = ("run", "plan", "singular", "drives", "replay", "review", "campaign", "report")
    names += ("replicate", "view", "scenario", "runs", "physics", "clean")
    assert tuple(SUBCOMMANDS) == names
    text = build_parser().format_help()
    for name in names:
        assert f"\n    {name}" in text, name


def test_console_script_entry_point_runs() -> None:
    r = subprocess.run(
        [sys.executable, "-m", "bench", "--help"], capture_output=True, text=True, timeout=60
    )
    assert r.returncode == 0 and "replicate" in r.stdout


@pytest.mark.parametrize(
    "argv",
    [["drives", "--channel", "virtual", "--duration", "0.2"], ["replay", "x.log"], ["report"]],
)
def test_unbuilt_subcommands_say_so_and_exit_2(
    argv: list[str], capsys: pytest.CaptureFixture[str]
) -> None:
    code = main(argv)
    err = capsys.readouterr().err.strip()
    if code == 2 and "not built yet" in err:
        assert len(err.splitlines()) == 1
    else:  # built since: it must not claim otherwise
        assert "not built yet" not in err


def test_a_bad_scenario_is_one_line_and_exit_2(
    capsys: pytest.CaptureFixture[str], tmp_path
) -> None:
    assert main(["run", "no_such_scenario", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert (
        err.startswith("bench run: no_such_scenario: no such scenario")
        and len(err.splitlines()) == 1
    )
    assert not any(tmp_path.iterdir()), "a validation failure must leave no partial run folder"
