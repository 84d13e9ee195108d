"""The free oscillation after arrival, as an experimenter reads it off a level trace: its frequency
and decay.

Frequency from the mean time between successive zero crossings of the same sign (a whole period
each); decay from the logarithmic decrement of successive same-sign peaks, zeta = delta / sqrt(4
pi^2 + delta^2). Both need at least two whole periods; otherwise they are None with the reason.
"""

from __future__ import annotations

import numpy as np


def residual_oscillation(t: np.ndarray, phi: np.ndarray, after: float) -> dict:
    keep = np.asarray(t) > after
    t, x = np.asarray(t, float)[keep], np.asarray(phi, float)[keep]
    out = {
        "window_s": [float(t[0]), float(t[-1])] if len(t) else None,
        "frequency_hz": None,
        "zeta": None,
        "periods": 0,
        "note": None,
    }
    if len(t) < 8:
        return out | {"note": "fewer than 8 samples after arrival"}
    x = x - x.mean()
    up = np.flatnonzero((x[:-1] < 0) & (x[1:] >= 0))
    if len(up) < 3:
        return out | {"note": f"{max(len(up) - 1, 0)} whole periods after arrival; 2 are needed"}
    # the crossing instant by linear interpolation between the two samples around it
    tc = t[up] - x[up] * (t[up + 1] - t[up]) / (x[up + 1] - x[up])
    period = float(np.mean(np.diff(tc)))
    peaks = [float(np.max(x[a:b])) for a, b in zip(up[:-1], up[1:], strict=True)]
    out |= {"frequency_hz": 1.0 / period, "periods": len(peaks)}
    if min(peaks) > 0:
        delta = (
            float(np.mean(np.log(np.array(peaks[:-1]) / np.array(peaks[1:]))))
            if len(peaks) > 1
            else None
        )
        if delta is not None:
            out["zeta"] = delta / float(np.sqrt(4 * np.pi**2 + delta**2))
    if out["zeta"] is None:
        out["note"] = "one whole period only: no decrement"
    return out
