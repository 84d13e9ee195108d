"""End to end: every output point clear of the cup and of the singular set, ends exact,
seed-reproducible."""

from __future__ import annotations

import numpy as np
import pytest

from planner.path.cup import clearance
from planner.path.layout import CROSSING_CASE, PAPER_CASE, TILT_STEP, PlannerParams
from planner.path.optimum import shortest_around_cup
from planner.path.plan import plan
from planner.path.singular import case_predicate
from robots.upu.singularity import UpuSingularSet

UPU = UpuSingularSet()  # the paper's case has no synthetic band: the model's singular set

QUICK = PlannerParams(max_iter=120)


@pytest.fixture(scope="module", params=[PAPER_CASE, CROSSING_CASE], ids=lambda c: c.name)
def result(request):
    return request.param, plan(request.param, QUICK, "gaipso", seed=11, mechanism=UPU)


def test_every_output_point_is_clear(result):
    case, res = result
    p = res.path
    pred = case_predicate(case, UPU)
    assert not np.any(pred(p.xz[:, 0], p.xz[:, 1], p.tilt)) and not p.unrepaired.any()
    assert np.all(clearance(p.xz, case.cup) >= case.r) and np.all(p.clearance >= 0)
    assert np.all(p.tilt <= case.gamma0) and np.all(p.tilt >= case.gamma_min)
    steps = (case.gamma0 - p.tilt) / TILT_STEP
    np.testing.assert_allclose(steps, np.round(steps), atol=1e-6)  # tilts on the 0.1 deg grid


def test_ends_are_exact_and_the_record_is_consistent(result):
    case, res = result
    p = res.path
    assert np.array_equal(p.xz[0], case.start_xz) and np.array_equal(p.xz[-1], case.goal_xz)
    assert p.tilt[0] == case.gamma0
    seg = np.hypot(*np.diff(p.xz, axis=0).T)
    assert np.all(seg <= 1.01e-3)  # samples at <= 1 mm, stretched by the push out to r
    assert p.s[-1] == pytest.approx(seg.sum()) and np.all(np.diff(p.s) >= 0)
    assert p.cost == pytest.approx(QUICK.delta * p.length / 1e-3 + (1 - QUICK.delta) * p.tilt_steps)
    assert (
        p.length >= shortest_around_cup(case).length - 1e-9
    )  # nothing beats the certified optimum


def test_crossing_case_exercises_the_angle_observer(result):
    """The observer tilts exactly where holding gamma0 would be singular: not before the first
    such point, and away from gamma0 wherever gamma0 is singular. The crossing case needs it (its
    band meets the path at gamma0), the paper's case does not (the model's set is never met, so
    no tilt at all)."""
    case, res = result
    p = res.path
    need = np.asarray(
        case_predicate(case, UPU)(p.xz[:, 0], p.xz[:, 1], np.full(len(p.tilt), case.gamma0)),
        dtype=bool,
    )
    tilted = p.tilt != case.gamma0
    first = int(np.argmax(need)) if need.any() else len(need)
    assert not tilted[:first].any()  # no tilt before it is needed
    assert np.all(tilted[need])  # tilted wherever gamma0 is singular
    assert (p.tilt_steps > 0) == bool(need.any())
    assert bool(need.any()) == (case.band is not None)  # only the crossing case needs it
    assert not p.crossing.any()


def test_same_seed_same_path_bit_for_bit():
    p = PlannerParams(max_iter=30)
    a, b = plan(CROSSING_CASE, p, "pso", seed=4), plan(CROSSING_CASE, p, "pso", seed=4)
    assert np.array_equal(a.path.xz, b.path.xz) and np.array_equal(a.path.tilt, b.path.tilt)


def test_unknown_method_is_named():
    with pytest.raises(ValueError, match="method = 'ga': must be one of gaipso, pso"):
        plan(PAPER_CASE, QUICK, "ga")


def test_plan_path_stage_writes_path_json_and_plots(tmp_path, capsys):
    import json
    import types

    from bench.planning.path_case import run_path

    assert run_path(types.SimpleNamespace(scenario="paper", out=str(tmp_path))) == 0
    doc = json.loads((tmp_path / "path.json").read_text())
    xz = np.array(doc["path"]["xz"])
    assert np.allclose(xz[0], PAPER_CASE.start_xz) and np.allclose(xz[-1], PAPER_CASE.goal_xz)
    assert min(doc["path"]["clearance"]) >= 0 and doc["optimum_certified"]
    assert all(
        (tmp_path / f).stat().st_size > 0 for f in ("path_xz.png", "tilt_z.png", "tilt_x.png")
    )
    assert "GA-IPSO [" not in capsys.readouterr().err, "no progress bar off a terminal"


def test_the_swarms_progress_bar_draws_on_a_terminal_only() -> None:
    import io

    from bench.planning.path_case import ProgressBar

    class Tty(io.StringIO):
        def isatty(self) -> bool:
            return True

    tty, log = Tty(), io.StringIO()
    for stream in (tty, log):
        bar = ProgressBar(10, stream=stream)
        for k in range(1, 11):
            bar(k, 100.0 - k)
        bar.close()
    assert "GA-IPSO [" in tty.getvalue() and "10/10" in tty.getvalue() and log.getvalue() == ""
