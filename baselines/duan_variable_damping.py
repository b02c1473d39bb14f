"""Duan et al. (2018): adaptive variable-damping impedance control for force tracking.

Zero target stiffness along the force direction, as in Jung, Hsia & Bonitz
(2004), but the adaptive term enters as a change of the damping *inside the
impedance filter*,

    f_e - f_d = m e'' + (b + Delta_b(t)) e',
    Delta_b(t) = b Phi(t) / (e'(t) + eps),
    Phi(t) = Phi(t - T) + sigma (f_e(t - T) - f_d(t - T)) / b,

with e the compliant position relative to the estimated environment location,
sigma the update rate, T the sampling period and eps a small constant against
division by zero. Source: the restatement, with a MATLAB re-implementation, in
the public notes on the companion Chinese paper by Gan, Duan & Dai
(``Excurrybang/adaptive_admittance``, ``adaptiveAdmittance/Admittance+I/note.md``
and ``adaptive_plane.m``); the RAS 2018 text itself was not available here, so
these equations come from a secondary source, not from the paper.

The sign. Those notes use e = x_c - x_e and f_e = k_e (x_e - x_c) (the tool
presses toward -x) and report that the published ``b + Delta_b`` has to be
``b - Delta_b`` for their simulation to converge. Mapped to our frame (wall
normal +x, the tool presses in +x, e_f = f_d - f, e = x_dc = x_d - x_c, so their
e' is our x_dc' and their f_e - f_d is our -e_f), their corrected law is, with
Phi_ours = -Phi_theirs,

    m x_dc'' + (b + Delta_b) x_dc' = f - f_d,
    Delta_b[n] = b Phi[n] / (v[n] + eps sgn v[n]),   v[n] = x_dc'(t_n) (the filter state),
    Phi[n] = Phi[n-1] + sigma e_f[n-1] / b,          Phi[0] = 0,

and stability agrees with them: for |v| >> eps, Delta_b v = b Phi and the loop on
a spring wall has characteristic polynomial m s^3 + b s^2 + k_e s + sigma k_e / T
(stable iff sigma < b T / m); the published sign gives -sigma k_e / T, unstable
for every sigma > 0.

The damping is varied inside the filter, as published: each period the filter
m x'' + b_n x' = w_n, w_n = f_n - f_d, is advanced exactly (zero-order hold,
:meth:`baselines.impedance_filter.ImpedanceFilter.step_damped`; ``discretization: euler`` takes
one semi-implicit Euler step instead) with its damping b_n = b +
Delta_b[n] held over the period, of either sign. Within the period the damping
force is b_n x_dc'(t), not the held product b Phi of Jung et al.: the two laws
agree only to first order in T where |v| >> eps, and differ wherever the
velocity changes within a period or is comparable with eps. Where Delta_b is
large and negative (|v| near eps, Phi of the opposite sign to v) the held negative
damping grows the filter state by exp(|b_n| T / m) within one period: on the
ideal plant with eps = 1e-6 m/s this diverges on a 1e3 N/m wall where Jung's law
converges (``tests/test_peers.py``); a larger eps bounds |Delta_b| by b |Phi| / eps.
The filter starts at x_dc = x_d - x (first observation), at rest (bumpless).

Steady state (analytic): x_dc' = 0 and Phi constant need e_f = 0 (the filter at
rest has w = f - f_d = 0): f_ss = f_d for any k_e, x_e, x_d, where the loop
converges. On a wall receding at constant speed v_e: x_dc' = -v_e, e_f = 0, so
the filter needs (b + Delta_b) v_e = 0, i.e. the damping vanishes, Delta_b = -b,
and Phi_ss = v_e + eps (Jung's law: Phi_ss = v_e). The variable damping itself,
b + Delta_b, is reported as ``b_t``.

Reference: J. Duan, Y. Gan, M. Chen and X. Dai (2018), "Adaptive variable
impedance control for dynamic contact force tracking in uncertain environment",
Robotics and Autonomous Systems 102: 54-65. Authors, title and journal as
listed by the re-implementation above (its README) and by a GitHub issue thread
naming the paper (``xuhuairuogu/V-REP-Simulation-Projects`` issue 3); volume and
pages are not confirmed by a source read here.

Preset ``default`` (m, b, sigma, eps) = (1, 400, 0.005, 1e-2 m/s): Jung's
default (m, b, eta) with eps large enough that the held damping stays bounded
(|Delta_b| <= b |Phi| / eps) on the ideal plant's soft to stiff walls (1e3 .. 1e5 N/m)
and across a stiffness switch; with 1e-3 the loop settles 100 times slower after it. ``SEARCH_SPACE`` bounds the tuning search.
"""

