"""Replication of the paper's sec. 1.2 and 2 (4-UPU mobility and singularity, eq. 7 and 8)
against the model."""

from __future__ import annotations

import numpy as np
from scipy import ndimage

from bench.replication import Entry, Pin, compare, count, exact
from robots.upu.geometry import WORKSPACE
from robots.upu.kinematics import leg_vectors
from robots.upu.paper_eq7 import eq7_factors, paper_efg_margin
from robots.upu.screws import free_twists
from robots.upu.singularity import DEFAULT_BAND, singularity_margin
from robots.upu.survey import READINGS, survey, workspace_grid

GRID = exact("closed forms evaluated on the fixed 60^3 grid: rounding only")
ZERO = Pin(abs=1e-12, basis="zero up to rounding")


def split_regions(in_band: np.ndarray) -> tuple[float, float]:
    """(fraction of the grid in components that run through the whole workspace, fraction in the
    other ones).

    Sec. 2: "a part of the singular regions ... runs through the whole workspace ... the other parts
    ... about 10 %". A connected component (26-neighbour) runs through it when, for every (ox, oz)
    of the grid, it holds some gamma: a plane of deflection gamma_s(ox, oz) across the whole XZ
    workspace.
    """
    labels, n = ndimage.label(in_band, structure=np.ones((3, 3, 3)))
    through = np.zeros_like(in_band)
    for k in range(1, n + 1):
        comp = labels == k
        if comp.any(axis=2).all():
            through |= comp
    return float(through.mean()), float((in_band & ~through).mean())


def gamma_readings(n: int = 30) -> dict[str, float]:
    """How far eq. 7's E, F sit from leg 3's XZ components (c - C, from the model's IK) under two
    readings of gamma: the platform's rotation from level R_y(gamma) (ours), and the text's
    'angle between the moving platform abcd and the plane ABab', which is beta = 90 deg - gamma -
    alpha with alpha = atan2(ox, -oz)."""
    ox, oz, g = workspace_grid(n)
    leg3 = leg_vectors(np.stack([ox, np.zeros_like(ox), oz, g], axis=-1))[..., 2, :]
    beta = np.pi / 2 - g - np.arctan2(ox, -oz)
    out = {}
    for name, gam in (("rotation", g), ("literal", beta)):
        E, F, _, _ = eq7_factors(ox, oz, gam)
        out[name] = float(max(np.max(np.abs(F - leg3[..., 0])), np.max(np.abs(E - leg3[..., 2]))))
    out["beta_min"], out["beta_max"] = float(np.degrees(beta.min())), float(np.degrees(beta.max()))
    return out


