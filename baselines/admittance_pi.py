"""Explicit PI force control through the position loop (admittance with integral force feedback).

The classical explicit force law for a position-controlled arm: the force error
moves the position command of the inner loop, proportionally and through its
integral,

    x_c(t) = x_c(0) + k_p e_f(t) + k_i int_0^t e_f dtau,        e_f = f_d - f,

equivalently the first-order admittance (accommodation) law
``x_c' = k_p e_f' + k_i e_f``: the command moves at a speed proportional to the
force error. Pure integral action (k_p = 0) is Volpe & Khosla's "integral force
control", the explicit law their comparison favoured for robustness; the PI
form is the "force control with inner position loop" of Siciliano et al.

In our frame (wall normal +x, the tool presses in +x) a force below f_d
(e_f > 0) moves x_c into the wall, and the action is
``x_dc = x_d - x_c = x_d - x_c(0) - k_p e_f - k_i int e_f``. The law does not use
x_d: it only converts x_c to the env's x_dc. x_c(0) is the tool position of the
first observation (bumpless start: the command starts where the tool is, not at
x_d). Sampled: ``I_n = I_{n-1} + T e_f[n]`` (the current measured error), then
``x_c[n] = x_c(0) + k_p e_f[n] + k_i I_n``.

Steady state (analytic): I constant needs e_f = 0, so f_ss = f_d exactly for any
k_e, x_e, x_d, whenever the loop is stable. On the ideal sampled plant
(f[n+1] = k_e (x_c[n] - x_e)) the error obeys
``z^2 + (a + c - 1) z - a = 0`` with ``a = k_e k_p``, ``c = k_e k_i T``: stable
iff ``0 < c < 2 (1 - a)`` and ``|a| < 1``. The ``default`` preset
(k_p = 2e-6 m/N, k_i = 2.5e-3 m/(N s)) gives a <= 0.2, c <= 0.5 up to
k_e = 1e5 N/m at 500 Hz (margin about 3 on c; stable up to k_e of about 2.2e5)
and a force time constant about T / c: 0.4 s at k_e = 1e3, 4 ms at 1e5. The
loop gain is proportional to k_e: one fixed gain cannot be fast on soft walls
and stable on stiff ones. With a single integrator, a wall receding at constant
speed v leaves e_f,ss = v / k_i (0.8 N at v = 2 mm/s for the default).

References:
- R. Volpe and P. Khosla (1993), "A theoretical and experimental investigation
  of explicit force control strategies for manipulators", IEEE Transactions on
  Automatic Control 38(11): 1634-1650.
- B. Siciliano, L. Sciavicco, L. Villani and G. Oriolo (2009), "Robotics:
  Modelling, Planning and Control", Springer, section 9.4 (force control with
  inner position loop, PI force action).
These two are cited from memory of the literature, not from a text read here;
the law and its properties above are standard and derived in this docstring.

Preset ``default``. ``SEARCH_SPACE`` bounds the tuning search.
"""

from __future__ import annotations

import dataclasses
import math
from typing import ClassVar

import numpy as np

from baselines.controller import Controller, Gains, column
from fti_env.validation import non_negative, positive


@dataclasses.dataclass(frozen=True)
class AdmittancePIGains(Gains):
    k_p_m_per_n: float = 2.0e-6
    k_i_m_per_n_s: float = 2.5e-3

    def __post_init__(self):
        non_negative("gains.k_p_m_per_n", self.k_p_m_per_n)
        positive("gains.k_i_m_per_n_s", self.k_i_m_per_n_s)


class AdmittancePI(Controller):
    name = "admittance_pi"
    GAINS = AdmittancePIGains
    PRESETS = {"default": AdmittancePIGains()}
    SEARCH_SPACE: ClassVar[dict[str, tuple[float, float, str]]] = {
        "k_p_m_per_n": (1.0e-8, 1.0e-4, "log"),
        "k_i_m_per_n_s": (1.0e-5, 1.0e-1, "log"),
    }

    def __init__(self, gains: AdmittancePIGains, num_envs: int = 1):
        super().__init__(gains, num_envs)
        n = self.num_envs
        self.x_c0 = np.full(n, math.nan)  # set from the first observation
        self.integral = np.zeros(n)
        self.x_c = np.full(n, math.nan)

    def _reset_rows(self, ids: np.ndarray) -> None:
        self.x_c0[ids] = self.x_c[ids] = math.nan
        self.integral[ids] = 0.0

    def compute_x_dc(self, ids: np.ndarray, obs: np.ndarray, first: np.ndarray | None) -> np.ndarray:
        g = self.gains
        if first is not None:
            self.x_c0[ids[first]] = column(obs[first], "x_m")
        e_f = column(obs, "e_f_n")
        integral = self.integral[ids] + self.dt_s * e_f
        x_c = self.x_c0[ids] + g.k_p_m_per_n * e_f + g.k_i_m_per_n_s * integral
        self.integral[ids], self.x_c[ids] = integral, x_c
        return column(obs, "x_d_m") - x_c

    def trace_rows(self, ids: np.ndarray) -> dict[str, np.ndarray]:
        return {"x_dc_m": self.x_dc[ids], "x_c_m": self.x_c[ids], "integral_e_f_n_s": self.integral[ids]}
