"""What a drive's file offers beyond the CiA 402 minimum, and what the bench assumes where it is
silent.

A user's drive is not the bench's reference drive (the shipped `cia402_csp_drive.eds`): it may lack
the communication cycle period, the following-error window, the position scaling or a value's
default. Neither end refuses such a file. The master skips what the drive does not have, each skip
with its consequence (`master_skip`); the simulated twin of the file takes the reference drive's
value where the file gives none or one it cannot simulate (`twin_values`), each an `Assumption` the
bench names in `bench drives`, the summary and the dry-run report.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from pathlib import Path

import canopen

from drivers.can import cia402 as c
from drivers.can.files.od_access import Assumption, assumed_modes, usable, variable, where

__all__ = [
    "Assumption",
    "SKIP_CONSEQUENCE",
    "TWIN_PARAMS",
    "file_name",
    "master_skip",
    "reference_value",
    "twin_values",
    "usable",
    "variable",
    "where",
]

# --- the master: what it writes if the drive has it, and what it means when it does not ----------
#: (index, sub) -> what the drive does without the master writing it
SKIP_CONSEQUENCE: dict[tuple[int, int], str] = {
    (0x1006, 0): "the SYNC period is not told to the drive (it runs on the SYNCs it receives)",
    (0x1016, 1): "the drive does not watch the master's heartbeat: a master that falls silent "
    "leaves it on its last target",
    (c.QUICK_STOP_OPTION, 0): "the quick stop does what the drive's own setting says",
    (c.FOLLOWING_ERROR_WINDOW, 0): "no drive-side following-error window: nothing stops the "
    "axis on a following error during the run; the run's following_error gate judges it from "
    "0x6064 afterwards",
    (c.FOLLOWING_ERROR_TIMEOUT, 0): "the following-error timeout is the drive's own",
    (c.SOFTWARE_POSITION_LIMIT, 1): "no drive-side software limits: the master's per-cycle "
    "limit checks are the only ones",
    (c.SOFTWARE_POSITION_LIMIT, 2): "no drive-side software limits: the master's per-cycle "
    "limit checks are the only ones",
    (c.MAX_PROFILE_VELOCITY, 0): "no drive-side velocity limit: the master's per-cycle checks "
    "are the only ones",
    (c.QUICK_STOP_DECELERATION, 0): "the quick stop ramp is the drive's own",
    (c.SI_UNIT_POSITION, 0): "the position unit is not set: the drive counts in its own "
    "increments, scaled to SI by 0x608F/0x6091/0x6092",
    (c.INTERPOLATION_SUBMODE, 0): "the drive interpolates as its own sub-mode says; the bench "
    "assumes linear interpolation (sub-mode 0)",
    (c.INTERPOLATION_PERIOD, 1): "the interpolation period is not told to the drive",
    (c.INTERPOLATION_PERIOD, 2): "the interpolation period is not told to the drive",
}


def master_skip(od: canopen.ObjectDictionary, index: int, sub: int) -> str | None:
    """None when the master can write index:sub; else the note of its skip (why, and what it
    means)."""
    why = usable(od, index, sub, "rw")
    if why is None:
        return None
    consequence = SKIP_CONSEQUENCE.get((index, sub), "left as the drive has it")
    return f"{where(index, sub)} {why}: {consequence}"


# --- the simulated twin: every parameter it runs on, from the file or assumed --------------------
def _at_least_one(v: int) -> str | None:
    return None if v >= 1 else "must be >= 1"


def _si_unit(v: int) -> str | None:
    return None if v in c.SI_UNIT_CODES.values() else "is neither rad nor m"


def _reaction(v: int) -> str | None:
    return None if v in c.FAULT_REACTIONS else "is a reaction the twin does not simulate"


#: what the twin reads of its own dictionary, and what a value must be for the twin to run on it
TWIN_PARAMS: tuple[tuple[int, int, str, Callable[[int], str | None] | None], ...] = (
    (c.SI_UNIT_POSITION, 0, "SI unit position", _si_unit),
    (c.ENCODER_RESOLUTION, 1, "encoder increments", _at_least_one),
    (c.ENCODER_RESOLUTION, 2, "motor revolutions", _at_least_one),
    (c.GEAR_RATIO, 1, "gear ratio motor revolutions", _at_least_one),
    (c.GEAR_RATIO, 2, "gear ratio shaft revolutions", _at_least_one),
    (c.FEED_CONSTANT, 1, "feed", _at_least_one),
    (c.FEED_CONSTANT, 2, "feed shaft revolutions", _at_least_one),
    (c.FOLLOWING_ERROR_WINDOW, 0, "following error window", None),
    (c.FOLLOWING_ERROR_TIMEOUT, 0, "following error time out", None),
    (c.SOFTWARE_POSITION_LIMIT, 1, "min position limit", None),
    (c.SOFTWARE_POSITION_LIMIT, 2, "max position limit", None),
    (c.MAX_PROFILE_VELOCITY, 0, "max profile velocity", None),
    (c.QUICK_STOP_DECELERATION, 0, "quick stop deceleration", _at_least_one),
    (c.QUICK_STOP_OPTION, 0, "quick stop option code", None),
    (c.FAULT_REACTION_OPTION, 0, "fault reaction option code", _reaction),
    (c.PROFILE_DECELERATION, 0, "profile deceleration", _at_least_one),
    (c.MAX_DECELERATION, 0, "max deceleration", _at_least_one),
    (c.INTERPOLATION_PERIOD, 1, "interpolation time period value", None),
    (c.INTERPOLATION_PERIOD, 2, "interpolation time index", None),
)


@functools.cache
def _reference() -> dict[tuple[int, int], int]:
    """The reference drive's defaults of every twin parameter (the shipped EDS, checked)."""
    from drivers.can.files.eds import load_eds

    od = load_eds(None, 1, simulated=True)
    return {(i, s): variable(od, i, s).default for i, s, _, _ in TWIN_PARAMS}


def reference_value(index: int, sub: int) -> int:
    """The reference drive's default of a twin parameter (what both ends assume without one)."""
    return _reference()[(index, sub)]


def twin_values(
    od: canopen.ObjectDictionary,
) -> tuple[dict[tuple[int, int], int], tuple[Assumption, ...]]:
    """The twin's starting value of every parameter it runs on: the file's default, else the
    reference drive's, named (absent, read-only where the master writes it, no default, or a
    default the twin cannot run on)."""
    values: dict[tuple[int, int], int] = {}
    assumed: list[Assumption] = []
    ref = _reference()
    for index, sub, name, check in TWIN_PARAMS:
        var = variable(od, index, sub)
        why = usable(od, index, sub, "r")
        if why is None:
            default = var.default
            if not isinstance(default, int) or isinstance(default, bool):
                why = "has no DefaultValue"
            elif check is not None and (bad := check(default)) is not None:
                shown = f"0x{default:08X}" if index == c.SI_UNIT_POSITION else str(default)
                why = f"DefaultValue {shown} {bad}"
            else:
                values[(index, sub)] = default
                continue
        values[(index, sub)] = ref[(index, sub)]
        assumed.append(Assumption(index, sub, name, ref[(index, sub)], why))
    modes = assumed_modes(od)
    if modes is not None:
        values[(c.SUPPORTED_DRIVE_MODES, 0)] = modes.value
        assumed.append(modes)
    return values, tuple(assumed)


def file_name(path: str | Path | None) -> str:
    return "the shipped EDS" if path is None else Path(path).name
