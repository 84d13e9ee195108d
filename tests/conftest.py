"""Suite-wide handling of the `vcan` marker (tests that need a real SocketCAN vcan0).

- Native vcan0 here (AF_CAN works and vcan0 is up, e.g. a laptop after `ip link add dev vcan0
  type vcan`, or inside the qemu guest): vcan tests run like any other.
- No native vcan0 and no `-m` given: vcan tests are deselected (as `-m "not vcan"`);
  tests/vcan/test_guest.py then runs all of them in one qemu guest (tests/vcan/guest.py).
- No native vcan0 and vcan tests selected explicitly (`-m vcan`): they skip, or fail when CI is set.

The guest boots as soon as collection is done, in a background thread, when the session will use its
result (tests/vcan/test_guest.py selected): it runs on its own while the host tests run, and
test_guest.py, collected last, waits for it. `VCAN_GUEST_BACKGROUND=0` boots it only when
test_guest.py gets there.
"""

import importlib.util
import os
import sys
from pathlib import Path

import pytest

_spec = importlib.util.spec_from_file_location(
    "vcan_guest", Path(__file__).parent / "vcan" / "guest.py"
)
vcan_guest = importlib.util.module_from_spec(_spec)
sys.modules["vcan_guest"] = vcan_guest
_spec.loader.exec_module(vcan_guest)

NATIVE_VCAN = vcan_guest.native_vcan()


def pytest_configure(config):
    if not NATIVE_VCAN and not config.option.markexpr:
        config.option.markexpr = "not vcan"


@pytest.hookimpl(tryfirst=True)
def pytest_collection_modifyitems(config, items):
    # Before `-m` deselects them: the guest collects these files (and any other file saying
    # mark.vcan).
    vcan_guest.HOST_VCAN_ITEMS.update(
        (i.nodeid, str(i.path)) for i in items if i.get_closest_marker("vcan")
    )


def pytest_runtest_setup(item):
    if not NATIVE_VCAN and item.get_closest_marker("vcan"):
        why = (
            "no native vcan0 on this host (the vcan tests run in the qemu guest: "
            "tests/vcan/README.md)"
        )
        if vcan_guest.in_ci():
            pytest.fail(why, pytrace=False)
        pytest.skip(why)


def pytest_collection_finish(session):
    if NATIVE_VCAN and any(item.get_closest_marker("vcan") for item in session.items):
        from tests.bench_process import warm_up

        # the vcan tests' second processes fork from it: its imports run beside the first tests
        warm_up()
    if (
        NATIVE_VCAN
        or session.config.option.collectonly
        or os.environ.get("VCAN_GUEST_BACKGROUND", "1") == "0"
    ):
        return
    if any("guest_run" in getattr(item, "fixturenames", ()) for item in session.items):
        vcan_guest.session_guest(live=session.config.getoption("capture") == "no")


def pytest_unconfigure(config):
    vcan_guest.stop_running()  # a session that ended before it waited for its background guest


@pytest.fixture(scope="session")
def run_of(tmp_path_factory):
    """`run_of("pouring", "can")`: the session's one run of that scenario on that driver
    (tests/shared_runs.py)."""
    from tests.shared_runs import bench_run

    runs = {}

    def get(name: str, driver: str = "sim"):
        if (name, driver) not in runs:
            runs[name, driver] = bench_run(
                name, driver, tmp_path_factory.mktemp(f"{driver}-{name}")
            )
        return runs[name, driver]

    return get