from __future__ import annotations

import dataclasses
from typing import ClassVar

import numpy as np

from baselines.controller import Controller, Gains, column
from baselines.impedance_filter import DISCRETIZATIONS, ImpedanceFilter
from fti_env.validation import choice, non_negative, positive


@dataclasses.dataclass(frozen=True)
class DuanVariableDampingGains(Gains):
    m_kg: float = 1.0
    b_n_s_per_m: float = 400.0
    sigma: float = 0.005
    eps_m_per_s: float = 1.0e-2
    discretization: str = "zoh"

    def __post_init__(self):
        positive("gains.m_kg", self.m_kg)
        positive("gains.b_n_s_per_m", self.b_n_s_per_m)
        non_negative("gains.sigma", self.sigma)
        positive("gains.eps_m_per_s", self.eps_m_per_s)
        choice("gains.discretization", self.discretization, DISCRETIZATIONS)


class DuanVariableDamping(Controller):
    name = "duan_variable_damping"
    GAINS = DuanVariableDampingGains
    PRESETS = {"default": DuanVariableDampingGains()}
    SEARCH_SPACE: ClassVar[dict[str, tuple[float, float, str]]] = {
        "m_kg": (0.01, 10.0, "log"),
        "b_n_s_per_m": (50.0, 1.0e4, "log"),
        "sigma": (0.0, 0.5, "linear"),
        "eps_m_per_s": (1.0e-6, 1.0e-1, "log"),
    }

    def __init__(self, gains: DuanVariableDampingGains, num_envs: int = 1):
        super().__init__(gains, num_envs)
        n = self.num_envs
        self.filter = ImpedanceFilter(n, gains.discretization)
        self.phi_m_per_s = np.zeros(n)  # the adaptive term Phi
        self.e_f_prev = np.zeros(n)
        self.b_t = np.full(n, gains.b_n_s_per_m)  # the damping held inside the filter over the last period

    def _reset_rows(self, ids: np.ndarray) -> None:
        g = self.gains
        self.filter.reset(ids, 0.0, 0.0)
        self.filter.set_params(ids, g.m_kg, g.b_n_s_per_m, 0.0, self.dt_s)
        self.phi_m_per_s[ids] = self.e_f_prev[ids] = 0.0
        self.b_t[ids] = g.b_n_s_per_m

    def compute_x_dc(self, ids: np.ndarray, obs: np.ndarray, first: np.ndarray | None) -> np.ndarray:
        g = self.gains
        e_f = column(obs, "e_f_n")
        self._start_filter_at_tool(ids, obs, first)
        phi, v = self.phi_m_per_s[ids], self.filter.v[ids]
        phi_next = phi + g.sigma * self.e_f_prev[ids] / g.b_n_s_per_m  # Phi(t) = Phi(t-T) + sigma e_f(t-T) / b
        phi = phi_next if first is None else np.where(first, phi, phi_next)
        b_t = g.b_n_s_per_m + g.b_n_s_per_m * phi / (v + np.copysign(g.eps_m_per_s, v))
        self.phi_m_per_s[ids], self.e_f_prev[ids], self.b_t[ids] = phi, e_f, b_t
        return self.filter.step_damped(ids, -e_f, b_t)

    def trace_rows(self, ids: np.ndarray) -> dict[str, np.ndarray]:
        return {"x_dc_m": self.x_dc[ids], "phi_m_per_s": self.phi_m_per_s[ids], "b_t_n_s_per_m": self.b_t[ids]}
