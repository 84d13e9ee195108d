"""Replication of sec. 5.1 / 5.3's slosh numbers: eqs. 20-22 with the paper's ladle, and the two
ratios of 5.3."""

from __future__ import annotations

import math

from bench.replication import Entry, compare, exact, given
from planner.slosh.params import (
    PAPER_B1,
    PAPER_D1,
    PAPER_DF,
    PAPER_LF,
    PAPER_THETA_G,
    PAPER_ZETA_PRINTED,
    WATER_NU,
    cylinder_zeta,
    eq21_zeta,
    paper_params,
)

THETA_A = (1.221, 1.954, 0.139, 0.872)  # the paper's per-segment theta_a (sec. 5.3)
READING = exact("a reading of a printed sign: text")


def entries() -> list[Entry]:
    p = paper_params()
    lever_sin = PAPER_DF * math.sin(PAPER_THETA_G) / PAPER_LF
    lever_cos = PAPER_DF * math.cos(PAPER_THETA_G) / PAPER_LF
    cos_min = min(abs(math.cos(t)) for t in THETA_A) / PAPER_LF
    return [
        compare(
            "eq21.zeta",
            "damping ratio from eq. 21 (d1 = 0.37, nu = 1.0067e-6, B1 = 0.486)",
            PAPER_ZETA_PRINTED,
            eq21_zeta(PAPER_D1, WATER_NU, PAPER_B1),
            "1",
            rel_tol=2e-3,
            pin=exact(),
            note="numerically reproduced, but with d1 a depth in m the right side has unit m: "
            "nu^1/2 (B1/2)^-3/4 g^-1/4 is already dimensionless, so d1 must be a pure coefficient",
        ),
        compare(
            "eq20.omega_n",
            "w_n = sqrt(g / l_f), l_f = 0.04 m",
            None,
            p.omega_n,
            "rad/s",
            pin=exact(),
            note=f"{p.omega_n / (2 * math.pi):.3f} Hz, period {p.period:.4f} s",
        ),
        compare(
            "eq20.damping_per_mass",
            "c_f / m_f = 2 zeta w_n (eq. 20 solved; eq. 19's damping term)",
            None,
            p.damping_per_mass,
            "1/s",
            pin=exact(),
            note="eq. 20 is consistent with eq. 18/19 if c_f is a force per "
            "velocity (N s/m): c_f/(2 m) sqrt(l/g) is then dimensionless",
        ),
        given(
            "eq22.lf_ratio",
            "L_f / l_f taken as 2.5 (sec. 5.2.1), with L_f = 0.1 m, l_f = 0.04 m",
            2.5,
            0.1 / PAPER_LF,
            "1",
            pin=exact(),
            note="three printed numbers, consistent with each other (0.1 / 0.04 = 2.5) and within "
            "eq. 22's 2-3; l_f = 0.04 m is then the pendulum every slosh entry uses. Nothing is "
            "computed: whether 0.04 m fits the ladle is sec5.2.1.l_f_vs_ladle_mode (it does not)",
        ),
        compare(
            "sec5_3.df_sin_thetag_over_lf",
            "D_f sin(theta_g) / l_f as printed (D_f = 0.085, theta_g = -1.919)",
            0.725,
            lever_sin,
            "1",
            rel_tol=1e-2,
            pin=exact(),
            note="the printed 0.725 is |D_f cos(theta_g)| / l_f; with sin (the term eq. 19 keeps) "
            "it is -1.997: the tilt coupling is 2.75x what the paper uses to dismiss it",
        ),
        compare(
            "sec5_3.df_cos_thetag_over_lf",
            "|D_f cos(theta_g)| / l_f (the reading that gives 0.725)",
            0.725,
            abs(lever_cos),
            "1",
            rel_tol=1e-3,
            pin=exact(),
        ),
        compare(
            "sec5_3.cos_thetaa_over_lf_min",
            "min over segments of |cos(theta_a)| / l_f",
            8.565,
            cos_min,
            "1/m",
            rel_tol=1e-3,
            pin=exact(),
            note="at theta_a = 1.221 rad; the signed minimum is -9.347 (theta_a = 1.954). "
            "Its unit is 1/m, the tilt lever's is 1: comparing them says nothing without "
            "the sizes of a_f and eta''",
        ),
        compare(
            "sec5_1.cylinder_zeta",
            "water tank's Stokes-layer damping 0.83 sqrt(nu / (g^1/2 R^3/2))",
            None,
            cylinder_zeta(0.073),
            "1",
            pin=exact(),
            note=f"{cylinder_zeta(0.073) / p.zeta:.1f}x eq. 21's value: fits the paper's remark "
            "that the measured slosh decays while the model's does not",
        ),
        Entry(
            "eq18.vertical_term_sign",
            "sign of the vertical-acceleration term of eq. 18",
            "+ m_f a sin(theta_a) l_f sin(phi)",
            "- m_f a sin(theta_a) l_f sin(phi)",
            "",
            False,
            "z up, theta_a toward +z: an upward acceleration adds to g and stiffens the pendulum; "
            "the printed sign softens it (nonlinear peaks in sec5_3.peak_phi_nonlinear_*)",
            pin=READING,
        ),
        Entry(
            "eq19.tilt_lever_sign",
            "sign of the eta'' term of eq. 19",
            "- D_f sin(theta_g) / l_f",
            "+ D_f sin(theta_g) / l_f",
            "",
            False,
            "a point at D_f, theta_g from the tilt centre moves by D_f eta (-sin theta_g, cos "
            "theta_g); "
            "Fig. 11 (lost) may define eta the other way, so only the magnitude is certain",
            pin=READING,
        ),
        Entry(
            "eq18.damping_on",
            "what eq. 18's damping acts on",
            "absolute rate d(eta + varphi)/dt, times cos",
            "rate relative to the wall, d varphi/dt",
            "",
            False,
            "wall friction resists the liquid's motion relative to the container; equal when the "
            "tilt is 0",
            pin=READING,
        ),
    ]
