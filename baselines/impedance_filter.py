"""The target-impedance filter m x_dc'' + b x_dc' + k x_dc = w, sampled exactly, for N rows at once.

With the input w held constant over a control period T (zero-order hold) the
update ``[x, v]_{n+1} = Phi [x, v]_n + Gamma w_n`` is the exact solution of the
continuous filter between samples (``Phi = expm(A T)``: in closed form for
k = 0, the case of the variable-stiffness laws whose gains may change at every
decision, else computed with scipy; :func:`zoh_matrices`, once per gain set and
period). This is the deliberate discretization of every impedance law here: the
filter itself adds no error, so any instability of a sampled loop is the loop's,
not an integrator artefact. ``"euler"`` (semi-implicit Euler: ``v += T (w - k x
- b v) / m; x += T v``) is available for comparison; it is unstable on its own
once ``b T / m >= 2``.

:class:`ImpedanceFilter` holds N filters (one per episode of a law), each row
with its own m, b, k and T; its methods take ``ids`` (an index array of rows)
and one value per row. A row's numbers never depend on the other rows.
"""

from __future__ import annotations

import functools
import math

import numpy as np
from scipy.linalg import expm

from fti_env.validation import choice

DISCRETIZATIONS = ("zoh", "euler")


@functools.lru_cache(maxsize=4096)
def zoh_matrices(m_kg: float, b_n_s_per_m: float, k_n_per_m: float, dt_s: float) -> tuple[np.ndarray, np.ndarray]:
    """(Phi, Gamma) of one exact period T = dt_s of m x'' + b x' + k x = w with w held (read-only arrays)."""
    if k_n_per_m == 0.0:
        # closed form of expm for m x'' + b x' = w (k = 0, the variable-stiffness laws): with
        # a = b / m and q = 1 - exp(-a T): v+ = v (1 - q) + w q / b, x+ = x + v q / a + w (T - q / a) / b
        a = b_n_s_per_m / m_kg
        q = -np.expm1(-a * dt_s)
        phi = np.array([[1.0, q / a], [0.0, 1.0 - q]])
        gamma = np.array([(dt_s - q / a) / b_n_s_per_m, q / b_n_s_per_m])
    else:
        aug = np.zeros((3, 3))
        aug[:2, :2] = [[0.0, 1.0], [-k_n_per_m / m_kg, -b_n_s_per_m / m_kg]]
        aug[1, 2] = 1.0 / m_kg
        e = expm(aug * dt_s)
        phi, gamma = e[:2, :2].copy(), e[:2, 2].copy()
    phi.flags.writeable = gamma.flags.writeable = False
    return phi, gamma


