"""Reading a drive file's variables as the bench needs them: whether the file has an integer at
an index and sub-index with the access asked, and the named assumption the twin makes where the
file says nothing. Shared by the EDS check (`drivers.can.files.eds`) and the drive-file rules
(`drivers.can.files.drive_file`), which import nothing of each other at this level."""

from __future__ import annotations

from dataclasses import dataclass

import canopen
from canopen.objectdictionary import ODArray, ODRecord, ODVariable, datatypes

from drivers.can import cia402 as c

INTEGER_TYPES = {
    datatypes.UNSIGNED8,
    datatypes.UNSIGNED16,
    datatypes.UNSIGNED32,
    datatypes.INTEGER8,
    datatypes.INTEGER16,
    datatypes.INTEGER32,
}


def variable(od: canopen.ObjectDictionary, index: int, sub: int) -> ODVariable | None:
    """The file's variable at index:sub, or None when the file has none there."""
    obj = od.get(index)
    if obj is None:
        return None
    if isinstance(obj, (ODRecord, ODArray)):
        try:
            var = obj[sub]
        except (KeyError, ValueError):
            return None
    else:
        var = obj if sub == 0 else None
    return var if isinstance(var, ODVariable) else None


def usable(od: canopen.ObjectDictionary, index: int, sub: int, access: str) -> str | None:
    """None when the file has an integer variable at index:sub with `access` ("r", "w", "rw");
    else why not, in a few words."""
    var = variable(od, index, sub)
    if var is None:
        return "not in the file"
    if var.data_type not in INTEGER_TYPES:
        return f"data type 0x{var.data_type:04X} is not an integer"
    if "r" in access and not var.readable:
        return f"access {var.access_type!r} is not readable"
    if "w" in access and not var.writable:
        return f"access {var.access_type!r} is not writable"
    return None


def where(index: int, sub: int) -> str:
    return f"0x{index:04X}" + (f":{sub}" if sub else "")


@dataclass(frozen=True)
class Assumption:
    index: int
    subindex: int
    name: str
    value: int  # what the twin uses
    why: str  # what the file says (or does not)
    source: str = "the reference drive's value"

    @property
    def text(self) -> str:
        hexed = (c.SI_UNIT_POSITION, c.SUPPORTED_DRIVE_MODES)
        shown = f"0x{self.value:08X}" if self.index in hexed else str(self.value)
        return (
            f"{where(self.index, self.subindex)} ({self.name}) {self.why}: the twin uses "
            f"{shown}, {self.source}"
        )


def assumed_modes(od: canopen.ObjectDictionary) -> Assumption | None:
    """0x6502 for a file that gives it no default: the mode of the file's own setpoint object,
    interpolated position where it has the data record 0x60C1:1 (that object is IP's alone),
    else cyclic synchronous position on 0x607A. None where the file's default says it."""
    var = variable(od, c.SUPPORTED_DRIVE_MODES, 0)
    if var is None or isinstance(var.default, int):
        return None
    for name, obj in (("ip", "0x60C1:1"), ("csp", "0x607A")):
        mode = c.POSITION_MODES[name]
        index, sub = mode.setpoint
        if usable(od, index, sub, "w") is None:
            return Assumption(
                c.SUPPORTED_DRIVE_MODES,
                0,
                "supported drive modes",
                mode.supported_bit,
                "has no DefaultValue",
                f"{mode.label} alone, the mode of the file's {obj}",
            )
    return None
