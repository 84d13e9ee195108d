"""What a campaign's worker runs per point: an ordinary `bench run` (its own folder, .rrd,
summary, verdict) in this process, which keeps its imports from one run to the next. Never
raises: a run that fails or raises is a row with its reason."""

from __future__ import annotations

import argparse
import contextlib
import functools
import io
import time
import traceback


@functools.cache
def _parser() -> argparse.ArgumentParser:
    """`bench run`'s parser, built once per worker process (~2 ms a point otherwise), with the
    modules a run imports first loaded outside the run's stderr capture: PyBullet's banner is
    silenced on the process's real stderr (`robots.physics.pybullet.quiet`), which a
    `redirect_stderr` hides from it."""
    import robots.physics.pybullet.quiet  # noqa: F401
    from bench.cli import build_parser

    return build_parser(["run"])


def run_point(argv: list[str], out_root: str, plots: bool, keep: str = "all") -> dict:
    """`bench run ARGV --out OUT_ROOT --quiet` as a row: status (pass | fail | error), exit code,
    every gate's measured value, limit and verdict, run folder, wall and loop time, the seeds the
    scenario used."""
    from bench.cli import CliError
    from bench.cli.cmd_run import Say, execute
    from scenarios import ScenarioError

    t0 = time.perf_counter()
    err = io.StringIO()
    try:
        args = _parser().parse_args(
            [
                "run",
                *argv,
                "--out",
                out_root,
                "--quiet",
                *([] if plots else ["--no-plots"]),
                # keep = failed: a passing point writes no recording (the Keeper would prune it)
                *(["--keep-files", "failed"] if keep == "failed" else []),
            ]
        )
        with contextlib.redirect_stderr(err):  # the run's one-line reasons: into the row
            code, s, run_dir = execute(args, Say(args))
    except (CliError, ScenarioError) as exc:
        return {"status": "error", "reason": str(exc), "wall_s": time.perf_counter() - t0}
    except SystemExit as exc:  # argparse: an option that cannot apply
        return {
            "status": "error",
            "reason": f"bench run refused the arguments (exit {exc.code})",
            "wall_s": time.perf_counter() - t0,
        }
    except Exception as exc:  # noqa: BLE001 - a campaign keeps going; the row carries the traceback's last line
        last = traceback.format_exception_only(type(exc), exc)[-1].strip()
        return {"status": "error", "reason": last, "wall_s": time.perf_counter() - t0}
    if s is None:
        return {
            "status": "error",
            "reason": f"stopped before the motion (exit {code})",
            "exit_code": code,
            "wall_s": time.perf_counter() - t0,
        }
    gates = {
        g["gate"]: {
            "value": g.get("measured"),
            "limit": g.get("limit"),
            "unit": g.get("unit"),
            "margin": g.get("margin"),
            "passed": g["passed"],
        }
        for g in s["verdict"]["gates"]
    }
    return {
        "status": "pass" if code == 0 else "fail",
        "exit_code": code,
        "reason": err.getvalue().strip().splitlines()[-1]
        if code and err.getvalue().strip()
        else None,
        "run": str(run_dir),
        "wall_s": time.perf_counter() - t0,
        "loop_s": s["loop_wall_time_s"],
        "sim_time_s": s["duration_s"],
        "gates": gates,
        "faults": s["faults"],
        "planned_motion_s": s.get("planned_motion_s"),
    }
