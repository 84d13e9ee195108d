"""Bus manners: a node that aborts or is silent is asked at a paced rate (at most 10 requests a
second, backing off to one), and an abort is reported with its CiA 301 code and meaning, apart from
silence. Measured on canopen's own SDO server over a virtual bus, and on a fake clock for the
rate's shape."""

from __future__ import annotations

import canopen
import pytest
from canopen.sdo import SdoAbortedError, SdoCommunicationError

import scenarios
from bench.rigs.base import rig_for
from drivers.can.bus.channel import open_bus
from drivers.can.files.eds import load_eds
from drivers.can.master.bringup import wait_for_node
from drivers.can.master.sdo_retry import NodeAborts, NodeSilent, read_paced
from drivers.can.master.survey import require_accepted, survey_nodes
from tests.drivers.can.conftest import Capture, fresh_channel

pytestmark = pytest.mark.filterwarnings("ignore::UserWarning")


class _FakeNode:
    """A node whose every read raises `error` (an abort or silence), on a fake clock."""

    def __init__(self, error: Exception, clock: list[float]) -> None:
        self.error, self.clock, self.times = error, clock, []
        self.sdo = {0x1000: self}

    @property
    def raw(self):
        self.times.append(self.clock[0])
        raise self.error


def _paced(error: Exception, timeout: float) -> tuple[_FakeNode, Exception]:
    clock = [0.0]
    node = _FakeNode(error, clock)

    def sleep(s: float) -> None:
        clock[0] += s

    with pytest.raises((NodeAborts, NodeSilent)) as exc:
        read_paced(node, 0x1000, None, timeout, "node 1", clock=lambda: clock[0], sleep=sleep)
    return node, exc.value


@pytest.mark.parametrize("error", [SdoAbortedError(0x060A0023), SdoCommunicationError("x")])
def test_at_most_ten_requests_in_any_second_backing_off_to_one(error) -> None:
    node, _ = _paced(error, 10.0)
    t = node.times
    assert max(sum(1 for u in t if s <= u < s + 1.0) for s in t) <= 10
    assert len(t) <= 15  # 0.1, 0.2, 0.4, 0.8 s, then 1 s apart: 14 requests in 10 s
    assert t[-1] == pytest.approx(10.0)  # the last request at the deadline, not before


def test_an_abort_is_named_with_its_code_and_meaning_apart_from_silence() -> None:
    _, aborted = _paced(SdoAbortedError(0x060A0023), 2.0)
    assert isinstance(aborted, NodeAborts) and aborted.abort.code == 0x060A0023
    assert "0x1000 answered with abort 0x060A0023 (Resource not available)" in str(aborted)
    _, silent = _paced(SdoCommunicationError("No SDO response received"), 2.0)
    assert isinstance(silent, NodeSilent) and "no SDO answer within 2 s" in str(silent)


def _local_node_without(channel: str, index: int, sub: int | None):
    """canopen's own SDO server for the shipped EDS on `channel`, one object left without a
    value (a DCF whose entry has no DefaultValue)."""
    od = load_eds(None, 1)
    (od[index] if sub is None else od[index][sub]).default = None
    net = canopen.Network(open_bus(channel))
    net.connect()
    local = canopen.LocalNode(1, od)
    net.add_node(local)
    return net


def test_a_node_refusing_its_device_type_is_asked_at_the_paced_rate() -> None:
    channel = fresh_channel()
    drive = _local_node_without(channel, 0x1000, None)
    master = canopen.Network(open_bus(channel))
    master.connect()
    cap = Capture(channel)
    try:
        node = canopen.RemoteNode(1, load_eds(None, 1))
        node.sdo.RESPONSE_TIMEOUT = 0.2
        master.add_node(node)
        with pytest.raises(NodeAborts) as exc:
            wait_for_node(node, 1.5, "node 1")
        requests = [f for f in cap.drain() if f.arbitration_id == 0x601]
    finally:
        cap.close()
        master.disconnect()
        drive.disconnect()
    assert "abort 0x" in str(exc.value)
    # paced: 0, 0.1, 0.3, 0.7, 1.5 s (each answered at once): 5 requests, not thousands
    assert 3 <= len(requests) <= 8, len(requests)


def test_the_survey_names_an_abort_apart_from_a_missing_object() -> None:
    channel = fresh_channel()
    drive = _local_node_without(channel, 0x6065, None)  # the following-error window
    master = canopen.Network(open_bus(channel))
    master.connect()
    try:
        node = canopen.RemoteNode(1, load_eds(None, 1))
        node.sdo.RESPONSE_TIMEOUT = 0.5
        master.add_node(node)
        axes = rig_for(scenarios.load("linear_stage")).robot.axes
        survey = survey_nodes([node], axes)
    finally:
        master.disconnect()
        drive.disconnect()
    aborts = [m for m in survey.mismatches if m.kind == "abort"]
    assert len(aborts) == 1 and aborts[0].text.startswith("0x6065:0 (following_window): abort 0x")
    assert "(" in aborts[0].text.split("abort 0x")[1]  # the code's meaning beside it
    with pytest.raises(Exception, match=r"abort on node 1 \(node 1"):
        require_accepted(survey, [k for k in ("software_limits", "max_velocity")])


def test_a_survey_with_a_file_that_is_not_an_eds_is_one_line_exit_2(tmp_path, capsys) -> None:
    """It raised a traceback with exit 1 (the code that means 'a drive mismatches')."""
    from bench.cli import main

    bad = tmp_path / "drive.eds"
    bad.write_text("[DeviceInfo]\nVendorName=nobody\n")
    argv = ["drives", "--survey", "--channel", fresh_channel(), "--scenario", "linear_stage"]
    assert main([*argv, "--eds", str(bad)]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1 and "drive.eds" in err
