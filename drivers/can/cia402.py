"""CiA 402 words shared by the master (`CanDriver`) and the simulated drives (`DriveNode`).

One place for the controlword commands, the statusword bit patterns and the drive's state machine,
so both ends of the bus read and write the same bits. Bit patterns from CiA 402 (IEC 61800-7-201),
section "device control".
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from drivers.base import DriveState

# --- object indices used on this bus --------------------------------------------------------------
CONTROLWORD = 0x6040
STATUSWORD = 0x6041
QUICK_STOP_OPTION = 0x605A
FAULT_REACTION_OPTION = 0x605E  # what the drive does in FAULT REACTION ACTIVE (FAULT_REACTIONS)
MODES_OF_OPERATION = 0x6060
MODES_DISPLAY = 0x6061
POSITION_DEMAND = 0x6062
POSITION_ACTUAL = 0x6064
FOLLOWING_ERROR_WINDOW = 0x6065
FOLLOWING_ERROR_TIMEOUT = 0x6066
VELOCITY_ACTUAL = 0x606C
TARGET_POSITION = 0x607A
SOFTWARE_POSITION_LIMIT = 0x607D  # sub 1 min, sub 2 max (counts)
MAX_PROFILE_VELOCITY = 0x607F  # counts/s: the drive refuses faster CSP steps
PROFILE_DECELERATION = 0x6084  # counts/s^2: the "slow down ramp" of fault reaction 1
QUICK_STOP_DECELERATION = 0x6085  # counts/s^2
ENCODER_RESOLUTION = 0x608F  # sub 1 encoder increments, sub 2 motor revolutions
GEAR_RATIO = 0x6091  # sub 1 motor revolutions, sub 2 shaft revolutions
FEED_CONSTANT = 0x6092  # sub 1 feed (um), sub 2 shaft revolutions: linear axes only
SI_UNIT_POSITION = 0x60A8  # CiA 303-2 coding: rad 0x00100000, m 0x00010000
INTERPOLATION_SUBMODE = 0x60C0  # INTEGER16: 0 linear interpolation, < 0 manufacturer specific
INTERPOLATION_DATA = 0x60C1  # sub 1: the next point x1 of interpolated position mode (INTEGER32)
INTERPOLATION_PERIOD = 0x60C2  # sub 1 value, sub 2 index: period = value * 10**index s
MAX_DECELERATION = (
    0x60C6  # counts/s^2: fault reaction 3 (the drive's own limit, see FAULT_REACTIONS)
)
FOLLOWING_ERROR_ACTUAL = 0x60F4
SUPPORTED_DRIVE_MODES = 0x6502

#: the position scaling objects (index, sub), in `counts_per_unit`'s argument order: encoder
#: increments, motor revolutions (0x608F), gear motor / shaft revolutions (0x6091), feed and its
#: shaft revolutions (0x6092)
POSITION_SCALING = (
    (ENCODER_RESOLUTION, 1),
    (ENCODER_RESOLUTION, 2),
    (GEAR_RATIO, 1),
    (GEAR_RATIO, 2),
    (FEED_CONSTANT, 1),
    (FEED_CONSTANT, 2),
)

MODE_CSP = 8
MODE_IP = 7
SUPPORTED_CSP_BIT = 1 << 7  # 0x6502 bit 7: cyclic synchronous position
SUPPORTED_IP_BIT = 1 << 6  # 0x6502 bit 6: interpolated position


@dataclass(frozen=True)
class PositionMode:
    """A position mode the bench streams in: its 0x6060 code, its 0x6502 bit, the object its
    cyclic setpoint goes to, and the controlword bits that make the drive follow it."""

    name: str  # "csp" | "ip": what --position-mode takes
    code: int  # 0x6060 / 0x6061
    supported_bit: int  # 0x6502
    setpoint: tuple[int, int]  # (index, sub) of the setpoint each cycle
    follow_bits: int  # controlword bits set with enable operation to follow the setpoints
    label: str


#: bit 4 of the controlword in interpolated position mode: "enable ip mode" (the drive takes
#: the interpolation data while it is set, and holds its position while it is clear)
CW_ENABLE_IP = 1 << 4
POSITION_MODES: dict[str, PositionMode] = {
    "csp": PositionMode(
        "csp", MODE_CSP, SUPPORTED_CSP_BIT, (TARGET_POSITION, 0), 0, "cyclic synchronous position"
    ),
    "ip": PositionMode(
        "ip",
        MODE_IP,
        SUPPORTED_IP_BIT,
        (INTERPOLATION_DATA, 1),
        CW_ENABLE_IP,
        "interpolated position",
    ),
}
MODE_BY_CODE = {m.code: m for m in POSITION_MODES.values()}
MODE_CHOICES = ("auto", *POSITION_MODES)


def streamable_modes(supported: int) -> tuple[PositionMode, ...]:
    """The position modes of a 0x6502 value the bench can stream in, in its order of preference
    (CSP first: the drive follows each point with no interpolation of its own to assume)."""
    return tuple(m for m in POSITION_MODES.values() if supported & m.supported_bit)


def choose_mode(supported: int, requested: str = "auto") -> PositionMode:
    """The mode to stream in: `requested` ("csp", "ip") if 0x6502 offers it, else with "auto" the
    first the drive offers; ValueError naming what the drive offers otherwise."""
    offered = streamable_modes(supported)
    if requested == "auto":
        if offered:
            return offered[0]
        raise ValueError(
            f"0x6502 supported drive modes = 0x{supported:08X}: neither cyclic synchronous "
            "position (bit 7) nor interpolated position (bit 6), the modes the bench streams in"
        )
    if requested not in POSITION_MODES:
        raise ValueError(f"position mode {requested!r}: must be one of {', '.join(MODE_CHOICES)}")
    mode = POSITION_MODES[requested]
    if mode not in offered:
        bit = mode.supported_bit.bit_length() - 1
        raise ValueError(
            f"0x6502 supported drive modes = 0x{supported:08X} lacks {mode.label} (bit {bit}), "
            f"asked by --position-mode {requested}"
        )
    return mode


SI_UNIT_CODES = {"rad": 0x00100000, "m": 0x00010000}

#: 0x605E fault reaction option code (CiA 402 / IEC 61800-7-201; -32768..-1 manufacturer specific, 4
#: "slow down on voltage limit" and 5..32767 reserved): the value and the deceleration object the
#: simulated drive ramps down at (None: no ramp). 0 switches the power stage off; the rack's plants
#: are position servos with no free-running model, so the axis stays where it was sampled, as if a
#: holding brake closed. 3, "slow down on the current limit", needs a torque model the plants lack:
#: the drive ramps at its max deceleration 0x60C6, the deceleration its current limit allows.
FAULT_REACTIONS: dict[int, tuple[str, int | None]] = {
    0: ("disable drive function (power stage off)", None),
    1: ("slow down on slow down ramp", PROFILE_DECELERATION),
    2: ("slow down on quick stop ramp", QUICK_STOP_DECELERATION),
    3: ("slow down on the current limit", MAX_DECELERATION),
}

# --- EMCY error codes (CiA 301 / CiA 402) ---------------------------------------------------------
EMCY_FOLLOWING_ERROR = 0x8611
EMCY_POSITION_LIMIT = 0x8612  # "reference limit": target beyond the software position limits
EMCY_VELOCITY_LIMIT = 0x8400  # "velocity speed controller": CSP step faster than 0x607F
EMCY_HEARTBEAT = 0x8130  # heartbeat of the master lost (0x1016 consumer)
EMCY_DESCRIPTIONS = {
    EMCY_FOLLOWING_ERROR: "following error beyond the window 0x6065",
    EMCY_POSITION_LIMIT: "target beyond the software position limits 0x607D",
    EMCY_VELOCITY_LIMIT: "target step faster than the max profile velocity 0x607F",
    EMCY_HEARTBEAT: "heartbeat of the master lost (0x1016)",
}

# --- controlword commands -------------------------------------------------------------------------
CW_DISABLE_VOLTAGE = 0x0000
CW_QUICK_STOP = 0x0002
CW_SHUTDOWN = 0x0006
CW_SWITCH_ON = 0x0007  # also "disable operation" from OPERATION_ENABLED
CW_DISABLE_OPERATION = 0x0007
CW_ENABLE_OPERATION = 0x000F
CW_FAULT_RESET = 0x0080  # rising edge of bit 7
#: the command bits 0-3 and 7 of the controlword (bits 4-6 are the mode's, 8 is halt)
CW_COMMAND_MASK = 0x008F


def commands_enable(cw: int) -> bool:
    """The controlword commands enable operation, whatever the mode's bits 4-6 say."""
    return cw & CW_COMMAND_MASK == CW_ENABLE_OPERATION


