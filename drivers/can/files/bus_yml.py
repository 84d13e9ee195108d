"""A ros2_canopen `bus.yml` read as it is written: the master, and per device its file, its SDO list
and its PDO configuration, every key checked.

Two layouts of the file are in use and both are read: lely's dcfgen form (`master:`, `options:`,
then one top-level key per device) and ros2_canopen's (`defaults:` merged into each device of
`nodes:`; a key a node sets itself wins over the default). Every key is one of three kinds:

- used: it shapes the bus (`node_id`, `dcf`, `sdo`, `rpdo`/`tpdo`, `position_mode`,
  `scale_pos_to_dev`, `sync_period`, ...);
- ignored: it configures the ROS side only (`driver`, `package`, `namespace`, ...): listed in the
  notes, the bus is the same with or without it;
- unsupported: it would change the bus in a way the bench does not do (`heartbeat_producer`,
  `error_behavior`, a PDO's `event_timer`, ...): refused, since a run would not be what the file
  says.

Anything else is a typo or a key of another tool: refused, naming file, device and key. Units stay
the file's here (sync_period in us, period in ms); `bus_plan` converts them once.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

from drivers.base import DriverError


class BusFileError(DriverError):
    """A bus.yml the bench cannot run as written; the message names the file, the device and the
    key."""


MASTER_USED = frozenset({"node_id", "sync_period"})
MASTER_IGNORED = frozenset(
    {
        "driver",
        "package",
        "namespace",
        "baudrate",
        "vendor_id",
        "product_code",
        "revision_number",
        "serial_number",
        "boot_time",
        "boot_timeout",
        "start",
        "start_nodes",
        "start_all_nodes",
        "reset_all_nodes",
        "stop_all_nodes",
        "nmt_inhibit_time",
    }
)
MASTER_UNSUPPORTED = frozenset(
    {
        "heartbeat_producer",
        "heartbeat_consumer",
        "heartbeat_multiplier",
        "sync_window",
        "sync_overflow",
        "emcy_inhibit_time",
        "error_behavior",
        "time_cob_id",
    }
)
DEVICE_USED = frozenset(
    {
        "node_id",
        "dcf",
        "sdo",
        "rpdo",
        "tpdo",
        "position_mode",
        "period",
        "scale_pos_to_dev",
        "scale_pos_from_dev",
        "scale_vel_to_dev",
        "scale_vel_from_dev",
        "offset_pos_to_dev",
        "offset_pos_from_dev",
    }
)
DEVICE_IGNORED = frozenset(
    {
        "driver",
        "package",
        "namespace",
        "enable_lazy_load",
        "dcf_path",
        "polling",
        "revision_number",
        "serial_number",
        "boot_timeout_ms",
        "sdo_timeout_ms",
        "switching_state",
        "homing_timeout_seconds",
        "diagnostics",
        "remappings",
        "velocity_mode",
        "torque_mode",
        "boot",
        "mandatory",
        "reset_communication",
        "scale_eff_from_dev",
    }
)
DEVICE_UNSUPPORTED = frozenset(
    {
        "heartbeat_producer",
        "heartbeat_consumer",
        "heartbeat_multiplier",
        "error_behavior",
        "time_cob_id",
        "guard_time",
        "life_time_factor",
        "software_file",
        "software_version",
        "configuration_file",
        "restore_configuration",
        "num_channels",
        "channels",
        "channel_names",
    }
)
PDO_USED = frozenset({"enabled", "cob_id", "transmission", "mapping"})
#: PDO timing the bench's bus does not use: accepted at 0 (off), refused otherwise
PDO_ZERO_ONLY = frozenset({"inhibit_time", "event_timer", "event_deadline", "sync_start"})
OPTIONS_IGNORED = frozenset({"dcf_path", "heartbeat_multiplier", "retry_factor"})

_WHY_UNSUPPORTED = "the bench's bus would not do what it says"


@dataclass(frozen=True)
class SdoWrite:
    index: int
    subindex: int
    value: int


@dataclass(frozen=True)
class PdoConfig:
    """One `rpdo`/`tpdo` entry as written; None: the key is absent (the file's default holds)."""

    direction: str  # "rx" | "tx", seen from the device (as dcfgen reads them)
    number: int  # 1..512
    enabled: bool
    cob_id: int | str | None  # "auto", a number, or None
    transmission: int | None
    mapping: tuple[tuple[int, int], ...] | None  # (index, sub index) in order


@dataclass(frozen=True)
class BusDevice:
    name: str
    node_id: int | None
    dcf: Path
    sdo: tuple[SdoWrite, ...]
    pdos: tuple[PdoConfig, ...]
    position_mode: int | None
    period_ms: float | None
    scaling: Mapping[str, float]  # the scale_*/offset_* keys given
    ignored: tuple[str, ...]


@dataclass(frozen=True)
class BusFile:
    path: Path
    master_id: int | None
    sync_period_us: int | None
    devices: tuple[BusDevice, ...]
    ignored: tuple[str, ...]  # "master.driver", "options.dcf_path", ...


def _fail(path: Path, where: str, text: str) -> BusFileError:
    return BusFileError(f"{path}: {where}: {text}")


def _int(path: Path, where: str, value: object) -> int:
    """An integer as YAML gives it (0x60C2 is one) or as a string ("0x60C2", "24")."""
    if isinstance(value, bool):
        raise _fail(path, where, f"{value!r}: must be an integer")
    if isinstance(value, int):
        return value
    if isinstance(value, str):
        try:
            return int(value.strip(), 0)
        except ValueError:
            pass
    raise _fail(path, where, f"{value!r}: must be an integer")


def _number(path: Path, where: str, value: object) -> float:
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return float(value)
    raise _fail(path, where, f"{value!r}: must be a number")


def _mapping(path: Path, where: str, value: object) -> dict:
    if not isinstance(value, dict):
        raise _fail(path, where, f"must be a mapping of keys, not {type(value).__name__}")
    return value


def _check_keys(
    path: Path,
    where: str,
    keys,
    used: frozenset[str],
    ignored: frozenset[str],
    unsupported: frozenset[str],
) -> list[str]:
    """The ignored keys given; a named refusal for an unsupported or unknown one."""
    for key in keys:
        if not isinstance(key, str):
            raise _fail(path, where, f"key {key!r}: must be a name")
        if key in unsupported:
            raise _fail(path, f"{where}.{key}", f"not supported: {_WHY_UNSUPPORTED}")
        if key not in used | ignored:
            raise _fail(
                path,
                f"{where}.{key}",
                f"unknown key; the bench reads {', '.join(sorted(used))} and ignores "
                f"{', '.join(sorted(ignored))}",
            )
    return [k for k in keys if k in ignored]


def _pdos(path: Path, where: str, direction: str, value: object) -> list[PdoConfig]:
    out = []
    for number, cfg in _mapping(path, where, value).items():
        at = f"{where}.{number}"
        n = _int(path, at, number)
        if not 1 <= n <= 512:
            raise _fail(path, at, f"PDO number {n}: must be in 1..512")
        cfg = {} if cfg is None else _mapping(path, at, cfg)
        _check_keys(path, at, cfg, PDO_USED | PDO_ZERO_ONLY, frozenset(), frozenset())
        for key in PDO_ZERO_ONLY & set(cfg):
            if _int(path, f"{at}.{key}", cfg[key]) != 0:
                raise _fail(
                    path,
                    f"{at}.{key}",
                    f"{cfg[key]}: not supported (the bench's PDOs go on every SYNC); give 0 or "
                    "leave it out",
                )
        enabled = cfg.get("enabled", True)
        if not isinstance(enabled, bool):
            raise _fail(path, f"{at}.enabled", f"{enabled!r}: must be true or false")
        cob = cfg.get("cob_id")
        if cob is not None and cob != "auto":
            cob = _int(path, f"{at}.cob_id", cob)
        mapping = None
        if "mapping" in cfg:
            entries = cfg["mapping"] or []
            if not isinstance(entries, list):
                raise _fail(path, f"{at}.mapping", "must be a list of {index, sub_index}")
            mapping = []
            for k, e in enumerate(entries):
                e_at = f"{at}.mapping[{k}]"
                e = _mapping(path, e_at, e)
                _check_keys(
                    path, e_at, e, frozenset({"index", "sub_index"}), frozenset(), frozenset()
                )
                if "index" not in e:
                    raise _fail(path, e_at, "needs index")
                mapping.append(
                    (
                        _int(path, f"{e_at}.index", e["index"]),
                        _int(path, e_at, e.get("sub_index", 0)),
                    )
                )
            mapping = tuple(mapping)
        transmission = cfg.get("transmission")
        out.append(
            PdoConfig(
                direction,
                n,
                enabled,
                cob,
                None if transmission is None else _int(path, f"{at}.transmission", transmission),
                mapping,
            )
        )
    return out


def _sdo(path: Path, where: str, value: object) -> tuple[SdoWrite, ...]:
    if not isinstance(value, list):
        raise _fail(path, where, "must be a list of {index, sub_index, value}")
    out = []
    for k, e in enumerate(value):
        at = f"{where}[{k}]"
        e = _mapping(path, at, e)
        _check_keys(
            path, at, e, frozenset({"index", "sub_index", "value"}), frozenset(), frozenset()
        )
        if "index" not in e or "value" not in e:
            raise _fail(path, at, "needs index and value")
        out.append(
            SdoWrite(
                _int(path, f"{at}.index", e["index"]),
                _int(path, f"{at}.sub_index", e.get("sub_index", 0)),
                _int(path, f"{at}.value", e["value"]),
            )
        )
    return tuple(out)


def _device(path: Path, name: str, cfg: dict) -> BusDevice:
    where = f"device {name}"
    ignored = _check_keys(path, where, cfg, DEVICE_USED, DEVICE_IGNORED, DEVICE_UNSUPPORTED)
    if "dcf" not in cfg:
        raise _fail(path, where, "needs dcf (the device's EDS or DCF file)")
    dcf = Path(str(cfg["dcf"]))
    dcf = dcf if dcf.is_absolute() else path.parent / dcf
    if not dcf.is_file():
        raise _fail(path, f"{where}.dcf", f"{cfg['dcf']}: no such file ({dcf})")
    pdos = [
        *_pdos(path, f"{where}.rpdo", "rx", cfg.get("rpdo", {})),
        *_pdos(path, f"{where}.tpdo", "tx", cfg.get("tpdo", {})),
    ]
    scaling = {
        k: _number(path, f"{where}.{k}", cfg[k])
        for k in cfg
        if k.startswith(("scale_", "offset_")) and k in DEVICE_USED
    }
    return BusDevice(
        name,
        None if "node_id" not in cfg else _int(path, f"{where}.node_id", cfg["node_id"]),
        dcf,
        _sdo(path, f"{where}.sdo", cfg["sdo"]) if "sdo" in cfg else (),
        tuple(pdos),
        None
        if "position_mode" not in cfg
        else _int(path, f"{where}.position_mode", cfg["position_mode"]),
        None if "period" not in cfg else _number(path, f"{where}.period", cfg["period"]),
        scaling,
        tuple(ignored),
    )


def _devices(path: Path, top: dict) -> list[tuple[str, dict]]:
    """(name, merged keys) of every device, in the file's order."""
    if "nodes" in top:
        extra = [k for k in top if k not in ("options", "master", "defaults", "nodes")]
        if extra:
            raise _fail(
                path,
                extra[0],
                "unknown top-level key beside nodes: (devices go under nodes:, shared keys under "
                "defaults:)",
            )
        defaults = _mapping(path, "defaults", top.get("defaults") or {})
        nodes = _mapping(path, "nodes", top["nodes"] or {})
        return [
            (str(name), {**defaults, **_mapping(path, f"nodes.{name}", cfg or {})})
            for name, cfg in nodes.items()
        ]
    if "defaults" in top:
        raise _fail(path, "defaults", "needs nodes: (ros2_canopen merges defaults into nodes)")
    return [
        (str(name), _mapping(path, f"device {name}", cfg or {}))
        for name, cfg in top.items()
        if name not in ("options", "master") and not str(name).startswith(".")
    ]


def load_bus_file(path: str | Path) -> BusFile:
    """Read and check `path`; `BusFileError` naming file, device and key for anything the bench
    cannot run as written."""
    import yaml

    path = Path(path)
    try:
        top = yaml.safe_load(path.read_text())
    except OSError as exc:
        raise BusFileError(f"{path}: cannot read: {exc.strerror or exc}") from None
    except yaml.YAMLError as exc:
        raise BusFileError(f"{path}: not YAML: {str(exc).splitlines()[0]}") from None
    top = _mapping(path, "the file", top)
    if "master" not in top:
        raise _fail(path, "master", "missing (the master's node_id and sync_period)")
    master = _mapping(path, "master", top["master"] or {})
    ignored = [
        f"master.{k}"
        for k in _check_keys(
            path, "master", master, MASTER_USED, MASTER_IGNORED, MASTER_UNSUPPORTED
        )
    ]
    options = _mapping(path, "options", top.get("options") or {})
    ignored += [
        f"options.{k}"
        for k in _check_keys(path, "options", options, frozenset(), OPTIONS_IGNORED, frozenset())
    ]
    devices = tuple(_device(path, name, cfg) for name, cfg in _devices(path, top))
    if not devices:
        raise _fail(path, "devices", "none: a device per drive (under nodes:, or at the top)")
    return BusFile(
        path,
        None if "node_id" not in master else _int(path, "master.node_id", master["node_id"]),
        None
        if "sync_period" not in master
        else _int(path, "master.sync_period", master["sync_period"]),
        devices,
        tuple(ignored),
    )