class ImpedanceFilter:
    """``num_rows`` filters m x'' + b x' + k x = w; state ``x``, ``v`` (m, m/s), one entry per row."""

    def __init__(self, num_rows: int, discretization: str = "zoh"):
        n = num_rows
        self.discretization = choice("discretization", discretization, DISCRETIZATIONS)
        self.state = np.zeros((n, 2))  # each row's [x, v]
        self.m, self.b, self.k, self.dt = (np.full(n, math.nan) for _ in range(4))
        # each row's ZOH coefficients as [Phi00, Phi10 | Phi01, Phi11 | Gamma0, Gamma1]: the columns of Phi and
        # Gamma, so that [x, v]+ = Phi[:, 0] x + Phi[:, 1] v + Gamma w is three products of row pairs
        self.zoh = np.full((n, 6), math.nan)

    @property
    def x(self) -> np.ndarray:
        return self.state[:, 0]

    @property
    def v(self) -> np.ndarray:
        return self.state[:, 1]

    def set_params(self, ids: np.ndarray, m_kg, b_n_s_per_m, k_n_per_m, dt_s: float) -> None:
        """Rows ``ids`` take m, b, k (one value, or one per row) and the period dt_s; their state is kept."""
        shape = np.zeros(len(ids))
        m, b, k = (np.asarray(v, np.float64) + shape for v in (m_kg, b_n_s_per_m, k_n_per_m))
        self.m[ids], self.b[ids], self.k[ids], self.dt[ids] = m, b, k, dt_s
        if self.discretization == "zoh":
            for i, m_i, b_i, k_i in zip(np.asarray(ids).tolist(), m.tolist(), b.tolist(), k.tolist()):
                phi, gamma = zoh_matrices(m_i, b_i, k_i, float(dt_s))
                self.zoh[i] = *phi[:, 0], *phi[:, 1], *gamma

    def reset(self, ids: np.ndarray, x_m, v_m_per_s=0.0) -> None:
        self.state[ids, 0], self.state[ids, 1] = x_m, v_m_per_s

    def step(self, ids: np.ndarray, w_n: np.ndarray) -> np.ndarray:
        """Advance rows ``ids`` one period with their inputs w (N) held; returns their new x (m)."""
        s = self.state[ids]
        if self.discretization == "zoh":
            c = self.zoh[ids]
            s = c[:, 0:2] * s[:, 0:1] + c[:, 2:4] * s[:, 1:2] + c[:, 4:6] * w_n[:, None]
        else:
            x, v = s[:, 0], s[:, 1]
            s[:, 1] = v + self.dt[ids] * (w_n - self.k[ids] * x - self.b[ids] * v) / self.m[ids]
            s[:, 0] = x + self.dt[ids] * s[:, 1]
        self.state[ids] = s
        return s[:, 0]

    def step_damped(self, ids: np.ndarray, w_n: np.ndarray, b_n_s_per_m: np.ndarray) -> np.ndarray:
        """Advance rows ``ids`` (stiffness 0) one period with this period's damping b (one per row, of either
        sign) in place of their own: ZOH by :func:`damped_step`, or one semi-implicit Euler step. Their new x."""
        s, m, dt = self.state[ids], self.m[ids], self.dt[ids]
        x, v = s[:, 0], s[:, 1]
        if self.discretization == "zoh":
            s[:, 0], s[:, 1] = damped_step(x, v, w_n, m, b_n_s_per_m, dt)
        else:
            s[:, 1] = v + dt * (w_n - b_n_s_per_m * v) / m
            s[:, 0] = x + dt * s[:, 1]
        self.state[ids] = s
        return s[:, 0]


def damped_step(x_m: np.ndarray, v_m_per_s: np.ndarray, w_n: np.ndarray, m_kg: np.ndarray,
                b_n_s_per_m: np.ndarray, dt_s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """One exact (ZOH) period of m x'' + b x' = w with this period's b, of either sign, for each row: (x, v).

    For the laws whose damping changes at every decision (Duan et al.): with a = b/m and
    q = 1 - exp(-a T), v+ = v (1 - q) + w q / b and x+ = x + v q / a + w (T - q / a) / b; a
    negative b grows the state by exp(|a| T) within the period. |a T| < 1e-9 uses the b = 0
    limit (x+ = x + v T + w T^2 / (2 m), v+ = v + w T / m); -a T > 700 (exp overflows: the state
    leaves any range the env accepts) gives inf of the sign of v (of w where v = 0).
    """
    x, v, w, m, b, dt = x_m, v_m_per_s, w_n, m_kg, b_n_s_per_m, dt_s
    a = b / m
    a_dt = a * dt
    with np.errstate(all="ignore"):  # the general formula divides by b = 0, where the limit takes over
        q = -np.expm1(-a_dt)
        x_new = x + v * q / a + w * (dt - q / a) / b
        v_new = v * (1.0 - q) + w * q / b
    small, big = np.abs(a_dt) < 1e-9, -a_dt > 700.0
    if np.count_nonzero(small):  # any row (count_nonzero costs less than any() on a few rows)
        x_new = np.where(small, x + v * dt + w * dt * dt / (2.0 * m), x_new)
        v_new = np.where(small, v + w * dt / m, v_new)
    if np.count_nonzero(big):
        inf = np.copysign(math.inf, np.where(v == 0.0, w, v))
        x_new, v_new = np.where(big, inf, x_new), np.where(big, inf, v_new)
    return x_new, v_new
