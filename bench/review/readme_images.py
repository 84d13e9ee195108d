"""Regenerate the README's pictures from fresh runs, so the README never drifts from what the code
draws.

`python -m bench.review.readme_images` (or `make images`): runs water_tank (and pouring, when it
runs), renders each in the headless viewer at its peak slosh / mid-path, reviews the bus log of a
water_tank CAN run beside its simulated run (`bench review`), runs the shipped campaign (`bench
campaign campaigns/water_tank_fill.toml`), and copies the pictures, plots and the campaign's table
into docs/.
"""

from __future__ import annotations

import json
import shutil
import sys
from pathlib import Path

from bench.cli import main as bench
from bench.review.checks import review_run

IMAGES = Path("docs/images")


def _render(run_dir: Path, t: float, name: str) -> None:
    rev = review_run(run_dir, times=[t], views=["3D scene"])
    if rev.failures:
        raise SystemExit(f"{run_dir}: review failed: {rev.failures}")
    shutil.copy(
        next(p for p in rev.pictures if p.name.startswith("window_")), IMAGES / f"{name}_rerun.png"
    )


def main() -> int:
    IMAGES.mkdir(parents=True, exist_ok=True)
    runs = Path("runs")
    if bench(["run", "water_tank", "--out", str(runs)]) != 0:
        return 1
    wt = runs / "water_tank" / "latest"
    s = json.loads((wt / "summary.json").read_text())
    _render(wt, s["peak_slosh_time_s"], "water_tank")
    for png in ("slosh_phi.png", "acceleration.png", "container_tracking.png"):
        shutil.copy(wt / png, IMAGES / f"water_tank_{png}")
    if bench(["run", "pouring", "--out", str(runs)]) == 0:
        po = runs / "pouring" / "latest"
        s = json.loads((po / "summary.json").read_text())
        _render(po, 0.5 * (s.get("motion_start_s", 0.0) + s["arrival_s"]), "pouring")
    if (
        bench(["run", "water_tank", "--driver", "can", "--channel", "virtual", "--out", str(runs)])
        != 0
    ):
        return 1
    log = runs / "water_tank" / "latest" / "bus.log"
    if bench(["review", str(log), "--scenario", "water_tank", "--out", str(runs)]) != 0:
        return 1
    rv = runs / "review_water_tank" / "latest"
    s = json.loads((rv / "summary.json").read_text())
    _render(rv, s["peak_slosh_time_s"], "review_water_tank")
    for png in ("slosh_phi.png", "axes.png"):
        shutil.copy(rv / png, IMAGES / f"review_water_tank_{png}")
    camp = runs / "campaigns"
    if (
        bench(["campaign", "campaigns/water_tank_fill.toml", "--out", str(camp), "--no-progress"])
        != 0
    ):
        return 1
    shutil.copy(camp / "water_tank_fill" / "gates.png", IMAGES / "campaign_water_tank_fill.png")
    shutil.copy(
        camp / "water_tank_fill" / "results.md", Path("docs") / "campaign_water_tank_fill.md"
    )
    print(f"wrote {sorted(p.name for p in IMAGES.iterdir())}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
