"""The 4-UPU's loop closures in their file (MJCF welds beside the URDF): the shipped file is the
generator's, the closures hold on the closed-form leg solution at every probed pose, bad files
are refused by name, and the closed-loop model takes its welds from the file."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import robots.upu.model as pm
from robots.upu.geometry import WORKSPACE
from robots.upu.loops import LOOPS_PATH, LoopFileError, loops_text, read_loops
from robots.upu.urdf import URDF_PATH


def test_shipped_loops_are_the_generator_output_beside_the_urdf() -> None:
    assert LOOPS_PATH.parent == URDF_PATH.parent
    assert LOOPS_PATH.read_text() == loops_text(), "run `python -m robots.upu.loops` to regenerate"


@pytest.mark.parametrize("corner", [(0, 0, 0, 0), (1, 1, 1, 1), (0, 1, 0, 1), (1, 0, 1, 0)])
def test_each_weld_holds_on_the_closed_form_leg_solution(corner) -> None:
    pose = np.array(
        [
            WORKSPACE[f].lo if k == 0 else WORKSPACE[f].hi
            for f, k in zip(WORKSPACE.fields, corner, strict=True)
        ]
    )
    with pm.load(pose, gravity=False) as sim:
        welds = read_loops(LOOPS_PATH, set(sim.links))
        assert [w.body2 for w in welds] == ["leg2_l5", "leg3_l5", "leg4_l5"]
        for w in welds:
            o1, R1 = sim.link_frame(w.body1)
            o2, R2 = sim.link_frame(w.body2)
            assert np.allclose(o2, o1 + R1 @ w.pos, atol=1e-9)  # body2's origin at relpose in body1
            assert np.allclose(R2, R1, atol=1e-9)  # identity relative orientation


def _write(tmp_path: Path, text: str) -> Path:
    p = tmp_path / "loops.xml"
    p.write_text(text)
    return p


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (
            lambda t: t.replace('body2="leg3_l5"', 'body2="leg9_l5"'),
            "body2 = 'leg9_l5': must name a link",
        ),
        (
            lambda t: t.replace('relpose="0 0.33 0 1 0 0 0"', 'relpose="0 0.33 0"'),
            "must be 7 finite numbers",
        ),
        (
            lambda t: t.replace('relpose="0 0.33 0 1 0 0 0"', 'relpose="0 0.33 0 0 0 0 0"'),
            "must have norm 1",
        ),
        (
            lambda t: t.replace("<mujoco", "<robot").replace("</mujoco>", "</robot>"),
            "must be <mujoco>",
        ),
        (lambda t: t.replace("weld", "connect"), "no <equality><weld> element"),
        (lambda t: t[:40], "cannot read"),
    ],
)
def test_a_bad_loop_file_is_refused_naming_the_field(tmp_path: Path, edit, message: str) -> None:
    links = {"platform", "leg2_l5", "leg3_l5", "leg4_l5"}
    with pytest.raises(LoopFileError, match=message):
        read_loops(_write(tmp_path, edit(loops_text())), links)


def test_the_model_takes_its_welds_from_the_file(tmp_path: Path, monkeypatch) -> None:
    text = (
        "\n".join(line for line in loops_text().splitlines() if "leg4_closure" not in line) + "\n"
    )
    monkeypatch.setattr(pm, "LOOPS_PATH", _write(tmp_path, text))
    with pm.load(WORKSPACE.centre, gravity=False) as sim:
        assert len(sim.welds) == 2  # leg 4 left open: two welds only
    monkeypatch.setattr(pm, "LOOPS_PATH", LOOPS_PATH)
    with pm.load(WORKSPACE.centre, gravity=False) as sim:
        assert len(sim.welds) == 3
