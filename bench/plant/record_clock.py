"""A liquid record moved onto the plan's clock: a CAN bring-up spends SYNC cycles on the plant's
clock before the first setpoint, so every record the rig keeps is shifted by that offset and the
samples before the plan's start are dropped. One rule for every rig's liquid record."""

from __future__ import annotations

import dataclasses
from typing import TypeVar

R = TypeVar("R")


def on_plan_clock(rec: R, offset: float) -> R:
    """`rec` with its sample times (`t`) and snapshot times (`surface_t`) less `offset`, and
    every per-sample field (the record's `PER_SAMPLE`) cut to the samples at t >= 0."""
    t = rec.t - offset
    keep = t >= 0.0
    per_sample = {f: getattr(rec, f)[keep] for f in rec.PER_SAMPLE if getattr(rec, f) is not None}
    return dataclasses.replace(rec, t=t[keep], surface_t=rec.surface_t - offset, **per_sample)
