"""A small qemu guest with a real SocketCAN vcan0, for the ``vcan``-marked tests.

This machine's kernel has no CAN at all, so the suite brings its own: Debian's
stock amd64 kernel (whatever ``linux-image-amd64`` depends on when first fetched),
a busybox initramfs (``init.sh``) that mounts the host root read-only over
virtio-9p under a tmpfs overlay, creates vcan0 and runs one command (normally
``python -m pytest -m vcan``) in a chroot, then powers off. qemu runs under TCG
(this host's KVM cannot run a stock kernel) inside ``timeout``.

Standard library only (it runs before the venv exists, from the Makefile).

    python tests/vcan/guest.py fetch             # install qemu, fetch + cache kernel and busybox
    python tests/vcan/guest.py run [PYTEST ARGS] # boot, run pytest -m vcan, exit with its code
    python tests/vcan/guest.py run --cmd 'ip -d link show vcan0'
"""

from __future__ import annotations

import argparse
import concurrent.futures
import contextlib
import fcntl
import gzip
import hashlib
import io
import json
import lzma
import os
import re
import shlex
import shutil
import socket
import struct
import subprocess
import sys
import tempfile
import threading
import time
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

HERE = Path(__file__).resolve().parent
PROJECT = HERE.parent.parent
CACHE = Path(os.environ.get("VCAN_GUEST_CACHE", PROJECT / ".cache" / "vcan-guest"))
INIT_TEMPLATE = HERE / "init.sh"

# Modules the guest loads; their dependencies are added from each module's depends= field.
WANTED_MODULES = [
    "virtio_pci",
    "virtio_rng",  # the 9p transport, and entropy for Python's startup
    "9pnet_virtio",
    "9p",
    "overlay",  # host root (9p, read-only) + tmpfs overlay
    "can_raw",
    "can_bcm",
    "can_dev",
    "vcan",  # can_bcm: python-can's send_periodic uses the kernel's BCM
]
QEMU = "qemu-system-x86_64"
APT_HOST_PACKAGES = [
    "qemu-system-x86",
    "can-utils",
]  # can-utils: the guest's candump (host root is its root)
HOST_TOOLS = (QEMU, "candump")
MEMORY_MB = int(os.environ.get("VCAN_GUEST_MEMORY_MB", "2048"))
CPUS = int(os.environ.get("VCAN_GUEST_CPUS", "2"))
# The guest's tests take ~150 s on an idle host and ~250 s for most of them with the host's two
# cores busy (TCG shares them); a timeout is no finding about the bus, so it is generous.
TIMEOUT_S = float(os.environ.get("VCAN_GUEST_TIMEOUT", "1800"))
KERNEL_CMDLINE = "console=ttyS0 panic=-1 quiet loglevel=3 mitigations=off random.trust_cpu=on"
MARK = "VCAN-GUEST:"
HOST_VCAN_ITEMS: dict[
    str, str
] = {}  # nodeid -> file, filled by tests/conftest.py in a host session


class GuestUnavailable(RuntimeError):
    """The guest cannot be built or booted here (qemu missing, no package archive, ...)."""


def in_ci() -> bool:
    return os.environ.get("CI", "").strip().lower() not in ("", "0", "false", "no")


def native_vcan(channel: str = "vcan0") -> bool:
    """True when this kernel has AF_CAN and `channel` exists and is up: no guest needed."""
    if not hasattr(socket, "AF_CAN"):
        return False
    try:
        with socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW) as s:
            s.bind((channel,))
        flags = int(Path(f"/sys/class/net/{channel}/flags").read_text(), 16)
    except (OSError, ValueError):
        return False
    return bool(flags & 0x1)  # IFF_UP


def log(msg: str) -> None:
    print(f"[vcan-guest] {msg}", file=sys.stderr, flush=True)


# ----------------------------------------------------------------------------- apt