# --- statusword -----------------------------------------------------------------------------------
SW_FAULT_BIT = 1 << 3
SW_REMOTE = 1 << 9
SW_TARGET_REACHED = 1 << 10
SW_INTERNAL_LIMIT = 1 << 11
SW_FOLLOWS_COMMAND = 1 << 12  # CSP: the drive follows the target; IP: ip mode active
SW_FOLLOWING_ERROR = 1 << 13  # CSP: following error (IP: reserved)

#: (mask, value) of the state bits 0-3, 5, 6 of the statusword
_SW_PATTERNS: tuple[tuple[DriveState, int, int], ...] = (
    (DriveState.NOT_READY_TO_SWITCH_ON, 0x4F, 0x00),
    (DriveState.SWITCH_ON_DISABLED, 0x4F, 0x40),
    (DriveState.READY_TO_SWITCH_ON, 0x6F, 0x21),
    (DriveState.SWITCHED_ON, 0x6F, 0x23),
    (DriveState.OPERATION_ENABLED, 0x6F, 0x27),
    (DriveState.QUICK_STOP_ACTIVE, 0x6F, 0x07),
    (DriveState.FAULT_REACTION_ACTIVE, 0x4F, 0x0F),
    (DriveState.FAULT, 0x4F, 0x08),
)

