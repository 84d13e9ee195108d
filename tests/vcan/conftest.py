"""The host side of the vcan guest: one qemu boot per pytest session, reported in the summary."""

from __future__ import annotations

import pytest
import vcan_guest  # loaded by tests/conftest.py from tests/vcan/guest.py

_runs: list[vcan_guest.GuestResult] = []


def _unavailable(why: str):
    if vcan_guest.in_ci():
        pytest.fail(
            f"{why}\n(CI is set: a vcan guest that does not come up is a failure)", pytrace=False
        )
    pytest.skip(why)


@pytest.fixture(scope="session")
def guest_run(pytestconfig) -> vcan_guest.GuestResult:
    """Boot the guest once and run every `-m vcan` test under tests/ in it (one pytest process)."""
    if vcan_guest.native_vcan():
        pytest.skip("native vcan0: the vcan tests run directly on this host")
    try:
        # booted at the end of collection (tests/conftest.py), or now with VCAN_GUEST_BACKGROUND=0
        result = vcan_guest.session_guest(live=pytestconfig.getoption("capture") == "no").result()
    except vcan_guest.GuestUnavailable as e:
        _unavailable(f"vcan guest unavailable: {e}")
    _runs.append(result)
    if not result.came_up or result.exit_code is None:
        _unavailable(vcan_guest.describe_failure(result))
    return result


def pytest_terminal_summary(terminalreporter):
    for result in _runs:
        tr = terminalreporter
        tr.section(
            f"vcan guest (qemu TCG, kernel {result.release}, {result.seconds:.0f}s)", sep="-"
        )
        for line in result.command_output:
            tr.write_line(line)
        n = result.junit_counts()
        if n:
            tr.write_line(
                f"vcan guest: {n['passed']} passed, {n['failures']} failed, {n['errors']} errors, "
                f"{n['skipped']} skipped; exit {result.exit_code}; {result.results_dir}"
            )
        else:
            tr.write_line(
                f"vcan guest: no junit report; exit {result.exit_code}; {result.results_dir}"
            )