def entries() -> list[Entry]:
    s = survey(60)
    band = s["band"]
    pf, pk, pm = s["paper_eq7"]["f"], s["paper_eq7"]["K"], s["paper_eq7"]["m"]
    model = s["model"]
    lo, hi = s["eq7_with_pose_psi_over_model_det"]
    dof = free_twists(WORKSPACE.centre).shape[-1]
    ox, oz, g = workspace_grid(60)
    through_model, other_model = split_regions(singularity_margin(ox, oz, g) < DEFAULT_BAND)
    through_k, other_k = split_regions(paper_efg_margin(ox, oz, g, READINGS["K"]) < DEFAULT_BAND)
    gr = gamma_readings()
    grid = (
        f"60^3 grid over the workspace (ox, oz, gamma; oy = 0); band {band} on the normalised "
        "margin"
    )
    return [
        compare(
            "sec1.mobility_dof",
            "platform DOF from the legs' constraint-wrench rank (3T1R)",
            4,
            dof,
            "",
            abs_tol=0,
            pin=count(),
            note="twists reciprocal to the 4 constraint couples at the workspace centre",
        ),
        Entry(
            "eq7.n_reading",
            "reading of the undefined symbol n in eq. 7",
            None,
            "f (oc = 0.365 m)",
            "",
            None,
            "only n = f makes E, F the Z, X components of legs 3-4 and H = E^2 + F^2 their "
            "squared XZ length; m (ob) and K (DC) lie along y/Y and cannot multiply cos/sin of a "
            "rotation about y",
            pin=exact("a reading: text"),
        ),
        compare(
            "eq7.zeros_in_workspace",
            "grid cells where E*F*G (n = f) changes sign",
            None,
            pf["zero_cells"],
            "cells",
            pin=count(),
            note=f"{grid}; E in [{pf['E_range'][0]:.3f}, {pf['E_range'][1]:.3f}] m, F in "
            f"[{pf['F_range'][0]:.3f}, {pf['F_range'][1]:.3f}] m, G in [{pf['G_range'][0]:.3f}, "
            f"{pf['G_range'][1]:.3f}] m: none vanishes, although Fig. 3-4 show singular regions",
        ),
        compare(
            "eq7.singular_fraction",
            "workspace fraction within the band of E*F*G = 0 (n = f)",
            None,
            pf["fraction_in_band"],
            "",
            pin=GRID,
            note=f"{grid}; min normalised factor {pf['min_margin']:.3f}",
        ),
        compare(
            "eq7.singular_fraction_if_n_is_m",
            "same, reading n = m",
            None,
            pm["fraction_in_band"],
            "",
            pin=GRID,
            note=f"{pm['zero_cells']} sign-change cells",
        ),
        compare(
            "eq7.singular_fraction_if_n_is_k",
            "same, reading n = K (K = 2M is our choice)",
            None,
            pk["fraction_in_band"],
            "",
            pin=GRID,
            note=f"{pk['zero_cells']} sign-change cells (E: {pk['E_zero_cells']}, F: "
            f"{pk['F_zero_cells']}); "
            "not a geometric reading: shown only because it is the one that makes eq. 7 vanish",
        ),
        compare(
            "eq7.pose_psi_collapse",
            "eq. 7 with Psi = angle of plane CDdc at the pose, over model det J",
            None,
            0.5 * (lo + hi),
            "",
            pin=GRID,
            note=f"range [{lo:.15f}, {hi:.15f}]; csc(Psi) sec(Psi) E F / H = -1, so E, F cancel "
            "and eq. 7 is -det J = 2 f (M - m) G / (d1 d2 d3) (sign: our theta41 convention)",
        ),
        compare(
            "eq7.psi_range",
            "range of Psi over the workspace (never 0 or 90 deg)",
            None,
            float(np.degrees(s["psi_range_rad"][1] - s["psi_range_rad"][0])),
            "deg",
            pin=GRID,
            note=f"Psi from {np.degrees(s['psi_range_rad'][0]):.1f} to "
            f"{np.degrees(s['psi_range_rad'][1]):.1f} deg: a pose variable, not the constant eq. "
            "7 assumes",
        ),
        compare(
            "eq7.structural_m_equals_m",
            "max |det J| with m = M (structural singularity)",
            0.0,
            s["structural_det_m_equals_M"],
            "1/m^2",
            abs_tol=1e-12,
            pin=ZERO,
            note="det J is proportional to (M - m), as eq. 7 says",
        ),
        compare(
            "eq8.gamma_h_real",
            "workspace fraction where I of eq. 8 is real (n = f)",
            0.0,
            pf["eq8_real_fraction"],
            "",
            abs_tol=0.0,
            pin=GRID,
            note="paper: 'I has no solution in the real number domain'; H = E^2 + F^2 >= "
            f"{pf['H_min']:.4f} m^2 in the workspace (H = 0 needs (N + ox)^2 + oz^2 = n^2 exactly)",
        ),
        compare(
            "sec2.oy_independence",
            "grid points where sign(det J) changes between oy = 0 and +-50 mm",
            0,
            s["oy_sign_flips"],
            "points",
            abs_tol=0,
            pin=count(),
            note="paper: singular regions have no correlation with Y; det J depends on oy only "
            "through d1 d2 d3 > 0",
        ),
        compare(
            "sec2.model_zeros_in_workspace",
            "grid cells where the model's singularity function changes "
            "sign (actuation or constraint)",
            None,
            model["zero_cells"],
            "cells",
            pin=count(),
            note=f"{grid}; actuation margin >= {model['actuation']['min_margin']:.3f}, constraint "
            f"margin >= {model['constraint']['min_margin']:.3f}",
        ),
        compare(
            "sec2.model_min_margin",
            "minimum normalised margin of the model over the workspace",
            None,
            model["min_margin"],
            "",
            pin=GRID,
            note="sine of the governing angle; 0 on the singular set",
        ),
        compare(
            "sec2.singular_fraction_other_regions",
            "workspace fraction of the singular regions other than "
            "those running through the whole workspace (model; paper ~10 %)",
            0.10,
            other_model,
            "",
            abs_tol=0.05,
            pin=GRID,
            note=f"model, {grid}; in-band components whose XZ projection covers the whole XZ "
            f"workspace are the 'part that runs through' (fraction {through_model:.4f}), the rest "
            "is 'other parts'. The model has no singular region in the workspace at all (in band "
            f"{model['fraction_in_band']:.4f}), so both parts are 0. Eq. 7 read n = K (the only "
            f"reading that vanishes here): through {through_k:.4f}, other {other_k:.4f} of its "
            f"{pk['fraction_in_band']:.4f} in band",
        ),
        compare(
            "sec2.singular_fraction_other_regions_if_n_is_k",
            "same split, eq. 7 read n = K",
            0.10,
            other_k,
            "",
            abs_tol=0.05,
            pin=GRID,
            note="not a geometric reading (see eq7.singular_fraction_if_n_is_k)",
        ),
        Entry(
            "sec1_2.gamma_reading",
            "what gamma is",
            "the angle between the moving platform abcd and the plane ABab",
            "the platform's rotation about y from level, R_y(gamma); 0 when abcd is parallel to "
            "ABCD",
            "",
            None,
            f"eq. 7's E, F are leg 3's Z, X components (c - C from the IK) to {gr['rotation']:.1e} "
            f"m with gamma as the rotation, and miss them by up to {gr['literal']:.3f} m with "
            "gamma as the text's angle beta = 90 deg - gamma - atan2(ox, -oz) (90 deg at the "
            "initial assembly, where ABab is vertical and abcd level). The literal angle spans "
            f"{gr['beta_min']:.1f}..{gr['beta_max']:.1f} deg over the workspace, not the printed "
            "-28..62 deg; G = ox sin(gamma) + oz cos(gamma) is (ox, oz) along the normal of a "
            "platform rotated by gamma. So E, F, G and the workspace support the rotation "
            "reading; the text's plane ABab must be read as the fixed platform ABCD (or the angle "
            "measured from the normal of ABab)",
            pin=exact("a reading: text; its numbers are the two entries below"),
        ),
        compare(
            "sec1_2.gamma_as_rotation_leg3_error",
            "max |eq. 7 (E, F) - leg 3 (Z, X)|, gamma = R_y rotation",
            None,
            gr["rotation"],
            "m",
            pin=ZERO,
            note="30^3 grid over the workspace, n = f",
        ),
        compare(
            "sec1_2.gamma_literal_leg3_error",
            "max |eq. 7 (E, F) - leg 3 (Z, X)|, gamma = angle(abcd, ABab)",
            None,
            gr["literal"],
            "m",
            pin=GRID,
            note="30^3 grid over the workspace, n = f",
        ),
    ]
