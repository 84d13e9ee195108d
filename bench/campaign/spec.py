"""A campaign file: a base scenario, the axes to vary, the gates, expanded into one `bench run` per
combination.

    [campaign]
    name = "water_tank_fill"
    scenario = "water_tank"          # shipped name or a path (relative to the campaign file)
    seed = 1                         # of the random axes' samples
    plots = false                    # each kept run's PNG plots
    keep = "failed"                  # which runs keep their recording, CSV and plots (KEEP)

    [axes]                           # every combination of every axis is one run
    "container.fill_depth" = { start = "60mm", stop = "120mm", steps = 4 }
    "timing.method" = ["paper_piecewise", "min_time"]
    "liquid.kinematic_viscosity" = { low = "0.8e-6m^2/s", high = "1.2e-6m^2/s", samples = 3 }
    driver = ["sim", "can"]          # bench run options as axes too: driver, inject, eds
    inject = ["none", "drop:0.01"]

    [gates]                          # [accept] keys, for every run
    peak_slosh = "0.3rad"

Every value is checked as `--set` checks it (key, type, unit, range) before the first run starts: a
point that cannot run is a named error here, not a failed row later.
"""

from __future__ import annotations

import itertools
import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from drivers.registry import BACKENDS

OPTION_AXES = {"driver": "--driver", "inject": "--inject", "eds": "--eds"}
NO_FAULT = "none"
#: [campaign] keep: which runs keep their recording, CSV and plots (every run keeps summary.json)
KEEP = ("all", "failed", "worst")
HEAD_KEYS = ("name", "scenario", "seed", "plots", "keep")


class CampaignError(ValueError):
    """A campaign file that cannot run; names the file, the key and what is allowed."""


@dataclass(frozen=True)
class Point:
    """One combination: its values as written (for the table) and the `bench run` arguments that
    run it."""

    index: int
    values: dict[str, Any]  # axis -> the value as given (a number in the key's unit, a word, ...)
    si: dict[str, float | None]  # axis -> the value in SI (None for words)
    argv: tuple[str, ...]  # `bench run` arguments, without --out


@dataclass(frozen=True)
class Campaign:
    file: Path
    name: str
    scenario: str
    seed: int
    plots: bool
    keep: str  # one of KEEP
    axes: dict[str, list[Any]]
    gates: dict[str, Any]
    points: list[Point] = field(default_factory=list)


def _fail(path: Path, where: str, why: str) -> CampaignError:
    return CampaignError(f"{path}: {where}: {why}")


def _meta(path: Path, key: str) -> dict:
    """The spec of the scenario key `section.key` an axis varies; a named error if there is none."""
    from scenarios import ScenarioError
    from scenarios.overrides import field_meta

    section, _, name = key.partition(".")
    try:
        return field_meta(section, name)
    except ScenarioError as exc:
        raise _fail(path, f"axes.{key}", str(exc)) from None


def _numbers(path: Path, key: str, meta: dict, spec: dict, rng: np.random.Generator) -> list[Any]:
    """A range {start, stop, steps} or seeded samples {low, high, samples}, in the key's written
    unit."""
    from scenarios.overrides import parse_value

    def number(v: Any, what: str) -> float:
        x = parse_value(str(v), meta, key) if isinstance(v, str) else v
        if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x):
            raise _fail(
                path,
                f"axes.{key}.{what}",
                f"{v!r} is not a number (with a unit of {meta.get('unit')})",
            )
        return float(x)

    if set(spec) == {"start", "stop", "steps"}:
        steps = spec["steps"]
        if not isinstance(steps, int) or steps < 1:
            raise _fail(path, f"axes.{key}.steps", f"{steps!r}: must be an integer >= 1")
        return [
            float(v)
            for v in np.linspace(
                number(spec["start"], "start"), number(spec["stop"], "stop"), steps
            )
        ]
    if set(spec) == {"low", "high", "samples"}:
        n = spec["samples"]
        if not isinstance(n, int) or n < 1:
            raise _fail(path, f"axes.{key}.samples", f"{n!r}: must be an integer >= 1")
        lo, hi = number(spec["low"], "low"), number(spec["high"], "high")
        if not lo < hi:
            raise _fail(path, f"axes.{key}", f"low {lo} must be below high {hi}")
        return [float(v) for v in rng.uniform(lo, hi, n)]
    raise _fail(
        path,
        f"axes.{key}",
        f"{sorted(spec)}: a table axis is {{start, stop, steps}} or "
        f"{{low, high, samples}} (a list gives the values themselves)",
    )


