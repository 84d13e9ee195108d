"""A liquid record on the plan's clock: times shifted by the bring-up's offset, the samples before
the plan's start dropped from every per-sample field, the snapshots' times shifted alone."""

from __future__ import annotations

import dataclasses

import numpy as np

from bench.plant.liquid_rig import LiquidRecord
from bench.plant.record_clock import on_plan_clock
from bench.rigs.upu.ladle_liquid import LadleLiquidRecord


def _record(cls, t: np.ndarray, surface_t: np.ndarray):
    """A record of `cls` whose every per-sample field holds its sample's time (rows of 1-3)."""
    values = {}
    for f in dataclasses.fields(cls):
        if f.name in cls.PER_SAMPLE:
            width = {"levels": 2, "true_levels": 2, "slope": 2, "accel_world": 3}.get(f.name)
            values[f.name] = t if width is None else np.repeat(t[:, None], width, axis=1)
    return cls(
        t=t,
        surface_t=surface_t,
        surface_points=np.zeros((4, 2)),
        surface_height=np.zeros((len(surface_t), 4)),
        **{k: v for k, v in values.items() if k != "t"},
        **({"bottom_offset": np.zeros(3)} if cls is LadleLiquidRecord else {}),
    )


def test_every_per_sample_field_is_cut_to_the_plans_start() -> None:
    t = np.arange(10) * 0.01
    for cls in (LiquidRecord, LadleLiquidRecord):
        rec = on_plan_clock(_record(cls, t, np.array([0.0, 0.04, 0.08])), 0.03)
        assert np.allclose(rec.t, t[3:] - 0.03)
        for name in cls.PER_SAMPLE:
            kept = getattr(rec, name)
            assert len(kept) == 7, name
            assert np.allclose(np.asarray(kept).reshape(7, -1)[:, 0], t[3:]), name
        assert np.allclose(rec.surface_t, [-0.03, 0.01, 0.05])
        assert rec.surface_height.shape == (3, 4)  # the snapshots are not samples


def test_no_offset_keeps_the_record() -> None:
    t = np.arange(5) * 0.01
    rec = _record(LiquidRecord, t, np.array([0.0]))
    out = on_plan_clock(rec, 0.0)
    assert all(np.array_equal(getattr(out, f), getattr(rec, f)) for f in ("t", *rec.PER_SAMPLE))
