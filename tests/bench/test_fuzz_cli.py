"""Fuzzing the command line: `bench run` with arbitrary scenario names, drivers, channels,
`--inject` and `--eds`, and the fault parser alone. Only a one-line named error (exit 2,
argparse's usage exit 2) may come out, never an exception, and a refused run leaves no run folder
behind."""

from __future__ import annotations

import contextlib
import io
import itertools
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from bench.cli import main
from drivers.can.devices.injector import DEFAULT_PARAMS, FaultSpec, FaultSpecError, parse_fault
from drivers.can.files.eds import SHIPPED_EDS
from scenarios.loader import SHIPPED

CASES = 60
_cases = itertools.count()
SHIPPED_NAMES = {p.stem for p in SHIPPED.glob("*.toml")}
text = st.text(
    st.characters(codec="utf-8", exclude_categories=("Cs",), exclude_characters="\x00"), max_size=24
)
faults = st.one_of(
    text,
    st.builds(
        lambda k, p: f"{k}:{p}",
        st.sampled_from(sorted(DEFAULT_PARAMS)),
        st.one_of(text, st.floats(allow_nan=True).map(str), st.integers().map(str)),
    ),
)


def check_fault_text(value: str) -> None:
    try:
        spec = parse_fault(value)
    except FaultSpecError as exc:
        assert str(exc).startswith("--inject ") and "\n" not in str(exc)
        return
    assert isinstance(spec, FaultSpec) and spec.kind in DEFAULT_PARAMS


def check_run_argv(root: Path, scenario: str, options: list[list[str]]) -> None:
    out = root / f"out{next(_cases)}"
    argv = ["run", scenario, *itertools.chain.from_iterable(options), "--out", str(out)]
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        try:
            code = main(argv)
        except SystemExit as exc:  # argparse: usage line and exit 2
            code = exc.code
    assert code == 2, (argv, err.getvalue())
    assert "Traceback" not in err.getvalue()
    assert not out.exists(), f"{argv}: a refused run left {out}"


scenario_names = text.filter(
    lambda s: (
        s.strip()
        and s not in SHIPPED_NAMES
        and not s.startswith("-")
        and not Path(s).exists()
        and not (SHIPPED / s).exists()
    )
)
options = st.lists(
    st.one_of(
        st.tuples(st.just("--driver"), st.sampled_from(["sim", "can", "Can", ""])).map(list),
        st.tuples(st.just("--channel"), text).map(list),
        st.tuples(st.just("--inject"), faults).map(list),
        st.tuples(st.just("--eds"), st.one_of(text, st.just(str(SHIPPED_EDS)))).map(list),
        st.just(["--realtime"]),
        st.just(["--hardware"]),
    ),
    max_size=4,
)


@settings(max_examples=CASES * 3, deadline=None)
@given(value=faults)
def test_fault_parser_gives_a_spec_or_a_named_error(value: str) -> None:
    check_fault_text(value)


@settings(
    max_examples=CASES, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(scenario=scenario_names, opts=options)
def test_bench_run_with_bad_arguments_exits_2_in_one_line_and_writes_nothing(
    tmp_path: Path, scenario: str, opts: list[list[str]]
) -> None:
    check_run_argv(tmp_path, scenario, opts)


@pytest.mark.parametrize(
    "inject", ["drop:2", "drop:0", "delay:6", "emcy:0", "heartbeat:x", "flood", "error:0"]
)
def test_a_bad_inject_is_refused_before_the_scenario_is_even_planned(
    tmp_path: Path, inject: str
) -> None:
    err = io.StringIO()
    with contextlib.redirect_stderr(err):
        code = main(
            [
                "run",
                "water_tank",
                "--driver",
                "can",
                "--inject",
                inject,
                "--out",
                str(tmp_path / "o"),
            ]
        )
    assert code == 2 and err.getvalue().startswith(f"bench run: --inject {inject!r}: ")
    assert not (tmp_path / "o").exists()


def check_path_argv(root: Path, argv: list[str]) -> None:
    """A path argument that is not what the command wants: one named line and exit 2, never a
    traceback."""
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        try:
            code = main(argv)
        except SystemExit as exc:
            code = exc.code
    lines = err.getvalue().strip().split("\n")  # a user's \x1e is no line break on a terminal
    assert code == 2 and "Traceback" not in err.getvalue(), (argv, err.getvalue())
    assert len(lines) == 1 or lines[0].startswith("usage:"), (argv, lines)


@pytest.fixture(scope="module")
def junk(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A folder of things a user might point a command at by mistake: empty and odd files, a
    folder, a link."""
    root = tmp_path_factory.mktemp("junk")
    (root / "empty.log").write_bytes(b"")
    (root / "binary.rrd").write_bytes(bytes(range(256)) * 4)
    (root / "summary.json").write_text("{not json")
    (root / "a_folder").mkdir()
    (root / "dangling").symlink_to(root / "nowhere")
    return root


paths = st.one_of(
    text,
    st.sampled_from(
        ["empty.log", "binary.rrd", "summary.json", "a_folder", "dangling", "latest", ".", ""]
    ),
)


@settings(
    max_examples=CASES, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(command=st.sampled_from(["report", "view", "replay", "review"]), name=paths)
def test_path_arguments_that_are_not_runs_or_logs_are_one_named_line(
    junk: Path, command: str, name: str
) -> None:
    target = str(junk / name) if name and not name.startswith("-") else name
    argv = [command, target] if target else [command, str(junk / "a_folder")]
    if command in ("report", "view"):
        argv += ["--root", str(junk)]
    check_path_argv(junk, argv)