def _apt(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess:
    if not shutil.which(args[0]):
        raise GuestUnavailable(
            f"{args[0]} not found (a Debian-based host is needed to fetch the guest)"
        )
    opts = ["-o", "APT::Sandbox::User=root"] if os.geteuid() == 0 else []
    env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
    return subprocess.run(
        [args[0], *opts, *args[1:]], cwd=cwd, env=env, capture_output=True, text=True
    )


_apt_updated = False


def _apt_update_once() -> None:
    global _apt_updated
    if _apt_updated or os.geteuid() != 0:
        return
    log("apt-get update")
    r = _apt("apt-get", "update", "-q")
    _apt_updated = True
    if r.returncode != 0:
        raise GuestUnavailable(f"apt-get update failed:\n{r.stderr[-2000:]}")


def _apt_retry(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess:
    """Run an apt command; on failure run `apt-get update` once (as root) and retry."""
    r = _apt(*args, cwd=cwd)
    if r.returncode != 0 and os.geteuid() == 0 and not _apt_updated:
        _apt_update_once()
        r = _apt(*args, cwd=cwd)
    return r


def _resolve_kernel_package() -> str:
    """The package linux-image-amd64 depends on today (e.g. linux-image-6.1.0-58-amd64)."""
    for _ in range(2):
        r = _apt("apt-cache", "depends", "linux-image-amd64")
        deps = [
            ln.split(":", 1)[1].strip()
            for ln in r.stdout.splitlines()
            if ln.strip().startswith("Depends:")
        ]
        deps = [d for d in deps if d.startswith("linux-image-") and "cloud" not in d]
        if deps:
            return deps[0]
        if _apt_updated or os.geteuid() != 0:
            break
        _apt_update_once()
    raise GuestUnavailable(
        "cannot resolve linux-image-amd64 with apt-cache (run `apt-get update`?)"
    )


def _download_deb(package: str, into: Path) -> Path:
    into.mkdir(parents=True, exist_ok=True)
    for old in into.glob("*.deb"):
        old.unlink()
    r = _apt_retry("apt-get", "download", "-q", package, cwd=into)
    debs = sorted(into.glob("*.deb"))
    if r.returncode != 0 or not debs:
        raise GuestUnavailable(f"apt-get download {package} failed:\n{r.stderr[-2000:]}")
    return debs[0]


def ensure_host_tools() -> str:
    """qemu, and can-utils for the guest (it runs the host's binaries: the host root is its
    root)."""
    if all(shutil.which(t) for t in HOST_TOOLS):
        return shutil.which(QEMU)
    missing = [t for t in HOST_TOOLS if not shutil.which(t)]
    if os.geteuid() != 0:
        raise GuestUnavailable(
            f"{', '.join(missing)} not found: `sudo apt-get install {' '.join(APT_HOST_PACKAGES)}` "
            "(or use native vcan)"
        )
    log(f"{', '.join(missing)} not found: apt-get install " + " ".join(APT_HOST_PACKAGES))
    r = _apt_retry("apt-get", "install", "-y", "-q", "--no-install-recommends", *APT_HOST_PACKAGES)
    qemu = shutil.which(QEMU)
    if r.returncode != 0 or not all(shutil.which(t) for t in HOST_TOOLS):
        raise GuestUnavailable(
            f"apt-get install {' '.join(APT_HOST_PACKAGES)} failed:\n{r.stderr[-2000:]}"
        )
    return qemu


# ----------------------------------------------------------------------------- kernel modules


def _read_module(path: Path) -> bytes:
    data = path.read_bytes()
    if path.suffix == ".xz":
        return lzma.decompress(data)
    if path.suffix == ".gz":
        return gzip.decompress(data)
    if path.suffix == ".zst":
        zstd = shutil.which("zstd")
        if not zstd:
            raise GuestUnavailable(f"{path.name} is zstd-compressed and zstd is not installed")
        return subprocess.run([zstd, "-dc", str(path)], capture_output=True, check=True).stdout
    return data


def modinfo(ko: bytes) -> dict[str, list[str]]:
    """The key=value strings of an ELF64 module's .modinfo section (what modinfo(8) prints)."""
    if ko[:4] != b"\x7fELF" or ko[4] != 2 or ko[5] != 1:
        raise ValueError("not a little-endian ELF64 module")
    (shoff,) = struct.unpack_from("<Q", ko, 0x28)
    shentsize, shnum, shstrndx = struct.unpack_from("<HHH", ko, 0x3A)

    def section(i: int) -> tuple[int, int, int]:
        name, _type, _flags, _addr, off, size = struct.unpack_from(
            "<IIQQQQ", ko, shoff + i * shentsize
        )
        return name, off, size

    _, stroff, _ = section(shstrndx)
    info: dict[str, list[str]] = {}
    for i in range(shnum):
        name, off, size = section(i)
        if ko[stroff + name : ko.index(b"\0", stroff + name)] != b".modinfo":
            continue
        for entry in ko[off : off + size].split(b"\0"):
            if b"=" in entry:
                key, value = entry.decode(errors="replace").split("=", 1)
                info.setdefault(key, []).append(value)
    return info


def _norm(name: str) -> str:
    return name.replace("-", "_")


def resolve_modules(moddir: Path, wanted: list[str]) -> list[tuple[str, Path]]:
    """(name, file) for `wanted` and their depends=, dependencies first (no depmod needed)."""
    index: dict[str, Path] = {}
    for p in moddir.rglob("*.ko*"):
        index[_norm(p.name.split(".ko")[0])] = p
    order: list[tuple[str, Path]] = []
    state: dict[str, str] = {}

    def visit(name: str) -> None:
        name = _norm(name)
        if state.get(name) == "done":
            return
        if state.get(name) == "visiting":
            raise GuestUnavailable(f"module dependency cycle at {name}")
        if name not in index:
            raise GuestUnavailable(
                f"module {name} not in {moddir} (built in? check the kernel config)"
            )
        state[name] = "visiting"
        for dep in modinfo(_read_module(index[name])).get("depends", [""])[0].split(","):
            if dep:
                visit(dep)
        state[name] = "done"
        order.append((name, index[name]))

    for w in wanted:
        visit(w)
    return order


# ----------------------------------------------------------------------------- initramfs


def _is_static_elf(path: Path) -> bool:
    data = path.read_bytes()[:4096]
    return (
        data[:4] == b"\x7fELF" and b"/lib64/ld-linux" not in data and b"/lib/ld-linux" not in data
    )


def _cpio(entries: list[tuple[str, int, bytes, int]]) -> bytes:
    """newc cpio: (name, mode, data, rdev as (major << 8 | minor)), deterministic."""
    out = io.BytesIO()

    def pad() -> None:
        out.write(b"\0" * (-out.tell() % 4))

    for ino, (name, mode, data, rdev) in enumerate([*entries, ("TRAILER!!!", 0, b"", 0)], start=1):
        raw = name.encode() + b"\0"
        fields = [ino, mode, 0, 0, 1, 0, len(data), 0, 0, rdev >> 8, rdev & 0xFF, len(raw), 0]
        out.write(b"070701" + b"".join(b"%08X" % f for f in fields) + raw)
        pad()
        out.write(data)
        pad()
    return out.getvalue()


def build_initramfs(busybox: Path, modules: list[tuple[str, Path]], dest: Path) -> None:
    init = INIT_TEMPLATE.read_text().replace("@MODULES@", " ".join(n for n, _ in modules))
    entries: list[tuple[str, int, bytes, int]] = [
        (d, 0o040755, b"", 0)
        for d in [
            "bin",
            "dev",
            "proc",
            "sys",
            "lower",
            "rw",
            "newroot",
            "results",
            "lib",
            "lib/modules",
        ]
    ]
    entries.append(("dev/console", 0o020600, b"", (5 << 8) | 1))
    entries.append(("init", 0o100755, init.encode(), 0))
    entries.append(("bin/busybox", 0o100755, busybox.read_bytes(), 0))
    entries += [(f"lib/modules/{n}.ko", 0o100644, _read_module(p), 0) for n, p in modules]
    tmp = dest.with_suffix(".tmp")
    with gzip.GzipFile(tmp, "wb", compresslevel=1, mtime=0) as f:
        f.write(_cpio(entries))
    tmp.replace(dest)


# ----------------------------------------------------------------------------- cache


@dataclass
class GuestImage:
    kernel: Path
    initramfs: Path
    release: str


@contextlib.contextmanager
def _locked():
    CACHE.mkdir(parents=True, exist_ok=True)
    with open(CACHE / ".lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        yield


def _fetch_kernel() -> Path:
    """Download + unpack the kernel package once; keep only vmlinuz and the modules we load."""
    pkg = _resolve_kernel_package()
    kdir = CACHE / pkg
    log(f"fetching {pkg} (apt-get download, dpkg -x)")
    with tempfile.TemporaryDirectory(dir=CACHE) as tmp:
        deb = _download_deb(pkg, Path(tmp))
        unpacked = Path(tmp) / "x"
        subprocess.run(["dpkg", "-x", str(deb), str(unpacked)], check=True)
        (vmlinuz,) = unpacked.glob("boot/vmlinuz-*")
        (moddir,) = unpacked.glob("lib/modules/*")
        modules = resolve_modules(moddir, WANTED_MODULES)
        staging = Path(tmp) / "k"
        (staging / "modules").mkdir(parents=True)
        shutil.copy2(vmlinuz, staging / "vmlinuz")
        for name, path in modules:
            shutil.copy2(path, staging / "modules" / f"{name}{''.join(path.suffixes)}")
        meta = {
            "package": pkg,
            "release": moddir.name,
            "deb": deb.name,
            "modules": [n for n, _ in modules],
        }
        (staging / "kernel.json").write_text(json.dumps(meta, indent=1) + "\n")
        shutil.rmtree(kdir, ignore_errors=True)
        staging.rename(kdir)
    (CACHE / "kernel").write_text(pkg + "\n")
    return kdir


def _fetch_busybox() -> Path:
    dest = CACHE / "busybox"
    if dest.exists():
        return dest
    log("fetching busybox-static (apt-get download, dpkg -x)")
    with tempfile.TemporaryDirectory(dir=CACHE) as tmp:
        deb = _download_deb("busybox-static", Path(tmp))
        subprocess.run(["dpkg", "-x", str(deb), f"{tmp}/x"], check=True)
        src = Path(tmp) / "x" / "bin" / "busybox"
        if not _is_static_elf(src):
            raise GuestUnavailable("busybox-static's /bin/busybox is not a static binary")
        shutil.copy2(src, dest)
    return dest


def ensure(refresh: bool = False) -> GuestImage:
    """Everything the guest needs, cached under .cache/vcan-guest/ (fast when cached)."""
    ensure_host_tools()
    with _locked():
        stamp = CACHE / "kernel"
        kdir = CACHE / stamp.read_text().strip() if stamp.exists() else None
        if refresh or kdir is None or not (kdir / "kernel.json").exists():
            kdir = _fetch_kernel()
        busybox = _fetch_busybox()
        meta = json.loads((kdir / "kernel.json").read_text())
        modules = [(n, next((kdir / "modules").glob(f"{n}.ko*"))) for n in meta["modules"]]
        digest = hashlib.sha256(INIT_TEMPLATE.read_bytes() + busybox.read_bytes())
        digest.update(" ".join(meta["modules"]).encode() + meta["release"].encode())
        initramfs = kdir / f"initramfs-{digest.hexdigest()[:16]}.cpio.gz"
        if not initramfs.exists():
            for old in kdir.glob("initramfs-*.cpio.gz"):
                old.unlink()
            build_initramfs(busybox, modules, initramfs)
        return GuestImage(kernel=kdir / "vmlinuz", initramfs=initramfs, release=meta["release"])


# ----------------------------------------------------------------------------- boot


@dataclass
class GuestResult:
    exit_code: int | None  # the guest command's exit code; None if it never reported one
    came_up: bool  # init reached vcan0 up and started the command
    timed_out: bool
    results_dir: Path
    console: list[str] = field(default_factory=list)
    seconds: float = 0.0
    release: str = ""

    def junit_counts(self) -> dict[str, int] | None:
        """tests, passed, failures, errors and skipped from the guest pytest's junit report."""
        path = self.results_dir / "junit.xml"
        if not path.exists():
            return None
        suite = ET.parse(path).getroot()
        suite = suite.find("testsuite") if suite.tag == "testsuites" else suite
        n = {k: int(suite.get(k, 0)) for k in ("tests", "failures", "errors", "skipped")}
        n["passed"] = n["tests"] - n["failures"] - n["errors"] - n["skipped"]
        return n

    @property
    def command_output(self) -> list[str]:
        """Console lines after the guest came up, without the harness's own markers."""
        start = next((i + 1 for i, ln in enumerate(self.console) if ln.startswith(MARK + " up")), 0)
        return [
            ln for ln in self.console[start:] if not ln.startswith(MARK) and not _KMSG.match(ln)
        ]


_KMSG = re.compile(r"^\[\s*\d+\.\d+\] ")  # kernel messages on the console ("reboot: Power down")
_PASS_ENV = (
    "PATH",
    "HOME",
    "LANG",
    "LC_ALL",
    "TZ",
    "CI",
    "PYTHONPATH",
    "PYTHONHASHSEED",
    "PYTEST_ADDOPTS",
)


def _new_results_dir() -> Path:
    runs = CACHE / "runs"
    runs.mkdir(parents=True, exist_ok=True)
    for old in sorted(runs.iterdir(), key=lambda p: p.stat().st_mtime)[:-8]:  # keep the last few
        shutil.rmtree(old, ignore_errors=True)
    return Path(tempfile.mkdtemp(prefix=time.strftime("%Y%m%d-%H%M%S-"), dir=runs))


def vcan_test_files(also: list[str] | tuple[str, ...] = ()) -> list[str]:
    """Test files under tests/ that mark tests `vcan` (their text says ``mark.vcan``), plus `also`
    (the files of vcan items a host pytest session collected). The guest collects only these:
    importing the whole suite under TCG costs about a minute."""
    found = set(also)
    for path in (PROJECT / "tests").rglob("*.py"):
        if path.name.startswith("test") or path.name.endswith("_test.py"):
            with contextlib.suppress(OSError, UnicodeDecodeError):
                if "mark.vcan" in path.read_text():
                    found.add(str(path))
    return sorted(os.path.relpath(f, PROJECT) for f in found)


def pytest_command(args: list[str], results: Path) -> list[str]:
    """pytest -m vcan in the guest. Without hypothesis's pytest plugin unless a vcan test file uses
    hypothesis: loading it costs about 20 s under TCG (hypothesis itself works without it)."""
    cmd = [
        sys.executable,
        "-m",
        "pytest",
        "-m",
        "vcan",
        "-q",
        "-ra",
        "-p",
        "no:cacheprovider",
        f"--junitxml={results}/junit.xml",
    ]
    files = [PROJECT / a for a in args if a.endswith(".py") and (PROJECT / a).is_file()]
    if files and not any("hypothesis" in f.read_text(errors="replace") for f in files):
        cmd += ["-p", "no:hypothesispytest"]
    return cmd + args


_RUNNING: set[subprocess.Popen] = set()


def run(
    pytest_args: list[str] | tuple[str, ...] = (),
    *,
    cmd: str | None = None,
    image: GuestImage | None = None,
    echo=None,
    timeout: float = TIMEOUT_S,
) -> GuestResult:
    """Boot the guest and run ``pytest -m vcan PYTEST_ARGS`` (or the shell command `cmd`) in the
    project directory; stream the console to `echo` (a callable taking a line) and return."""
    image = image or ensure()
    qemu = ensure_host_tools()
    results = _new_results_dir()
    if cmd is None:
        cmd = shlex.join(pytest_command(list(pytest_args) or vcan_test_files(), results))
    shell = cmd
    env = {k: os.environ[k] for k in _PASS_ENV if k in os.environ}
    env.update(VCAN_GUEST="1", VCAN_RESULTS_DIR=str(results), PYTHONUNBUFFERED="1", TERM="dumb")
    env.setdefault("HOME", "/root")
    (results / "run.conf").write_text(f"RESULTS_PATH={shlex.quote(str(results))}\n")
    (results / "run.sh").write_text(
        "".join(f"export {k}={shlex.quote(v)}\n" for k, v in env.items())
        + f"cd {shlex.quote(str(PROJECT))} || exit 125\n{shell}\n"
    )
    argv = [
        "timeout",
        "--kill-after=10",
        str(int(timeout)),
        qemu,
        "-accel",
        "tcg",
        "-M",
        "pc",
        "-cpu",
        "max",
        "-smp",
        str(CPUS),
        "-m",
        str(MEMORY_MB),
        "-nodefaults",
        "-no-reboot",
        "-display",
        "none",
        "-monitor",
        "none",
        "-serial",
        "stdio",
        "-kernel",
        str(image.kernel),
        "-initrd",
        str(image.initramfs),
        "-append",
        KERNEL_CMDLINE,
        "-fsdev",
        "local,id=hostroot,path=/,security_model=none,readonly=on,multidevs=remap",
        "-device",
        "virtio-9p-pci,fsdev=hostroot,mount_tag=hostroot",
        "-fsdev",
        f"local,id=results,path={results},security_model=none,multidevs=remap",
        "-device",
        "virtio-9p-pci,fsdev=results,mount_tag=results",
        "-device",
        "virtio-rng-pci",
    ]
    (results / "qemu.argv").write_text(shlex.join(argv) + "\n")
    t0 = time.monotonic()
    result = GuestResult(
        exit_code=None, came_up=False, timed_out=False, results_dir=results, release=image.release
    )
    with open(results / "console.log", "w") as console_log:
        proc = subprocess.Popen(
            argv, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.STDOUT
        )
        _RUNNING.add(proc)
        # The `timeout` wrapper is the hard stop; this watchdog also covers a stuck `timeout`.
        watchdog = threading.Timer(timeout + 30, proc.kill)
        watchdog.start()
        try:
            assert proc.stdout is not None
            for raw in proc.stdout:
                line = raw.decode(errors="replace").rstrip("\r\n").replace("\r", "")
                console_log.write(line + "\n")
                console_log.flush()
                result.console.append(line)
                if line.startswith(MARK + " up"):
                    result.came_up = True
                if echo is not None:
                    echo(line)
            rc = proc.wait()
        finally:
            watchdog.cancel()
            _RUNNING.discard(proc)
            if proc.poll() is None:
                proc.kill()
                proc.wait()
    result.seconds = time.monotonic() - t0
    result.timed_out = rc in (124, 137, -9)
    code = results / "exit-code"
    if code.exists() and code.read_text().strip().lstrip("-").isdigit():
        result.exit_code = int(code.read_text())
    return result


def stop_running(grace: float = 10.0) -> int:
    """Stop every guest still booted by this process (a session that ends before it waited for
    its guest): SIGTERM to `timeout`, which passes it to qemu, then SIGKILL. Returns how many
    were stopped."""
    procs = list(_RUNNING)
    for proc in procs:
        with contextlib.suppress(ProcessLookupError):
            proc.terminate()
    for proc in procs:
        try:
            proc.wait(grace)
        except subprocess.TimeoutExpired:
            proc.kill()
    return len(procs)


#: the guest run a host session started in the background (tests/conftest.py), or None
BACKGROUND: concurrent.futures.Future | None = None


def session_guest(live: bool) -> concurrent.futures.Future:
    """The host session's one guest run (every vcan test file, plus those of the vcan items the
    session collected), started in a daemon thread on first call; later calls return the same
    Future (`BACKGROUND`). `live`: echo the guest's console (pytest -s). An exception comes out
    of .result()."""
    global BACKGROUND
    if BACKGROUND is not None:
        return BACKGROUND
    future: concurrent.futures.Future = concurrent.futures.Future()
    also = sorted(set(HOST_VCAN_ITEMS.values()))
    echo = (lambda line: print(line, file=sys.__stdout__, flush=True)) if live else None

    def work() -> None:
        try:
            future.set_result(run(vcan_test_files(also), image=ensure(), echo=echo))
        except BaseException as e:  # noqa: BLE001 - handed to whoever waits on the future
            future.set_exception(e)

    threading.Thread(target=work, name="vcan-guest", daemon=True).start()
    BACKGROUND = future
    return future


def describe_failure(result: GuestResult, tail: int = 40) -> str:
    why = (
        "timed out"
        if result.timed_out
        else "never came up"
        if not result.came_up
        else "reported no exit code"
    )
    lines = "\n".join(result.console[-tail:])
    return (
        f"vcan guest {why} after {result.seconds:.0f}s (console: "
        f"{result.results_dir}/console.log):\n{lines}"
    )


# ----------------------------------------------------------------------------- CLI


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    sub = ap.add_subparsers(dest="action", required=True)
    f = sub.add_parser(
        "fetch", help="install qemu, fetch and cache kernel + busybox, build the initramfs"
    )
    f.add_argument(
        "--refresh", action="store_true", help="re-resolve and re-download the kernel package"
    )
    f.add_argument("--force", action="store_true", help="fetch even when native vcan0 exists")
    r = sub.add_parser(
        "run", help="boot the guest and run pytest -m vcan (extra args go to pytest)"
    )
    r.add_argument("--cmd", help="run this shell command in the guest instead of pytest")
    r.add_argument("--timeout", type=float, default=TIMEOUT_S)
    args, extra = ap.parse_known_args(argv)
    try:
        if args.action == "fetch":
            if native_vcan() and not args.force:
                log("native vcan0 on this host: the vcan tests run here, no guest needed")
                return 0
            t0 = time.monotonic()
            image = ensure(refresh=args.refresh)
            log(
                f"ready: kernel {image.release}, {image.initramfs.name} "
                f"({time.monotonic() - t0:.1f}s)"
            )
            return 0
        if extra and extra[0] == "--":
            extra = extra[1:]
        result = run(extra, cmd=args.cmd, echo=print, timeout=args.timeout)
    except GuestUnavailable as e:
        log(f"unavailable: {e}")
        if in_ci():
            return 1
        log("not in CI: treating as skipped")
        return 0
    if result.exit_code is None:
        log(describe_failure(result, tail=0))
        return 1 if (in_ci() or result.came_up) else 0
    log(
        f"guest exit {result.exit_code} after {result.seconds:.1f}s; results in "
        f"{result.results_dir}"
    )
    return result.exit_code


if __name__ == "__main__":
    sys.exit(main())
