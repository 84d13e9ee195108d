"""The timing comparison of one [path] scenario at the paper's or the robot's envelope (the UR5e's
a_max along the path, `bench.rigs.arm.envelope`).

    python benchmarks/timing_envelope.py [scenario] [--envelope paper|robot]
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import scenarios  # noqa: E402
from bench.rigs.arm.envelope import scenario_envelope  # noqa: E402
from planner.studies.timing import ENVELOPES, StudyConfig, comparison, table_markdown  # noqa: E402


def main(argv: Sequence[str] | None = None) -> int:
    """The table at one envelope, printed and written to
    runs/<scenario>/plan-timing/table_<envelope>.md (the bench CLI writes the paper one as
    table.md)."""
    ap = argparse.ArgumentParser(description=main.__doc__)
    ap.add_argument("scenario", nargs="?", default="water_tank")
    ap.add_argument("--envelope", choices=ENVELOPES, default="robot")
    args = ap.parse_args(argv)
    sc = scenarios.load(args.scenario)
    robot = scenario_envelope(sc) if args.envelope == "robot" else None
    cfg = StudyConfig.from_scenario(sc, envelope=args.envelope, robot=robot)
    rows = comparison(cfg)
    by = {r.name: r for r in rows}
    ours = by["ours (min-time)"].duration
    text = table_markdown(rows, cfg) + (
        f"\nours / paper-piecewise (searched) = {ours / by['paper-piecewise'].duration:.3f}, ours "
        f"/ stated = {ours / by['paper-piecewise (stated accelerations)'].duration:.3f}, ours / "
        f"ruckig+zv = {ours / by['ruckig+zv'].duration:.3f}\n"
    )
    out = Path(f"runs/{sc.name}/plan-timing")
    out.mkdir(parents=True, exist_ok=True)
    (out / f"table_{args.envelope}.md").write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
