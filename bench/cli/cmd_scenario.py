"""`bench scenario show NAME [--set K=V ...]` and `bench scenario keys`: the resolved scenario
with every default, and the schema (key, unit, range, default, meaning), both from the one schema
the loader validates with."""

from __future__ import annotations

import argparse
import dataclasses

from bench.cli import scenario_args


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "what", choices=["show", "keys"], help="show: one scenario resolved; keys: the schema"
    )
    p.add_argument(
        "name", nargs="?", default=None, help="show: a shipped scenario name or a .toml path"
    )
    scenario_args.add_arguments(p)  # show: the overrides as `bench run` applies them


def _toml(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return f'"{v}"'
    if isinstance(v, tuple):
        return "[" + ", ".join(_toml(x) for x in v) + "]"
    if isinstance(v, float):
        return f"{v:.10g}"
    return str(v)


def show(name: str, overrides: list[str]) -> str:
    import scenarios
    from scenarios.overrides import from_si
    from scenarios.schema import SECTIONS

    sc = scenarios.load(name, overrides)
    lines = [
        f"# {sc.file}"
        + (f" with --set {' --set '.join(sc.overrides)}" if sc.overrides else "")
        + f"; sha256 {sc.sha256[:12]}; every key shown, in the unit the file writes it in"
    ]
    attr = {"scenario": "meta", "bench": "bench"}
    for table, (cls, _required) in SECTIONS.items():
        section = getattr(sc, attr.get(table, table))
        if section is None:
            continue
        lines.append(f"\n[{table}]")
        for f in dataclasses.fields(cls):
            value = getattr(section, f.name)
            unit = f.metadata.get("unit", "1")
            if isinstance(value, float):
                value = from_si(value, unit)
            elif isinstance(value, tuple) and value and isinstance(value[0], float):
                value = tuple(from_si(x, unit) for x in value)
            shown = "# (not set)" if value is None else _toml(value)
            u = "" if unit == "1" else f"  # {unit}"
            lines.append(
                f"{f.name} = {shown}{u}" if value is not None else f"# {f.name} = (not set){u}"
            )
    return "\n".join(lines)


def keys() -> str:
    from scenarios.fields import range_text
    from scenarios.schema import SECTIONS

    rows = [("key", "unit", "range / choices", "default", "meaning")]
    for table, (cls, _required) in SECTIONS.items():
        for f in dataclasses.fields(cls):
            m = f.metadata
            if f.default is not dataclasses.MISSING:
                default = "(not set)" if f.default is None else _toml(f.default)
            elif f.default_factory is not dataclasses.MISSING:
                default = _toml(f.default_factory())
            else:
                default = "(required)"
            allowed = (
                ", ".join(m["choices"])
                if m.get("choices")
                else (range_text(m) if m.get("lo") is not None or m.get("hi") is not None else "")
            )
            rows.append(
                (f"{table}.{f.name}", m.get("unit", "1"), allowed, default, m.get("doc", ""))
            )
    widths = [max(len(r[k]) for r in rows) for k in range(4)]
    return "\n".join(
        "  ".join(c.ljust(w) for c, w in zip(r[:4], widths, strict=True)) + "  " + r[4]
        for r in rows
    )


def run(args: argparse.Namespace) -> int:
    from bench.cli import CliError

    if args.what == "keys":
        if args.name or scenario_args.given(args):
            raise CliError(
                "scenario keys: takes no scenario, no --set and no --speed-scale (it prints the "
                "schema)"
            )
        print(keys())
        return 0
    if not args.name:
        raise CliError(
            "scenario show: give a scenario name or a .toml path, e.g. bench scenario show "
            "water_tank"
        )
    print(show(args.name, scenario_args.overrides(args)))
    return 0