def _written(path: Path, key: str, meta: dict, v: Any) -> Any:
    """A list value as the key is written: "60mm" -> 60.0 for a key in mm; words and numbers as
    they are."""
    from scenarios import ScenarioError
    from scenarios.overrides import parse_value

    try:
        return parse_value(v, meta, key) if isinstance(v, str) else v
    except ScenarioError as exc:
        raise _fail(path, f"axes.{key}", str(exc)) from None


def _si(key: str, value: Any) -> float | None:
    from scenarios.fields import to_si
    from scenarios.overrides import field_meta

    if key in OPTION_AXES or isinstance(value, (str, bool)) or not isinstance(value, (int, float)):
        return None
    section, _, name = key.partition(".")
    return to_si(float(value), field_meta(section, name).get("unit", "1"))


def _argv(scenario: str, values: dict[str, Any], gates: dict[str, Any]) -> tuple[str, ...]:
    out = [scenario]
    for key, v in values.items():
        if key in OPTION_AXES:
            if not (key == "inject" and v == NO_FAULT):
                out += [OPTION_AXES[key], str(v)]
        else:
            out += ["--set", f"{key}={_text(v)}"]
    out += [a for k, v in gates.items() for a in ("--set", f"accept.{k}={_text(v)}")]
    entry = BACKENDS.get(
        str(values.get("driver"))
    )  # (an unknown driver is refused with the point's options)
    if (
        entry is not None
    ):  # the driver's registry entry says what a point adds (CAN: its bus in-process)
        out += list(entry.campaign_args)
    return tuple(out)


def _text(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v)
    return str(v)


def load_campaign(path: str | Path) -> Campaign:
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text())
    except FileNotFoundError:
        raise CampaignError(f"{path}: no such campaign file") from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise CampaignError(f"{path}: not TOML ({exc})") from None
    extra = set(data) - {"campaign", "axes", "gates"}
    if extra:
        raise _fail(
            path,
            ", ".join(sorted(extra)),
            "unknown section; a campaign has [campaign], [axes], [gates]",
        )
    head = data.get("campaign", {})
    unknown = set(head) - set(HEAD_KEYS)
    if unknown:
        raise _fail(
            path, f"campaign.{sorted(unknown)[0]}", f"unknown key; allowed: {', '.join(HEAD_KEYS)}"
        )
    for key in ("name", "scenario"):
        if not isinstance(head.get(key), str) or not head[key]:
            raise _fail(path, f"campaign.{key}", "required, a non-empty string")
    seed = head.get("seed", 0)
    if not isinstance(seed, int) or isinstance(seed, bool) or seed < 0:
        raise _fail(path, "campaign.seed", f"{seed!r}: must be an integer >= 0")
    plots = head.get("plots", False)
    if not isinstance(plots, bool):
        raise _fail(path, "campaign.plots", f"{plots!r}: must be true or false")
    keep = head.get("keep", "failed")
    if keep not in KEEP:
        raise _fail(path, "campaign.keep", f"{keep!r}: must be one of {', '.join(map(repr, KEEP))}")
    scenario = head["scenario"]
    if scenario.endswith(".toml") and not Path(scenario).is_absolute():
        scenario = str((path.parent / scenario).resolve())
    rng = np.random.default_rng(seed)
    axes: dict[str, list[Any]] = {}
    for key, spec in data.get("axes", {}).items():
        if key not in OPTION_AXES and "." not in key:
            raise _fail(
                path,
                f"axes.{key}",
                f"a scenario key is section.key; the run options are {', '.join(OPTION_AXES)}",
            )
        meta = None if key in OPTION_AXES else _meta(path, key)
        if isinstance(spec, list):
            if not spec:
                raise _fail(path, f"axes.{key}", "an empty list: give at least one value")
            axes[key] = list(spec) if meta is None else [_written(path, key, meta, v) for v in spec]
        elif isinstance(spec, dict) and meta is not None:
            axes[key] = _numbers(path, key, meta, spec, rng)
        else:
            raise _fail(
                path,
                f"axes.{key}",
                "a list of values, {start, stop, steps} or {low, high, samples}",
            )
    gates = dict(data.get("gates", {}))
    names = list(axes)
    points = [
        Point(
            i,
            dict(zip(names, combo, strict=True)),
            {k: _si(k, v) for k, v in zip(names, combo, strict=True)},
            _argv(scenario, dict(zip(names, combo, strict=True)), gates),
        )
        for i, combo in enumerate(itertools.product(*axes.values()))
    ]
    return Campaign(path, head["name"], scenario, seed, plots, keep, axes, gates, points)
