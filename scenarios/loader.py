"""Find, read and validate a scenario file into a `Scenario`; any problem is one `ScenarioError`."""

from __future__ import annotations

import hashlib
import tomllib
from collections.abc import Sequence
from pathlib import Path

from scenarios.errors import ScenarioError
from scenarios.fields import Where, build_section
from scenarios.robots import ROBOTS
from scenarios.schema import SECTIONS, Scenario

SHIPPED = Path(__file__).resolve().parent


def shipped_names() -> list[str]:
    """Names of the scenario files that ship with the package."""
    return sorted(p.stem for p in SHIPPED.glob("*.toml"))


def resolve(name_or_path: str | Path) -> Path:
    """A shipped scenario by name (`water_tank`) or any .toml file by path."""
    p = Path(name_or_path)
    if p.is_dir():
        raise ScenarioError(
            f"{p}: is a folder; give a scenario name ({', '.join(shipped_names())}) or a .toml file"
        )
    if p.suffix == ".toml":
        if not p.is_file():
            raise ScenarioError(f"{p}: no such scenario file")
        return p
    candidate = SHIPPED / f"{name_or_path}.toml"
    if candidate.is_file():
        return candidate
    raise ScenarioError(
        f"{name_or_path}: no such scenario; shipped ones are {', '.join(shipped_names())}"
    )


def loads(text: str, file: str = "<string>", overrides: Sequence[str] = ()) -> Scenario:
    """Validate TOML text with `overrides` (`section.key=VALUE`) applied. Errors name the file,
    the key, the value and the allowed range."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError(f"{file}: not valid TOML: {exc}") from None
    given: dict[str, dict[str, str]] = {}
    if overrides:
        from scenarios.overrides import apply_overrides, overridden_keys

        data = apply_overrides(data, overrides)
        given = overridden_keys(overrides)
    unknown = sorted(set(data) - set(SECTIONS))
    if unknown:
        raise ScenarioError(
            f"{file}: [{unknown[0]}]: unknown section; allowed sections are {', '.join(SECTIONS)}"
        )
    built = {}
    for table in SECTIONS:
        if table in data:
            built[table] = build_section(
                SECTIONS[table][0], data[table], Where(file, table, given.get(table))
            )
        elif SECTIONS.required(table) or table in ("bench", "liquid", "sensors", "accept"):
            built[table] = build_section(SECTIONS[table][0], {}, Where(file, table))
    meta = built.pop("scenario")
    digest = hashlib.sha256("\n".join([text, *overrides]).encode()).hexdigest()
    sc = Scenario(meta=meta, file=file, sha256=digest, overrides=tuple(overrides), **built)
    _check_whole(sc)
    return sc


def _check_whole(sc: Scenario) -> None:
    """Checks that span sections: what a robot needs must be there, lists must agree."""
    f = sc.file
    for table in ROBOTS[sc.meta.robot]:
        if getattr(sc, table) is None:
            raise ScenarioError(
                f"{f}: [{table}]: missing section (scenario.robot = {sc.meta.robot!r} needs it)"
            )
    if sc.path is not None and sc.timing is not None:
        if sc.path.source == "path_plan" and sc.path_plan is None:
            raise ScenarioError(
                f"{f}: [path_plan]: missing section (path.source = 'path_plan' plans the path)"
            )
        method = sc.timing.method
        if sc.path.curved and method != "min_time_path":
            what = (
                "source = 'path_plan'"
                if sc.path.source == "path_plan"
                else f"corner_arcs = {sc.path.corner_arcs * 1e3:g} mm"
            )
            raise ScenarioError(
                f"{f}: timing.method = {method!r}: times straight segments rest to rest, but "
                f"path.{what} makes the path curved: must be 'min_time_path'"
            )
        if not sc.path.curved and method == "min_time_path":
            raise ScenarioError(
                f"{f}: timing.method = 'min_time_path': needs a curved path (path.corner_arcs > 0 "
                "mm or path.source = 'path_plan'); the sharp polyline stops at its corners: use "
                "'min_time'"
            )
        n = len(sc.path.segment_lengths)
        if len(sc.timing.segment_peak_acceleration) != n:
            raise ScenarioError(
                f"{f}: timing.segment_peak_acceleration = "
                f"{list(sc.timing.segment_peak_acceleration)} m/s^2: "
                f"must have one entry per path segment ({n})"
            )


def load(name_or_path: str | Path, overrides: Sequence[str] = ()) -> Scenario:
    path = resolve(name_or_path)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ScenarioError(f"{path.name}: cannot read: {exc}") from None
    return loads(text, file=path.name, overrides=overrides)
