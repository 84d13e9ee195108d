"""Simulated level sensors: where they look, what noise, quantisation, latency and rate do to a
reading."""

from __future__ import annotations

import numpy as np
import pytest

from bench.plant.level_sensors import HSC_COUNT_M, LevelSensorPair, LevelSensorSpec
from bench.plant.liquid import G0, MultiModeSlosh

R, H, BP, DT = 0.073, 0.10, 0.12, 1e-3
ZERO = (0.0, 0.0, 0.0)
IDEAL = LevelSensorSpec(noise_std=0.0, resolution=0.0)


def _tilted(a: float = 1.0) -> MultiModeSlosh:
    plant = MultiModeSlosh(R, H)
    plant.step(1e5, (a, 0.0, G0), ZERO, ZERO)  # settled plane, slope -a/g
    return plant


def test_ideal_sensors_read_still_depth_plus_elevation_at_minus_and_plus_bp_over_2() -> None:
    plant = _tilted(1.0)
    s = LevelSensorPair(plant, H, BP, IDEAL).sample(0.0)
    assert s.levels == pytest.approx([H + 0.06 / G0, H - 0.06 / G0], rel=1e-12)


def test_readings_are_whole_counts_within_half_a_count_of_the_truth() -> None:
    pair = LevelSensorPair(_tilted(0.7), H, BP, LevelSensorSpec(noise_std=0.0))
    s = pair.sample(0.0)
    counts = s.levels / HSC_COUNT_M
    assert counts == pytest.approx(np.round(counts), abs=1e-6)
    assert np.all(np.abs(s.levels - s.true_levels) <= HSC_COUNT_M / 2 + 1e-15)


def test_noise_is_gaussian_with_the_stated_deviation_and_reproducible_from_the_seed() -> None:
    plant = _tilted(0.3)
    spec = LevelSensorSpec(noise_std=2e-4, resolution=0.0)
    a, b = LevelSensorPair(plant, H, BP, spec, rng=5), LevelSensorPair(plant, H, BP, spec, rng=5)
    err = np.array([a.sample(0.0).levels - a.true_levels() for _ in range(4000)])
    assert np.std(err) == pytest.approx(2e-4, rel=0.05)
    assert abs(np.mean(err)) < 4 * 2e-4 / np.sqrt(err.size)
    b_first = b.sample(0.0).levels
    a.reset()
    assert np.array_equal(a.sample(0.0).levels, b_first)


def test_latency_delivers_the_reading_taken_latency_samples_earlier() -> None:
    plant = MultiModeSlosh(R, H)
    plant.set_modal_state([[3e-3, 0, 0], [0, 0, 0]], np.zeros((2, 3)))
    late = LevelSensorPair(
        plant, H, BP, LevelSensorSpec(noise_std=0.0, resolution=0.0, latency_samples=3)
    )
    prompt = LevelSensorPair(plant, H, BP, IDEAL)
    got, ref = [], []
    for i in range(400):
        plant.step(DT, (0, 0, G0), ZERO, ZERO)
        if (s := late.poll((i + 1) * DT)) is not None:
            got.append(s)
            ref.append(prompt.poll((i + 1) * DT))
    assert len(got) == 41  # instants 0 (polled at the first step), 0.01, ..., 0.40 s
    for k in range(3, len(got)):
        assert got[k].t_measured == pytest.approx(ref[k - 3].t)
        assert np.array_equal(got[k].levels, ref[k - 3].levels)
    assert np.max(np.abs(got[-1].levels - ref[-1].levels)) > 1e-4  # the sloshing moved on meanwhile


def test_polling_at_the_physics_rate_samples_at_the_sensor_rate() -> None:
    pair = LevelSensorPair(MultiModeSlosh(R, H), H, BP)
    times = [s.t for i in range(1000) if (s := pair.poll(i * DT)) is not None]
    assert len(times) == 100
    assert np.diff(times) == pytest.approx(0.01)


def test_bottom_pressure_sensors_see_free_mode_one_at_sech_kh() -> None:
    plant = MultiModeSlosh(R, H)
    plant.set_modal_state([[3e-3, 0, 0], [0, 0, 0]], np.zeros((2, 3)))
    spec = LevelSensorSpec(noise_std=0.0, resolution=0.0, transduction="bottom_pressure")
    surface = LevelSensorPair(plant, H, BP, IDEAL).sample(0.0).levels - H
    bottom = LevelSensorPair(plant, H, BP, spec).sample(0.0).levels - H
    assert bottom == pytest.approx(surface * plant.modes.sech[0], rel=1e-12)
    tilted = _tilted(1.0)  # quasi-static tilt: the pressure sensors read it fully
    assert LevelSensorPair(tilted, H, BP, spec).sample(0.0).levels == pytest.approx(
        LevelSensorPair(tilted, H, BP, IDEAL).sample(0.0).levels, rel=1e-12
    )


def test_default_spec_numbers_come_from_the_hsc_60_mbar_sensor() -> None:
    spec = LevelSensorSpec()
    assert spec.resolution == pytest.approx(
        4.68e-5, rel=1e-2
    )  # 6000 Pa / 13107 counts, in m of water
    assert spec.full_scale == pytest.approx(0.613, abs=1e-3)
    assert spec.sample_rate == 100.0 and spec.latency_samples == 0


@pytest.mark.parametrize(
    ("kw", "match"),
    [
        ({"sample_rate": 0.0}, "sample_rate"),
        ({"noise_std": -1.0}, "noise_std"),
        ({"resolution": 1.0}, "resolution"),
        ({"latency_samples": 1.5}, "latency"),
        ({"transduction": "laser"}, "transduction"),
    ],
)
def test_bad_spec_is_refused_with_its_name_and_range(kw: dict, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        LevelSensorSpec(**kw)
