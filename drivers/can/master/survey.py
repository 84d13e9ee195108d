"""A drive survey before enable: read what each node says it is and how it is set, write nothing,
and compare it with the robot's axes and the dictionary the bench expects (the shipped EDS, or
`--eds`).

Read by SDO in PRE-OPERATIONAL, before the bench's bring-up writes anything: identity 0x1018, device
type 0x1000, supported modes 0x6502, the position scaling (0x608F encoder, 0x6091 gear, 0x6092
feed), software limits 0x607D, max profile velocity 0x607F, following-error window 0x6065,
quick-stop option 0x605A. A mismatch has a kind (`KINDS`) so a user can accept it by name
(`--accept-survey KIND`), and says what was read and expected.

Why the stored limits count although the bench writes its own at bring-up: they are the drive's
protection when the bench is not the one commanding it (a power cycle, another tool, a bench that
died mid-run); a drive that would follow a target beyond the robot's range on its own is named
before the first enable on hardware.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field

import canopen
from canopen.sdo import SdoAbortedError, SdoCommunicationError

from drivers.base import AxisLimits, DriverError
from drivers.can import cia402 as c
from drivers.can.files.drive_file import twin_values, usable
from drivers.can.master.sdo_retry import abort_text

#: abort codes that say the object is not in the drive's dictionary (CiA 301)
NOT_IN_DICTIONARY = (0x06020000, 0x06090011)

#: mismatch kinds, each with what it means
KINDS: dict[str, str] = {
    "no_answer": "the node does not answer SDO (silence)",
    "abort": "the node answers a read with an SDO abort other than 'does not exist' (its CiA 301 "
    "code and meaning given)",
    "not_402": "device type 0x1000: the low word is not 402 (not a CiA 402 drive)",
    "position_mode": "0x6502 offers neither cyclic synchronous position (bit 7) nor interpolated "
    "position (bit 6), or not the mode --position-mode names",
    "missing_object": "an object the bench reads or writes is not in the drive's dictionary",
    "encoder_scale": "counts per unit from 0x608F/0x6091/0x6092 differ from the expected "
    "dictionary's",
    "unrepresentable": "the robot's limits do not fit the drive's 32-bit counts at its scale",
    "software_limits": "0x607D lets the drive go beyond the robot's position range",
    "max_velocity": "0x607F lets the drive run faster than the robot's axis",
    "following_window": "0x6065 is wider than the robot's following-error window (or 0xFFFFFFFF: "
    "off)",
    "quick_stop": "0x605A is not a ramp to rest (1, 2, 5 or 6): a quick stop would coast",
}
RAMP_QUICK_STOPS = (1, 2, 5, 6)


class SurveyError(DriverError):
    """Unaccepted survey mismatches: the bench does not enable these drives."""


@dataclass(frozen=True)
class Mismatch:
    node: int
    axis: str
    kind: str
    text: str


@dataclass
class NodeSurvey:
    node: int
    axis: str
    read: dict = field(default_factory=dict)  # what the node answered, by object name
    mismatches: list[Mismatch] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)  # what the file lacks, so was not read

    def add(self, kind: str, text: str) -> None:
        self.mismatches.append(Mismatch(self.node, self.axis, kind, text))


@dataclass(frozen=True)
class Survey:
    nodes: tuple[NodeSurvey, ...]

    @property
    def mismatches(self) -> list[Mismatch]:
        return [m for n in self.nodes for m in n.mismatches]

    def unaccepted(self, accepted: Sequence[str]) -> list[Mismatch]:
        return [m for m in self.mismatches if m.kind not in accepted and "all" not in accepted]

    def as_dict(self) -> dict:
        return {
            "nodes": [
                {
                    "node": n.node,
                    "axis": n.axis,
                    "read": n.read,
                    "mismatches": [asdict(m) for m in n.mismatches],
                    "notes": n.notes,
                }
                for n in self.nodes
            ],
            "kinds": KINDS,
        }

    def table(self) -> str:
        lines = [
            "| node | axis | identity (vendor/product/rev) | mode | counts per unit | "
            "limits (drive) | mismatches |",
            "|---|---|---|---|---|---|---|",
        ]
        for n in self.nodes:
            r = n.read
            ident = "/".join(
                f"0x{r[k]:X}" if isinstance(r.get(k), int) else "-"
                for k in ("vendor", "product", "revision")
            )
            cpu = (
                f"{r['counts_per_unit']:.6g}"
                if isinstance(r.get("counts_per_unit"), float)
                else "-"
            )
            lim = (
                f"[{r['limit_min_units']:.4g}, {r['limit_max_units']:.4g}]"
                if "limit_min_units" in r
                else "-"
            )
            kinds = ", ".join(m.kind for m in n.mismatches) or "none"
            mode = r.get("position_mode") or "-"
            lines.append(f"| {n.node} | {n.axis} | {ident} | {mode} | {cpu} | {lim} | {kinds} |")
        return "\n".join(lines)


def _read(node: canopen.RemoteNode, index: int, sub: int | None):
    var = node.sdo[index] if sub is None else node.sdo[index][sub]
    return var.raw


def expected_counts_per_unit(od_node: canopen.RemoteNode, unit: str) -> float:
    """Counts per unit from the expected dictionary's defaults (what the bench was told the
    drives are); the reference drive's value for each the file does not give, as the master and
    the twin take it."""
    values, _ = twin_values(od_node.object_dictionary)
    return c.counts_per_unit(unit, *(values[(i, s)] for i, s in c.POSITION_SCALING))


def survey_node(
    node: canopen.RemoteNode, axis: AxisLimits, expected_cpu: float, mode: str = "auto"
) -> NodeSurvey:
    """One drive, read only. `node` carries the expected dictionary (for the objects' types); an
    object that dictionary lacks is not read (the master skips it too), noted."""
    out = NodeSurvey(node.id, axis.name)
    r = out.read
    try:
        r["device_type"] = _read(node, 0x1000, None)
    except SdoCommunicationError as exc:
        out.add("no_answer", f"0x1000 device type: {exc}")
        return out
    except SdoAbortedError as exc:
        out.add("abort", f"0x1000 device type: {abort_text(exc)}")
        return out

    skipped: set[tuple[int, int]] = set()

    def get(name: str, index: int, sub: int | None, required: bool | None = True):
        """`required` None: optional (read where the file has it; a drive that aborts or is
        silent on it is still a mismatch)."""
        what = f"0x{index:04X}:{sub or 0} ({name})"
        lacks = usable(node.object_dictionary, index, sub or 0, "r") if required is None else None
        if lacks is not None:  # optional, and the file lacks it: the master does without it
            out.notes.append(f"{what}: {lacks}")
            skipped.add((index, sub or 0))
            r[name] = None
            return None
        try:
            r[name] = _read(node, index, sub)
        except KeyError:  # not in the expected dictionary: no request can be formed
            if required is not False:
                out.add("missing_object", f"{what}: not in the expected dictionary")
            r[name] = None
        except SdoAbortedError as exc:
            if required is not False:
                kind = "missing_object" if exc.code in NOT_IN_DICTIONARY else "abort"
                out.add(kind, f"{what}: {abort_text(exc)}")
            r[name] = None
        except SdoCommunicationError as exc:
            if required is not False:
                out.add("no_answer", f"{what}: {exc}")
            r[name] = None
        return r[name]

    for name, sub in (("vendor", 1), ("product", 2), ("revision", 3), ("serial", 4)):
        get(name, 0x1018, sub, required=False)
    if r["device_type"] & 0xFFFF != 402:
        out.add("not_402", f"0x1000 = 0x{r['device_type']:08X}")
    modes = get("supported_modes", c.SUPPORTED_DRIVE_MODES, None)
    if modes is not None:
        try:
            r["position_mode"] = c.choose_mode(modes, mode).name
        except ValueError as exc:
            out.add("position_mode", str(exc))
    scale = [get(f"0x{i:04X}:{s}", i, s, None) for i, s in c.POSITION_SCALING]
    reference, _ = twin_values(node.object_dictionary)
    scale = [  # what the file lacks: the reference drive's, as the master scales it
        reference[key] if key in skipped else v
        for key, v in zip(c.POSITION_SCALING, scale, strict=True)
    ]
    cpu = None
    if None not in scale:
        try:
            cpu = c.counts_per_unit(axis.unit, *scale)
        except ValueError as exc:
            out.add("encoder_scale", str(exc))
    if cpu is not None:
        r["counts_per_unit"] = cpu
        r["expected_counts_per_unit"] = expected_cpu
        if not math.isclose(cpu, expected_cpu, rel_tol=1e-9):
            out.add(
                "encoder_scale", f"{cpu:.9g} counts/{axis.unit} read, {expected_cpu:.9g} expected"
            )
        if not all(-(2**31) <= round(v * cpu) < 2**31 for v in (axis.lower, axis.upper)):
            out.add(
                "unrepresentable",
                f"[{axis.lower:.4g}, {axis.upper:.4g}] {axis.unit} x {cpu:.6g} counts/"
                f"{axis.unit} exceeds 32 bits",
            )
    lo = get("limit_min", c.SOFTWARE_POSITION_LIMIT, 1, None)
    hi = get("limit_max", c.SOFTWARE_POSITION_LIMIT, 2, None)
    vmax = get("max_profile_velocity", c.MAX_PROFILE_VELOCITY, None, None)
    window = get("following_window", c.FOLLOWING_ERROR_WINDOW, None, None)
    qs = get("quick_stop_option", c.QUICK_STOP_OPTION, None, None)
    if cpu is not None:
        one = 1.0 / cpu
        if lo is not None and hi is not None:
            r["limit_min_units"], r["limit_max_units"] = lo / cpu, hi / cpu
            if lo / cpu < axis.lower - one or hi / cpu > axis.upper + one:
                out.add(
                    "software_limits",
                    f"0x607D [{lo / cpu:.6g}, {hi / cpu:.6g}] {axis.unit} is wider than the "
                    f"robot's [{axis.lower:.6g}, {axis.upper:.6g}] {axis.unit}",
                )
        if vmax is not None and vmax / cpu > axis.max_velocity * (1 + 1e-6) + one:
            out.add(
                "max_velocity",
                f"0x607F {vmax / cpu:.6g} {axis.unit}/s > the robot's "
                f"{axis.max_velocity:.6g} {axis.unit}/s",
            )
        if window is not None and (
            window == 0xFFFFFFFF or window / cpu > axis.following_error_window + one
        ):
            shown = (
                "0xFFFFFFFF (monitoring off)"
                if window == 0xFFFFFFFF
                else f"{window / cpu:.6g} {axis.unit}"
            )
            out.add(
                "following_window",
                f"0x6065 {shown} > the robot's {axis.following_error_window:.6g} {axis.unit}",
            )
    if qs is not None and qs not in RAMP_QUICK_STOPS:
        out.add("quick_stop", f"0x605A = {qs}")
    return out


def survey_nodes(
    nodes: Sequence[canopen.RemoteNode],
    axes: Sequence[AxisLimits],
    mode: str = "auto",
    scales: Sequence[float | None] | None = None,
) -> Survey:
    """Every drive in turn (the nodes already on a connected network, in PRE-OPERATIONAL or
    before). `scales`: the counts per unit the master will use (a bus.yml's scale_pos_to_dev),
    which the drive's own scaling must then give; else the expected file's."""
    scales = [None] * len(nodes) if scales is None else list(scales)
    return Survey(
        tuple(
            survey_node(n, a, k or expected_counts_per_unit(n, a.unit), mode)
            for n, a, k in zip(nodes, axes, scales, strict=True)
        )
    )


def require_accepted(survey: Survey, accepted: Sequence[str]) -> None:
    """SurveyError naming every unaccepted mismatch (node, axis, kind, what was read)."""
    bad = survey.unaccepted(accepted)
    if bad:
        by_kind: dict[str, list[Mismatch]] = {}
        for m in bad:
            by_kind.setdefault(m.kind, []).append(m)
        listed = "; ".join(
            f"{kind} on node{'s' * (len(ids) > 1)} {','.join(map(str, ids))} (node "
            f"{ms[0].node}, {ms[0].axis}: {ms[0].text})"
            for kind, ms in by_kind.items()
            for ids in [sorted({m.node for m in ms})]
        )
        kinds = ",".join(sorted(by_kind))
        raise SurveyError(
            f"drive survey: {len(bad)} mismatch(es), not enabling: {listed} (resolve them on the "
            f"drives, or accept with --accept-survey {kinds})"
        )


def check_kinds(accepted: Sequence[str]) -> list[str]:
    bad = [k for k in accepted if k not in KINDS and k != "all"]
    if bad:
        raise ValueError(
            f"--accept-survey {','.join(bad)}: unknown kind; kinds are all, {', '.join(KINDS)}"
        )
    return list(accepted)


def survey_channel(
    channel: str,
    node_ids: Sequence[int],
    axes: Sequence[AxisLimits],
    *,
    eds=None,
    sdo_timeout: float = 1.0,
    mode: str = "auto",
    scales: Sequence[float | None] | None = None,
) -> Survey:
    """Survey the drives answering on `channel` (nothing is sent but SDO uploads: no NMT, no
    writes). `eds`: one expected file, or one per node."""
    from drivers.can.bus.channel import open_bus
    from drivers.can.files.eds import load_eds, per_node

    if len(node_ids) != len(axes):
        raise ValueError(f"{len(node_ids)} node IDs for {len(axes)} axes: give one node per axis")
    net = canopen.Network(open_bus(channel))
    net.connect()
    try:
        nodes = []
        for nid, f in zip(node_ids, per_node(eds, len(node_ids)), strict=True):
            node = canopen.RemoteNode(nid, load_eds(f, nid))
            node.sdo.RESPONSE_TIMEOUT = sdo_timeout
            net.add_node(node)
            nodes.append(node)
        return survey_nodes(nodes, axes, mode, scales)
    finally:
        net.disconnect()
