"""A folder of CiA 402 drive files (EDS/DCF, e.g. public ones from vendors and CANopen stacks) run
through the bench as a user would: the survey, `bench run water_tank` and `bench run pouring` over
`virtual` with drives built from each file, and fuzzed variants of each file. Prints one table row
per file (modes, the exit code of each command, the gates that failed) and counts tracebacks, which
must be 0.

    .venv/bin/python benchmarks/drive_files.py FOLDER [--fuzz N] [--json OUT]

The files are the user's: nothing is copied into the repository.
"""

from __future__ import annotations

import argparse
import json
import random
import re
import subprocess
import sys
import tempfile
from pathlib import Path

BENCH = [sys.executable, "-m", "bench"]


def bench(*args: str, timeout: float = 300.0) -> tuple[int, str, str]:
    p = subprocess.run(
        [*BENCH, *args], capture_output=True, text=True, timeout=timeout, check=False
    )
    return p.returncode, p.stdout, p.stderr


def fuzzed(text: str, rng: random.Random) -> str:
    """One mutation of a drive file: a section dropped, a key dropped, or a value replaced by
    text, a number out of range or nothing."""
    sections = re.findall(r"^\[([^\]]+)\]", text, flags=re.M)
    kind = rng.choice(("drop_section", "drop_key", "bad_value", "truncate"))
    if kind == "truncate":
        return text[: rng.randrange(len(text))]
    name = rng.choice(sections)
    if kind == "drop_section":
        return re.sub(
            rf"^\[{re.escape(name)}\]\r?\n(?:[^\[\r\n][^\n]*\n|\r?\n)*", "", text, flags=re.M
        )
    body = re.search(rf"^\[{re.escape(name)}\]\r?\n((?:[^\[\r\n][^\n]*\n)*)", text, flags=re.M)
    keys = re.findall(r"^([A-Za-z0-9_]+)=", body.group(1), flags=re.M) if body else []
    if not keys:
        return text
    key = rng.choice(keys)
    pattern = rf"(^\[{re.escape(name)}\]\r?\n(?:[^\[\r\n][^\n]*\n)*?){key}=[^\r\n]*"
    if kind == "drop_key":
        return re.sub(pattern, r"\g<1>", text, count=1, flags=re.M)
    value = rng.choice(("", "abc", "0x1FFFFFFFFF", "-1", "$NODEID+", "0x"))
    return re.sub(pattern, rf"\g<1>{key}={value}", text, count=1, flags=re.M)


def note_traceback(out: dict, what: str, stderr: str, variant: str | None = None) -> None:
    """Count a traceback and keep its text (and the fuzzed file that raised it) to reproduce."""
    if "Traceback" in stderr:
        out["tracebacks"] += 1
        out.setdefault("traceback_texts", []).append(
            {"command": what, "stderr": stderr[-3000:], "variant": variant}
        )


def row(path: Path, fuzz: int, rng: random.Random) -> dict:
    from drivers.can.files.eds import EdsError, file_modes, load_eds

    out: dict = {"file": path.name, "tracebacks": 0}
    try:
        od = load_eds(path, 1, simulated=True)
        out["modes"] = [m.name for m in file_modes(od)]
    except EdsError as exc:
        out["modes"] = []
        out["refused"] = str(exc).split(": ", 1)[1]
    for name, args in (
        (
            "survey",
            ["drives", "--survey", "--channel", "virtual", "--scenario", "water_tank"],
        ),
        ("water_tank", ["run", "water_tank", "--driver", "can", "--channel", "virtual"]),
        ("pouring", ["run", "pouring", "--driver", "can", "--channel", "virtual"]),
    ):
        with tempfile.TemporaryDirectory() as tmp:
            extra = ["--out", tmp, "--no-plots", "--quiet"] if args[0] == "run" else []
            code, stdout, stderr = bench(*args, "--eds", str(path), *extra)
            note_traceback(out, name, stderr)
            out[name] = code
            runs = list(Path(tmp).glob("*/*/summary.json"))
            if runs:
                s = json.loads(runs[0].read_text())
                out[f"{name}_mode"] = s.get("dry_run", {}).get("position_mode", {}).get("mode")
                out[f"{name}_notes"] = len(s.get("drive_file_notes", []))
                out[f"{name}_failed"] = [
                    g["gate"] for g in s["verdict"]["gates"] if not g["passed"]
                ]
            elif code:
                out[f"{name}_error"] = (stderr.strip().splitlines() or [""])[-1][:300]
    text = path.read_text(errors="replace")
    codes: dict[int, int] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(fuzz):
            variant = Path(tmp) / f"fuzz{k}{path.suffix}"
            variant.write_text(fuzzed(text, rng))
            code, _, stderr = bench(
                "run",
                "water_tank",
                "--driver",
                "can",
                "--channel",
                "virtual",
                "--eds",
                str(variant),
                "--out",
                str(Path(tmp) / "runs"),
                "--no-plots",
                "--quiet",
            )
            note_traceback(out, f"fuzz {k}", stderr, variant.read_text(errors="replace"))
            codes[code] = codes.get(code, 0) + 1
    out["fuzz_exit_codes"] = codes
    return out


def shown(r: dict, name: str) -> str:
    """One command's cell: its exit code, the mode a run streamed in, the gates that failed."""
    code = r[name]
    if name == "survey":
        return str(code)
    mode = r.get(f"{name}_mode")
    failed = r.get(f"{name}_failed") or []
    return f"{code}" + (f" ({mode})" if mode else "") + (f" {','.join(failed)}" if failed else "")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("folder", type=Path)
    ap.add_argument("--fuzz", type=int, default=10, help="fuzzed variants per file")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--json", type=Path, default=None)
    args = ap.parse_args()
    files = sorted(
        p for p in args.folder.iterdir() if p.suffix.lower() in (".eds", ".dcf") and p.is_file()
    )
    rng = random.Random(args.seed)
    rows = [row(p, args.fuzz, rng) for p in files]
    print("| file | modes | survey | water_tank | pouring | fuzzed exits | tracebacks |")
    print("|---|---|---|---|---|---|---|")
    for r in rows:
        print(
            f"| {r['file']} | {','.join(r['modes']) or '-'} | {shown(r, 'survey')} | "
            f"{shown(r, 'water_tank')} | {shown(r, 'pouring')} | {r['fuzz_exit_codes']} | "
            f"{r['tracebacks']} |"
        )
    if args.json:
        args.json.write_text(json.dumps(rows, indent=2) + "\n")
    return 1 if any(r["tracebacks"] for r in rows) else 0


if __name__ == "__main__":
    raise SystemExit(main())
