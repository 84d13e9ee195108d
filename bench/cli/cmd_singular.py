"""`bench singular`: singularity maps of the 4-UPU mechanism (model and paper's eq. 7)."""

from __future__ import annotations

import argparse
from pathlib import Path

from bench.cli.paths import output_folder


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--out", type=output_folder(), default="runs/singular", help="output folder")
    p.add_argument(
        "--grid", type=int, default=60, help="grid points per axis of (ox, oz, gamma) (default 60)"
    )
    p.add_argument(
        "--band",
        type=float,
        default=None,
        help="safety band on the normalised margin (default robots.upu.singularity.DEFAULT_BAND)",
    )


def run(args: argparse.Namespace) -> int:
    from bench.cli import CliError
    from bench.rigs.upu.singular_maps import write_maps
    from robots.upu.singularity import DEFAULT_BAND

    band = DEFAULT_BAND if args.band is None else args.band
    if not 0.0 < band <= 1.0:
        raise CliError(f"--band {band}: must be in (0, 1]")
    if not 3 <= args.grid <= 400:
        raise CliError(f"--grid {args.grid}: must be in [3, 400]")
    out = Path(args.out)
    s = write_maps(out, args.grid, band)
    m, p = s["model"], s["paper_eq7"]["f"]
    print(
        f"model: {m['zero_cells']} sign-change cells, {100 * m['fraction_in_band']:.2f} % within "
        f"band {band}, min margin {m['min_margin']:.3f}"
    )
    print(
        f"paper eq. 7 (n = f): {p['zero_cells']} sign-change cells, "
        f"{100 * p['fraction_in_band']:.2f} % within band, min margin {p['min_margin']:.3f}"
    )
    print(f"wrote {', '.join(s['files'])} and summary.json under {out}")
    return 0
