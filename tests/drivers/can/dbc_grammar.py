"""A strict reader of the DBC subset the exporter writes (VERSION, NS_, BS_, BU_, BO_/SG_, CM_,
VAL_).

Any line outside that grammar is an error, and so are duplicate IDs or names, signals beyond the
frame or overlapping, and senders or receivers not declared in BU_. Stands in for cantools where it
is not installed.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

IDENT = r"[A-Za-z_][A-Za-z0-9_]*"
NUM = r"[-+]?(?:\d+\.?\d*(?:[eE][-+]?\d+)?|\.\d+(?:[eE][-+]?\d+)?)"
RE_BO = re.compile(rf"^BO_ (\d+) ({IDENT}): (\d+) ({IDENT})$")
RE_SG = re.compile(
    rf"^ SG_ ({IDENT}) : (\d+)\|(\d+)@([01])([+-]) \(({NUM}),({NUM})\) \[({NUM})\|({NUM})\] "
    rf'"([^"]*)" ({IDENT}(?:,{IDENT})*)$'
)
RE_CM = re.compile(r'^CM_ BO_ (\d+) "([^"]*)";$')
RE_VAL = re.compile(rf'^VAL_ (\d+) ({IDENT})((?: -?\d+ "[^"]*")+) ;$')


class DbcError(ValueError):
    pass


@dataclass
class Signal:
    name: str
    start: int
    length: int
    little_endian: bool
    signed: bool
    factor: float
    offset: float
    minimum: float
    maximum: float
    unit: str
    receivers: list[str]

    def decode(self, data: bytes) -> float:
        raw = (int.from_bytes(data, "little") >> self.start) & ((1 << self.length) - 1)
        if self.signed and raw >> (self.length - 1):
            raw -= 1 << self.length
        return raw * self.factor + self.offset


@dataclass
class Message:
    frame_id: int
    name: str
    length: int
    sender: str
    signals: dict[str, Signal] = field(default_factory=dict)


def parse_dbc(text: str) -> tuple[list[str], dict[int, Message]]:
    lines = text.splitlines()
    if not lines or not re.fullmatch(r'VERSION "[^"]*"', lines[0]):
        raise DbcError('line 1: must be VERSION "..."')
    nodes: list[str] = []
    messages: dict[int, Message] = {}
    current: Message | None = None
    in_ns = False
    for no, line in enumerate(lines[1:], start=2):
        if in_ns and line.startswith("\t") and re.fullmatch(r"\t[A-Z_]+", line):
            continue
        in_ns = False
        if line == "":
            current = None
        elif line == "NS_ :":
            in_ns = True
        elif line == "BS_:":
            pass
        elif line.startswith("BU_:"):
            nodes = line[4:].split()
            if not all(re.fullmatch(IDENT, n) for n in nodes) or len(set(nodes)) != len(nodes):
                raise DbcError(f"line {no}: BU_ needs distinct identifiers")
        elif m := RE_BO.match(line):
            fid, name, dlc, sender = int(m[1]), m[2], int(m[3]), m[4]
            if fid in messages or any(x.name == name for x in messages.values()):
                raise DbcError(f"line {no}: duplicate message {fid} {name}")
            if sender not in nodes or not 0 <= dlc <= 8:
                raise DbcError(f"line {no}: sender {sender} not in BU_ or DLC {dlc} outside 0..8")
            current = messages[fid] = Message(fid, name, dlc, sender)
        elif m := RE_SG.match(line):
            if current is None:
                raise DbcError(f"line {no}: SG_ outside a BO_")
            sig = Signal(
                m[1],
                int(m[2]),
                int(m[3]),
                m[4] == "1",
                m[5] == "-",
                float(m[6]),
                float(m[7]),
                float(m[8]),
                float(m[9]),
                m[10],
                m[11].split(","),
            )
            if sig.name in current.signals:
                raise DbcError(f"line {no}: duplicate signal {sig.name}")
            if (
                not sig.little_endian
                or sig.start + sig.length > 8 * current.length
                or sig.length < 1
            ):
                raise DbcError(
                    f"line {no}: {sig.name} does not fit {current.length} bytes little-endian"
                )
            if any(
                s.start < sig.start + sig.length and sig.start < s.start + s.length
                for s in current.signals.values()
            ):
                raise DbcError(f"line {no}: {sig.name} overlaps another signal")
            if not set(sig.receivers) <= set(nodes) or sig.minimum > sig.maximum:
                raise DbcError(f"line {no}: {sig.name}: receivers not in BU_ or min > max")
            current.signals[sig.name] = sig
        elif m := RE_CM.match(line):
            if int(m[1]) not in messages:
                raise DbcError(f"line {no}: comment on unknown message {m[1]}")
        elif m := RE_VAL.match(line):
            if int(m[1]) not in messages or m[2] not in messages[int(m[1])].signals:
                raise DbcError(f"line {no}: VAL_ for unknown {m[1]} {m[2]}")
        else:
            raise DbcError(f"line {no}: not DBC: {line!r}")
    return nodes, messages
