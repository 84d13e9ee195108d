"""Steps per second of the liquid plant (goal: negligible against a 1 kHz physics loop, >= 100 000
steps/s).

Run: .venv/bin/python benchmarks/liquid_step.py [n_modes] Two cases: constant g_eff (the
discretisation is reused) and a climbing path whose g_eff changes every step (the exact per-mode
exponentials are recomputed each step, the worst case).
"""

from __future__ import annotations

import sys
import time

from bench.plant.liquid import G0, MultiModeSlosh


def rate(n_modes: int, vary_g: bool, steps: int = 100_000) -> float:
    plant = MultiModeSlosh(n_modes=n_modes)
    f = [0.3, 0.1, G0]
    w, a = (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
    t0 = time.perf_counter()
    for i in range(steps):
        if vary_g:
            f[2] = G0 + 1.0e-3 * (i % 1000)
        plant.step(1e-3, f, w, a)
    return steps / (time.perf_counter() - t0)


def main() -> None:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 3
    print(
        f"n_modes={n}: constant g_eff {rate(n, False):,.0f} steps/s; g_eff varying every step "
        f"{rate(n, True, 20_000):,.0f} steps/s"
    )


if __name__ == "__main__":
    main()
