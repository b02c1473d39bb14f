"""The target-impedance filter m x_dc'' + b x_dc' + k x_dc = w, sampled exactly.

With the input w held constant over a control period T (zero-order hold) the
update ``[x, v]_{n+1} = Phi [x, v]_n + Gamma w_n`` is the exact solution of the
continuous filter between samples (``Phi = expm(A T)``: in closed form for
k = 0, the case of the variable-stiffness laws whose gains may change at every
decision, else computed with scipy once per episode). This is the deliberate discretization of every impedance
law here: the filter itself adds no error, so any instability of a sampled
loop is the loop's, not an integrator artefact. ``"euler"`` (semi-implicit
Euler: ``v += T (w - k x - b v) / m; x += T v``) is available for comparison;
it is unstable on its own once ``b T / m >= 2``.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.linalg import expm

from fti_env.validation import choice

DISCRETIZATIONS = ("zoh", "euler")


class ImpedanceFilter:
    def __init__(self, m_kg: float, b_n_s_per_m: float, k_n_per_m: float, dt_s: float,
                 discretization: str = "zoh"):
        self.m, self.b, self.k, self.dt = m_kg, b_n_s_per_m, k_n_per_m, dt_s
        self.discretization = choice("discretization", discretization, DISCRETIZATIONS)
        if k_n_per_m == 0.0:
            # closed form of expm for m x'' + b x' = w (k = 0, the variable-stiffness laws): with
            # a = b / m and q = 1 - exp(-a T): v+ = v (1 - q) + w q / b, x+ = x + v q / a + w (T - q / a) / b
            a = b_n_s_per_m / m_kg
            q = -np.expm1(-a * dt_s)
            self.phi = np.array([[1.0, q / a], [0.0, 1.0 - q]])
            self.gamma = np.array([(dt_s - q / a) / b_n_s_per_m, q / b_n_s_per_m])
        else:
            a = np.array([[0.0, 1.0], [-k_n_per_m / m_kg, -b_n_s_per_m / m_kg]])
            aug = np.zeros((3, 3))
            aug[:2, :2] = a
            aug[1, 2] = 1.0 / m_kg
            e = expm(aug * dt_s)
            self.phi = e[:2, :2].copy()
            self.gamma = e[:2, 2].copy()
        self.x = 0.0
        self.v = 0.0

    def reset(self, x: float = 0.0, v: float = 0.0) -> None:
        self.x, self.v = x, v

    def step(self, w: float) -> float:
        """Advance one period with input w (N) held; returns the new x_dc (m)."""
        if self.discretization == "zoh":
            p, g = self.phi, self.gamma
            x = p[0, 0] * self.x + p[0, 1] * self.v + g[0] * w
            self.v = p[1, 0] * self.x + p[1, 1] * self.v + g[1] * w
            self.x = x
        else:
            self.v += self.dt * (w - self.k * self.x - self.b * self.v) / self.m
            self.x += self.dt * self.v
        return self.x


def damped_step(x_m: float, v_m_per_s: float, w_n: float, m_kg: float, b_n_s_per_m: float,
                dt_s: float) -> tuple[float, float]:
    """One exact (ZOH) period of m x'' + b x' = w with this period's b, of either sign: the new (x, v).

    For the laws whose damping changes at every decision (Duan et al.): with a = b/m and
    q = 1 - exp(-a T), v+ = v (1 - q) + w q / b and x+ = x + v q / a + w (T - q / a) / b; a
    negative b grows the state by exp(|a| T) within the period. |a T| < 1e-9 uses the b = 0
    limit (x+ = x + v T + w T^2 / (2 m), v+ = v + w T / m).
    """
    a = b_n_s_per_m / m_kg
    if abs(a * dt_s) < 1e-9:
        return x_m + v_m_per_s * dt_s + w_n * dt_s * dt_s / (2.0 * m_kg), v_m_per_s + w_n * dt_s / m_kg
    if -a * dt_s > 700.0:  # exp overflows: the state leaves any range the env accepts
        return math.copysign(math.inf, v_m_per_s or w_n), math.copysign(math.inf, v_m_per_s or w_n)
    q = -math.expm1(-a * dt_s)
    return (x_m + v_m_per_s * q / a + w_n * (dt_s - q / a) / b_n_s_per_m,
            v_m_per_s * (1.0 - q) + w_n * q / b_n_s_per_m)