#: the state bits a drive reports, with bit 4 (voltage enabled) where power is on
_SW_OF_STATE: dict[DriveState, int] = {
    DriveState.NOT_READY_TO_SWITCH_ON: 0x00,
    DriveState.SWITCH_ON_DISABLED: 0x40,
    DriveState.READY_TO_SWITCH_ON: 0x31,
    DriveState.SWITCHED_ON: 0x33,
    DriveState.OPERATION_ENABLED: 0x37,
    DriveState.QUICK_STOP_ACTIVE: 0x17,
    DriveState.FAULT_REACTION_ACTIVE: 0x1F,
    DriveState.FAULT: 0x08,
}


#: the states of a drive in fault: the reaction (0x605E) still running, then FAULT (only a fault
#: reset leaves it)
FAULTED = frozenset({DriveState.FAULT_REACTION_ACTIVE, DriveState.FAULT})


class StatuswordError(ValueError):
    """A statusword whose state bits match no CiA 402 state."""


def decode_statusword(sw: int) -> DriveState:
    """The CiA 402 state a statusword reports."""
    for state, mask, value in _SW_PATTERNS:
        if sw & mask == value:
            return state
    raise StatuswordError(f"statusword 0x{sw:04X}: state bits match no CiA 402 state")


def encode_statusword(
    state: DriveState,
    *,
    target_reached: bool = False,
    following_error: bool = False,
    internal_limit: bool = False,
    follows: bool = True,
) -> int:
    """What a drive in `state` reports (remote bit always set: it obeys the bus). `follows`:
    bit 12 while operation is enabled (in IP mode only with the controlword's enable-ip bit)."""
    sw = _SW_OF_STATE[state] | SW_REMOTE
    if target_reached:
        sw |= SW_TARGET_REACHED
    if internal_limit:
        sw |= SW_INTERNAL_LIMIT
    if state is DriveState.OPERATION_ENABLED and follows:
        sw |= SW_FOLLOWS_COMMAND
    if following_error:
        sw |= SW_FOLLOWING_ERROR
    return sw


