"""The singular sets of the model and of the paper's eq. 7 over the workspace grid: where, how much,
how they differ.

"Zero cells" are grid cells whose eight corners do not share one sign (the zero set passes through
them); "fraction in band" is the share of grid points whose normalised margin is below the band.
Both are reported for the model (robots/upu/singularity.py) and for eq. 7 under each reading of its
undefined n.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import numpy as np

from robots.upu.geometry import GEOMETRY, WORKSPACE, UpuGeometry
from robots.upu.kinematics import actuation_jacobian
from robots.upu.paper_eq7 import (
    eq7_determinant,
    eq7_factors,
    eq8_i_squared,
    paper_efg,
    paper_efg_margin,
    psi_of_pose,
)
from robots.upu.singularity import (
    DEFAULT_BAND,
    actuation_sine,
    constraint_sine,
    singularity_function,
    singularity_margin,
)

READINGS = {"f": GEOMETRY.f, "m": GEOMETRY.m, "K": GEOMETRY.K}


def workspace_grid(n: int = 100, ws=WORKSPACE) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """ox, oz, gamma on an n x n x n grid over the workspace (ij indexing), SI."""
    axes = [np.linspace(*ws[k], n) for k in ("ox", "oz", "gamma")]
    return tuple(np.meshgrid(*axes, indexing="ij"))  # type: ignore[return-value]


def sign_change_cells(values: np.ndarray) -> np.ndarray:
    """Cells of a 3-D grid whose corners do not all share one strict sign, shape (n-1, n-1, n-1)."""
    s = np.sign(values)
    corners = [
        s[i : s.shape[0] - 1 + i, j : s.shape[1] - 1 + j, k : s.shape[2] - 1 + k]
        for i in (0, 1)
        for j in (0, 1)
        for k in (0, 1)
    ]
    st = np.stack(corners)
    return ~(np.all(st > 0, axis=0) | np.all(st < 0, axis=0))


def _stats(values: np.ndarray, margin: np.ndarray, band: float) -> dict[str, Any]:
    zc = sign_change_cells(values)
    return {
        "zero_cells": int(zc.sum()),
        "zero_cell_fraction": float(zc.mean()),
        "fraction_in_band": float(np.mean(margin < band)),
        "min_margin": float(margin.min()),
        "max_margin": float(margin.max()),
    }


def oy_sign_flips(ox: np.ndarray, oz: np.ndarray, gamma: np.ndarray) -> int:
    """Grid points where sign(det J) at oy = +-50 mm differs from oy = 0: the set does not depend
    on oy."""
    dets = [
        np.linalg.det(actuation_jacobian(np.stack([ox, np.full_like(ox, oy), oz, gamma], axis=-1)))
        for oy in (WORKSPACE.oy.lo, 0.0, WORKSPACE.oy.hi)
    ]
    return int(
        np.sum((np.sign(dets[0]) != np.sign(dets[1])) | (np.sign(dets[2]) != np.sign(dets[1])))
    )


def structural_det(geo: UpuGeometry = GEOMETRY) -> float:
    """max |det J| over a coarse grid with m set equal to M: the paper's structural singularity."""
    ox, oz, g = workspace_grid(7)
    flat = replace(geo, m=geo.M, g=geo.K)
    q = np.stack([ox, np.zeros_like(ox), oz, g], axis=-1)
    return float(np.max(np.abs(np.linalg.det(actuation_jacobian(q, flat)))))


def survey(n: int = 60, band: float = DEFAULT_BAND) -> dict[str, Any]:
    """Everything the replication report and `bench singular` print about the singular sets, SI."""
    ox, oz, g = workspace_grid(n)
    s_act, s_con = actuation_sine(ox, oz, g), constraint_sine(ox, oz, g)
    model = _stats(singularity_function(ox, oz, g), singularity_margin(ox, oz, g), band)
    model["actuation"] = _stats(s_act, np.abs(s_act), band)
    model["constraint"] = _stats(s_con, np.abs(s_con), band)
    paper: dict[str, Any] = {}
    for name, nval in READINGS.items():
        E, F, G, H = eq7_factors(ox, oz, g, nval)
        st = _stats(paper_efg(ox, oz, g, nval), paper_efg_margin(ox, oz, g, nval), band)
        st.update(
            {
                "n": nval,
                "E_range": [float(E.min()), float(E.max())],
                "F_range": [float(F.min()), float(F.max())],
                "G_range": [float(G.min()), float(G.max())],
                "H_min": float(H.min()),
                "eq8_real_fraction": float(np.mean(eq8_i_squared(ox, oz, nval) >= 0)),
                "E_zero_cells": int(sign_change_cells(E).sum()),
                "F_zero_cells": int(sign_change_cells(F).sum()),
                "G_zero_cells": int(sign_change_cells(G).sum()),
            }
        )
        paper[name] = st
    psi = psi_of_pose(ox, oz, g)
    q0 = np.stack([ox, np.zeros_like(ox), oz, g], axis=-1)
    det_model = np.linalg.det(actuation_jacobian(q0))
    det_paper = eq7_determinant(ox, oz, g, psi)
    return {
        "grid": n,
        "band": band,
        "workspace_si": {k: list(WORKSPACE[k]) for k in WORKSPACE.fields},
        "model": model,
        "paper_eq7": paper,
        "n_reading": "f",
        "eq7_with_pose_psi_over_model_det": [
            float((det_paper / det_model).min()),
            float((det_paper / det_model).max()),
        ],
        "psi_range_rad": [float(psi.min()), float(psi.max())],
        "oy_sign_flips": oy_sign_flips(*workspace_grid(max(n // 3, 5))),
        "structural_det_m_equals_M": structural_det(),
    }
