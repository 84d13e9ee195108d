"""Linear multi-mode sloshing of liquid in an upright cylinder, driven by the container's actual
motion.

Model (potential flow, linearised about the still surface; Ibrahim 2005 ch. 2, Abramson NASA SP-106
ch. 2), per mode m and per family (cos theta driven by f_x, alpha_y; sin theta driven by f_y,
-alpha_x):

    A_m'' + 2 zeta_m w_m A_m' + w_m^2 A_m = -c_m lam_m [ f + lever_m alpha ],    w_m^2 = g_eff lam_m

with lam_m = k_m tanh(k_m h), c_m the Dini coefficients of x (see modes.py), lever_m = h - (2/k_m)
tanh(k_m h/2) (pitching about the bottom centre, from the Stokes-Joukowski potential), g_eff = f_z.
eta = sum A_m psi_m. Static correction (on by default): modes above n_modes respond
quasi-statically, A = -c (f + lever alpha)/g_eff, and their sum is added in closed form (x -
sum_{m<=n} c_m psi_m); a tilted plane is then exact for any n. Update: exact for inputs held over
dt. Each mode is carried as u = A' + (sigma - i w_d) A, u' = s u + F with s = -sigma - i w_d, so u
<- e^{s dt} u + (e^{s dt} - 1)/s F: one complex multiply-add per mode, vectorised. Spin about the
axis (omega_z) does not move an inviscid liquid: the state lives in a yaw-free frame and inputs and
points are turned into it. Omitted (second order): Coriolis and centrifugal terms, f_xy * eta.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike

from bench.plant.liquid.base import G0, LiquidState
from bench.plant.liquid.damping import DAMPING_LAWS, empirical_scale
from bench.plant.liquid.damping import damping_ratio as estimated_damping
from bench.plant.liquid.modes import CylinderModes, need

_POINT_SETS = 32  # point sets whose tables are kept (the bench asks for the same few every sample)


class MultiModeSlosh:
    """The bench's liquid plant: `n_modes` antisymmetric modes in both horizontal directions. SI
    units."""

    def __init__(
        self,
        radius: float = 0.073,
        depth: float = 0.100,
        n_modes: int = 3,
        *,
        nu: float = 1.0e-6,
        density: float = 998.2,
        damping_ratio: float | Sequence[float] | None = None,
        static_correction: bool = True,
        n_tail: int = 64,
        g_rtol: float = 1e-4,
        g_ref: float = G0,
        damping: str = "boundary_layer",
    ) -> None:
        need("nu", nu, nu > 0, "> 0 m^2/s")
        need("density", density, density > 0, "> 0 kg/m^3")
        need("g_rtol", g_rtol, 0 <= g_rtol <= 1e-2, "in [0, 1e-2]")
        need("g_ref", g_ref, g_ref > 0, "> 0 m/s^2")
        if damping not in DAMPING_LAWS:
            raise ValueError(f"damping = {damping!r}: must be one of {', '.join(DAMPING_LAWS)}")
        if not (isinstance(n_tail, int) and 0 <= n_tail <= 10000):
            raise ValueError(f"n_tail = {n_tail!r}: must be an integer in [0, 10000]")
        self.modes = m = CylinderModes.build(radius, depth, n_modes)
        n = m.n
        if damping_ratio is None:
            self._zeta_fixed = None
        else:
            z = np.broadcast_to(np.asarray(damping_ratio, dtype=float), (n,)).copy()
            if not np.all(np.isfinite(z) & (z >= 0) & (z < 1)):
                raise ValueError(
                    f"damping_ratio = {damping_ratio!r}: must be in [0, 1) (per mode or one value)"
                )
            self._zeta_fixed = z
        self.nu, self.density, self.g_rtol, self.g_ref = (
            float(nu),
            float(density),
            float(g_rtol),
            float(g_ref),
        )
        self.static_correction = bool(static_correction)
        full = CylinderModes.build(radius, depth, n + n_tail)
        t = slice(n, n + n_tail)
        self._tail = full
        self._tail_slice = t
        # quasi-static amplitude of a tail mode per unit alpha/g_eff beyond the -c (f + h alpha)
        # part
        self._d_tail = (2.0 * full.c[t] / full.k[t]) * np.tanh(0.5 * full.k[t] * m.depth)
        self._chi = (2.0 * m.c / m.k) * np.tanh(
            m.k * m.depth
        )  # bottom value of the Stokes-Joukowski potential
        self._chi_tail = (2.0 * full.c[t] / full.k[t]) * np.tanh(full.k[t] * m.depth)
        self._plane_rest_centre = 1.0 - m.centre_slope_of_plane()
        self._tail_centre = float(np.sum(self._d_tail * full.k[t]) / 2.0)
        self._b = np.vstack([-m.c * m.lam, -m.c * m.lam * m.lever])  # forcing per unit (f, alpha)
        # estimated damping: zeta w = C_m sqrt(w) + 2 nu k^2, i.e. damping.py's formula with w
        # factored out
        one = (
            estimated_damping(m.xi, m.radius, m.depth, np.ones(n), self.nu) - 2.0 * self.nu * m.k**2
        )
        self._sigma_c, self._sigma_b = one, 2.0 * self.nu * m.k**2
        self.damping = damping
        if (
            damping == "empirical"
        ):  # Stephens et al.'s mode-1 value at standard gravity, one factor on every mode
            scale = empirical_scale(
                float(m.xi[0]), m.radius, m.depth, float(m.omega(G0)[0]), self.nu, G0
            )
            self._sigma_c, self._sigma_b = scale * self._sigma_c, scale * self._sigma_b
        self._inp = np.zeros((2, 2))
        self._points: dict[tuple, tuple] = {}
        self._z = np.zeros(2 * n + 4)
        self.reset()

    # --- discretisation ---------------------------------------------------------------------------
    def _coefficients(self, g: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(w, zeta, sigma = zeta w) at g_eff. The estimate's sigma = C_m sqrt(w) + 2 nu k^2 is
        precomputed."""
        w = np.sqrt(g * self.modes.lam)
        if self._zeta_fixed is not None:
            return w, self._zeta_fixed, self._zeta_fixed * w
        sigma = self._sigma_c * np.sqrt(w) + self._sigma_b
        return w, sigma / w, sigma

    def _retune(self, g: float, dt: float | None) -> None:
        """New g_eff and/or dt: re-express the state for the new (sigma, w_d), recompute e^{s
        dt}. A new dt at the same g_eff takes the step's exponentials from a per-g cache (a bench
        cycle split at a sensor instant alternates between a few fixed dt)."""
        if self._wd is not None and dt is not None and g == self._g:
            cached = self._disc.get(dt)
            if cached is None:
                cached = self._disc[dt] = self._discretise(dt)
            self._e, self._gb = cached
            self._dt = dt
            return
        w, zeta, sigma = self._coefficients(g)
        wd2 = w * w - sigma * sigma
        if wd2.min() <= 0.0:
            bad = int(np.argmax(wd2 <= 0.0)) + 1
            raise ValueError(
                f"n_modes = {self.modes.n}: mode {bad} has damping ratio {zeta[bad - 1]:.3g} at "
                f"g_eff = {g} m/s^2, must be < 1 (such modes are mm-scale capillary waves); use "
                "fewer modes or pass damping_ratio"
            )
        wd = np.sqrt(wd2)
        s = -sigma - 1j * wd  # the mode's eigenvalue; u = A' - conj(s) A
        if (
            self._wd is not None
        ):  # keep A = -Im u / w_d and A': u' = Re u + (sigma' - sigma - i w_d') A
            self._u = self._u.real + (self._u.imag / self._wd) * (s.conjugate() + self._sigma)
        self._g, self._w, self._zeta, self._sigma, self._wd, self._dt = g, w, zeta, sigma, wd, dt
        self._s = s
        self._disc: dict[float, tuple[np.ndarray, np.ndarray]] = {}
        if dt is not None:
            self._e, self._gb = self._disc[dt] = self._discretise(dt)

    def _discretise(self, dt: float) -> tuple[np.ndarray, np.ndarray]:
        """e^{s dt} and its zero-order-hold input matrix (2, n): per unit f and per unit alpha."""
        e = np.exp(self._s * dt)
        return e, ((e - 1.0) / self._s) * self._b

    # --- LiquidModel ------------------------------------------------------------------------------
    def reset(self) -> None:
        self._u = np.zeros((2, self.modes.n), dtype=complex)
        self._wd = self._sigma = None
        self._retune(self.g_ref, None)
        self._t, self._yaw = 0.0, 0.0
        self._f = (0.0, 0.0, self.g_ref)  # held inputs, yaw-free frame
        self._a = (0.0, 0.0)

    def step(
        self, dt: float, specific_force: ArrayLike, omega: ArrayLike, alpha: ArrayLike
    ) -> None:
        fx, fy, fz = specific_force
        ax, ay, _ = alpha
        wz = omega[2]
        if not (dt > 0.0 and math.isfinite(dt)):
            raise ValueError(f"dt = {dt!r}: must be in (0, inf) s")
        if not math.isfinite(fx + fy + fz + ax + ay + wz):
            raise ValueError(
                f"specific_force {specific_force!r}, alpha {alpha!r}, omega {omega!r}: must be "
                "finite"
            )
        if not fz > 0.0:
            raise ValueError(
                f"specific_force[2] = g_eff = {fz!r}: must be > 0 m/s^2 (liquid resting on the "
                "bottom)"
            )
        if abs(fz - self._g) > self.g_rtol * self._g:
            self._retune(float(fz), float(dt))
        elif dt != self._dt:
            self._retune(self._g, float(dt))
        if wz != 0.0 or self._yaw != 0.0:
            mid = self._yaw + 0.5 * wz * dt
            c, s = math.cos(mid), math.sin(mid)
            fx, fy, ax, ay = c * fx - s * fy, s * fx + c * fy, c * ax - s * ay, s * ax + c * ay
            self._yaw += wz * dt
        inp = self._inp
        inp[0, 0], inp[0, 1], inp[1, 0], inp[1, 1] = fx, ay, fy, -ax
        self._u *= self._e
        self._u += inp @ self._gb
        self._f, self._a = (float(fx), float(fy), float(fz)), (float(ay), float(-ax))
        self._t += dt

    def _point_set(self, points_xy: ArrayLike) -> tuple:
        """The tables of a point set (`_tables`), validated and built once: the bench asks for
        the same few sets (sensors, plane-fit nodes, surface grid) every sample."""
        p = np.asarray(points_xy, dtype=float)
        key = (p.shape, p.tobytes())
        hit = self._points.get(key)
        if hit is None:
            hit = self._tables(p)
            if len(self._points) < _POINT_SETS:
                self._points[key] = hit
        return hit

    def _free_points(
        self, points_xy: ArrayLike
    ) -> tuple[np.ndarray, np.ndarray, tuple, tuple[int, ...]]:
        """Points turned into the yaw-free frame, and their tables. The radius is taken BEFORE
        turning: it does not change with yaw, so a fixed point set is tabulated once and then
        only turned by the current yaw."""
        x, y, tables, shape, _ = self._point_set(points_xy)
        if self._yaw != 0.0:
            c, s = math.cos(self._yaw), math.sin(self._yaw)
            x, y = c * x - s * y, s * x + c * y
        return x, y, tables, shape

    def _tables(self, p: np.ndarray) -> tuple:
        """Validated (x, y); per point the radial table g (P, n), the static-correction weights
        rest = 1 - g.c and tail = tail radial . d_tail, the tail's radial table (P, n_tail); and
        the elevation as two linear maps of the state z = [A_cos, A_sin, alpha/g_eff, q/g_eff]:
        eta = cos(yaw) K1 z + sin(yaw) K2 z (the points turned into the yaw-free frame, written
        out)."""
        if p.shape[-1:] != (2,) or not np.all(np.isfinite(p)):
            raise ValueError(f"points_xy has shape {p.shape}: must be finite, shape (..., 2) in m")
        flat = p.reshape(-1, 2)
        r = np.hypot(flat[:, 0], flat[:, 1])
        if np.any(r > self.modes.radius * (1 + 1e-12)):
            raise ValueError(
                f"points_xy: must lie within the inner radius {self.modes.radius} m of the axis"
            )
        g = self.modes.radial(r)
        gt = self._tail_radial(r)
        rest, tail = 1.0 - g @ self.modes.c, gt @ self._d_tail
        x, y = flat[:, 0].copy(), flat[:, 1].copy()
        X, Y = x[:, None], y[:, None]
        k1 = np.hstack(
            [
                g * X,
                g * Y,
                (tail * x)[:, None],
                (tail * y)[:, None],
                -(rest * x)[:, None],
                -(rest * y)[:, None],
            ]
        )
        k2 = np.hstack(
            [
                -g * Y,
                g * X,
                -(tail * y)[:, None],
                (tail * x)[:, None],
                (rest * y)[:, None],
                -(rest * x)[:, None],
            ]
        )
        return x, y, (g, rest, tail, gt), p.shape[:-1], (k1, k2)

    def _fam(self) -> tuple[np.ndarray, np.ndarray]:
        """Per family: q = f + h alpha and alpha, yaw-free frame."""
        a = np.array(self._a)
        return np.array(self._f[:2]) + self.modes.depth * a, a

    def _elevation_state(self) -> np.ndarray:
        """z of `_tables`: the modal amplitudes, then the static correction's inputs over g_eff
        (or zeros)."""
        z = self._z
        n = self.modes.n
        z[: 2 * n] = (-self._u.imag / self._wd).ravel()
        if self.static_correction:
            a0, a1 = self._a
            fz, h = self._f[2], self.modes.depth
            z[2 * n :] = (a0 / fz, a1 / fz, (self._f[0] + h * a0) / fz, (self._f[1] + h * a1) / fz)
        return z

    def elevation(self, points_xy: ArrayLike) -> np.ndarray:
        _, _, _, shape, (k1, k2) = self._point_set(points_xy)
        z = self._elevation_state()
        eta = k1 @ z
        if self._yaw != 0.0:
            eta = math.cos(self._yaw) * eta + math.sin(self._yaw) * (k2 @ z)
        return eta.reshape(shape)

    def surface_state(self) -> tuple[float, np.ndarray]:
        """(yaw, z): what `elevation` reads of the present state, kept for `elevations`."""
        return self._yaw, self._elevation_state().copy()

    def elevations(self, points_xy: ArrayLike, yaw: np.ndarray, z: np.ndarray) -> np.ndarray:
        """`elevation` at many kept states at once (`surface_state` per row: yaw (N,), z
        (N, .)): one product instead of one per sample (a plan's spill check)."""
        _, _, _, shape, (k1, k2) = self._point_set(points_xy)
        eta = z @ k1.T
        if np.any(yaw != 0.0):
            eta = np.cos(yaw)[:, None] * eta + np.sin(yaw)[:, None] * (z @ k2.T)
        return eta.reshape((len(z), *shape))

    def _tail_radial(self, r: np.ndarray) -> np.ndarray:
        return self._tail.radial(r)[:, self._tail_slice]

    def surface_slope(self) -> tuple[float, float]:
        s0, s1 = (-0.5 * (self._u.imag / self._wd) @ self.modes.k).tolist()  # 0.5 A.k per family
        if self.static_correction:
            (f0, f1, fz), (a0, a1), h = self._f, self._a, self.modes.depth
            rc, tc = self._plane_rest_centre, self._tail_centre
            s0 += (-(f0 + h * a0) * rc + a0 * tc) / fz
            s1 += (-(f1 + h * a1) * rc + a1 * tc) / fz
        c, sn = math.cos(self._yaw), math.sin(self._yaw)
        return c * s0 + sn * s1, -sn * s0 + c * s1

    def bottom_pressure(self, points_xy: ArrayLike) -> np.ndarray:
        """Gauge pressure (Pa) on the inner bottom: rho [g_eff h + sum sech_m (g A_m + c_m q) psi_m
        - f.x - alpha chi].

        A mode's dynamic pressure decays with depth as cosh(k z)/cosh(k h): a bottom pressure sensor
        sees free sloshing of mode 1 attenuated by sech(k_1 h) (0.160 for R = 0.073 m, h = 0.10 m);
        quasi-static tilt fully.
        """
        x, y, (g, _, _, gt), shape = self._free_points(points_xy)
        m = self.modes
        q, a = self._fam()
        modal = (self._g * self.amplitudes + np.outer(q, m.c)) * m.sech  # (2, n)
        coef = g @ modal.T - np.outer(g @ self._chi, a)  # (P, 2)
        f = np.array(self._f[:2])
        if self.static_correction:
            coef += np.outer(gt @ (self._tail.sech[self._tail_slice] * self._d_tail), a)
            coef -= np.outer(gt @ self._chi_tail, a) + f[None, :]
        else:
            coef -= np.outer(g @ m.c, f)
        p = self._f[2] * m.depth + coef[:, 0] * x + coef[:, 1] * y
        return (self.density * p).reshape(shape)

    @property
    def state(self) -> LiquidState:
        sx, sy = self.surface_slope()
        return LiquidState(
            self._t,
            self._f[2],
            sx,
            sy,
            self.energy(),
            self._yaw,
            np.stack([self.amplitudes, self.rates]),
        )

    # --- extras -----------------------------------------------------------------------------------
    @property
    def amplitudes(self) -> np.ndarray:
        """A_m (m), shape (2, n): (cos, sin) family x mode, yaw-free frame."""
        return -self._u.imag / self._wd

    @property
    def rates(self) -> np.ndarray:
        """dA_m/dt (m/s), shape (2, n)."""
        return self._u.real - self._sigma * self.amplitudes

    def set_modal_state(self, amplitudes: ArrayLike, rates: ArrayLike) -> None:
        """Start from given modal amplitudes and rates, shape (2, n) (free-decay experiments)."""
        a, v = np.asarray(amplitudes, dtype=float), np.asarray(rates, dtype=float)
        if (
            a.shape != (2, self.modes.n)
            or v.shape != a.shape
            or not np.all(np.isfinite(a) & np.isfinite(v))
        ):
            raise ValueError(
                f"amplitudes/rates shapes {a.shape}/{v.shape}: must be finite, (2, {self.modes.n})"
            )
        self._u = v + (self._sigma - 1j * self._wd) * a

    def energy(self) -> float:
        """Sloshing energy (J): sum rho N_m / (2 lam_m) (A'^2 + w_m^2 A^2); exact for a container
        at rest."""
        m = self.modes
        a, v = self.amplitudes, self.rates
        return float(np.sum(self.density * m.norm / (2.0 * m.lam) * (v**2 + self._w**2 * a**2)))

    @property
    def time(self) -> float:
        return self._t

    @property
    def omegas(self) -> np.ndarray:
        """Natural frequencies (rad/s) at the g_eff of the last step."""
        return self._w.copy()

    @property
    def damping_ratios(self) -> np.ndarray:
        return self._zeta.copy()