def next_state(
    state: DriveState, cw: int, previous_cw: int = 0, *, quick_stop_stays: bool = True
) -> DriveState:
    """The drive's state machine: the state after controlword `cw` (CiA 402 transitions 2-12, 15,
    16).

    Fault reset acts on the rising edge of bit 7 (so `previous_cw` is needed). With the quick stop
    option code 5..8 (`quick_stop_stays`), QUICK_STOP_ACTIVE stays after the ramp and enable
    operation returns (16).
    """
    s = DriveState
    fault_reset_edge = bool(cw & 0x80) and not previous_cw & 0x80
    if state is s.FAULT:
        return s.SWITCH_ON_DISABLED if fault_reset_edge else s.FAULT  # 15
    if state in (s.NOT_READY_TO_SWITCH_ON, s.FAULT_REACTION_ACTIVE):
        return state  # automatic transitions only
    if cw & 0x80:
        return state  # fault reset: no other command
    voltage = bool(cw & 0x02)
    quick = not cw & 0x04  # bit 2 low = quick stop
    if not voltage:  # disable voltage: 7, 9, 10, 12
        return s.SWITCH_ON_DISABLED
    if quick:  # quick stop: 7, 10, 11
        if state is s.OPERATION_ENABLED:
            return s.QUICK_STOP_ACTIVE
        if state is s.QUICK_STOP_ACTIVE:
            return state if quick_stop_stays else s.SWITCH_ON_DISABLED
        return s.SWITCH_ON_DISABLED
    switch_on, enable = bool(cw & 0x01), bool(cw & 0x08)
    if state is s.SWITCH_ON_DISABLED:
        return s.READY_TO_SWITCH_ON if not switch_on else state  # 2
    if state is s.READY_TO_SWITCH_ON:
        if not switch_on:
            return state
        return s.OPERATION_ENABLED if enable else s.SWITCHED_ON  # 3 (+4)
    if state is s.SWITCHED_ON:
        if not switch_on:
            return s.READY_TO_SWITCH_ON  # 6
        return s.OPERATION_ENABLED if enable else state  # 4
    if state is s.OPERATION_ENABLED:
        if not switch_on:
            return s.READY_TO_SWITCH_ON  # 8
        return state if enable else s.SWITCHED_ON  # 5
    if state is s.QUICK_STOP_ACTIVE:
        return s.OPERATION_ENABLED if (enable and switch_on and quick_stop_stays) else state  # 16
    return state


def interpolation_period_code(cycle_time: float) -> tuple[int, int]:
    """0x60C2 (value, index) with value * 10**index == cycle_time exactly (to 1 ns); raises
    ValueError if none."""
    for index in range(-3, -10, -1):
        value = cycle_time / 10.0**index
        if abs(value - round(value)) < 1e-6 and 1 <= round(value) <= 255:
            return round(value), index
    raise ValueError(
        f"cycle_time = {cycle_time} s: not expressible as 0x60C2 value (1..255) * 10**index"
    )


def interpolation_period(value: int, index: int) -> float:
    """0x60C2 decoded to s."""
    return value * 10.0**index


def counts_per_unit(
    unit: str,
    encoder_increments: int,
    motor_revolutions: int,
    gear_motor: int,
    gear_shaft: int,
    feed_um: int,
    feed_shaft: int,
) -> float:
    """Encoder counts per rad (rotary axis) or per m (linear axis: feed per shaft revolution in
    um), from the drive's 0x608F, 0x6091 and 0x6092. Both ends compute it with this one function."""
    for name, v in (
        ("0x608F:1 encoder increments", encoder_increments),
        ("0x608F:2 motor revolutions", motor_revolutions),
        ("0x6091:1 motor revolutions", gear_motor),
        ("0x6091:2 shaft revolutions", gear_shaft),
        ("0x6092:1 feed", feed_um),
        ("0x6092:2 shaft revolutions", feed_shaft),
    ):
        if v <= 0:
            raise ValueError(f"{name} = {v}: must be >= 1")
    per_shaft_rev = encoder_increments / motor_revolutions * gear_motor / gear_shaft
    if unit == "rad":
        return per_shaft_rev / (2.0 * math.pi)
    if unit == "m":
        return per_shaft_rev / (feed_um * 1e-6 / feed_shaft)
    raise ValueError(f"unit = {unit!r}: must be 'rad' or 'm'")
