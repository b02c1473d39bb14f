"""Jung, Hsia & Bonitz (2004): force-tracking impedance control with zero stiffness and an adaptive term.

The idea of the paper: along the force direction set the target stiffness to
zero and take the (unknown) environment location as the reference, so that the
impedance, driven by the force error, has no spring to balance against: a
constant force error cannot persist (integral action). An adaptive term Phi,
updated once per sampling period from the previous force error,

    Phi(t) = Phi(t - T) + eta (f_d(t - T) - f(t - T)) / b,

compensates the unknown motion of the environment (Phi is in m/s), and enters
the impedance next to the velocity: ``m e'' + b (e' + Phi) = force term``.

In our frame (wall normal +x, the tool presses in +x, e_f = f_d - f), with
e = x_dc = x_d - x_c (x_d stands in for the unknown x_e: with zero stiffness only
e' and e'' enter, so the offset x_d - x_e never matters), the law implemented is

    m x_dc'' + b (x_dc' + Phi) = f - f_d,
    Phi[n] = Phi[n-1] + eta e_f[n-1] / b,        Phi[0] = 0.

The sign of Phi is fixed by stability, not only by convention: on a spring wall
f = k_e (x_d - x_dc - x_e) the closed loop (continuous time, Phi' ~ eta e_f / (b T))
has characteristic polynomial ``m s^3 + b s^2 + k_e s + eta k_e / T`` (Routh:
stable iff eta < b T / m); the opposite sign of Phi makes the constant
coefficient negative, unstable for every eta > 0. The paper's own sign
convention for e (x_e - x or x - x_e) could not be read here; this is the
orientation that makes its update law (as stated above) stabilizing. The filter
is sampled exactly (zero-order hold of ``w = f - f_d - b Phi``,
:mod:`baselines.impedance_filter`), with stiffness 0. Its state starts at
x_dc = x_d - x (first observation), at rest: the command starts at the tool
(bumpless), since without a spring the filter has no preferred position.

Steady state (analytic): x_dc' = 0 and Phi constant need e_f = 0 and then
Phi = 0: f_ss = f_d exactly for any k_e, x_e, x_d (flat wall; a wall receding at
constant speed v along +x gives Phi_ss = v, still e_f = 0, where a PI law keeps
an error v / k_i). Phi integrates e_f, so Phi_ss = 0 also means the time
integral of e_f vanishes (a type-2 loop: an undershoot is paid back by an
overshoot). Sampled: the zero-stiffness loop has gain about k_e T / b per step,
so b must grow with the stiffest wall; the ``default`` preset
(m, b, eta) = (1, 400, 0.005) has k_e T / b = 0.5 at k_e = 1e5 N/m and 500 Hz,
and its sampled loop on the ideal plant is stable (spectral radius < 1) up to
k_e of about 4.7e5. Its force time constant is about b / k_e (0.4 s at 1e3),
Phi's own pole about 1 - eta per period (eta / T = 2.5 1/s); on a soft wall the
second integrator costs an overshoot (65 N for f_d = 50 N at k_e = 1e3 on the
ideal plant). The exact sampled loop is stable for eta < b T / (m + b T) (0.44
for the default) at k_e = 1e3 .. 1e4 (0.40 at 1e5); the same bound appears, as
1 / U_limit with U_limit = (m + b T) / (b T), in the public re-implementation
notes of a later variable-damping law (``Excurrybang/adaptive_admittance``,
``adaptiveAdmittance/DAHI/note.md``, Cao et al.).

Reference: S. Jung, T. C. Hsia and R. G. Bonitz (2004), "Force tracking
impedance control of robot manipulators under unknown environment", IEEE
Transactions on Control Systems Technology 12(3): 474-483. The paper's text was
not available here. What is confirmed: its idea, from the Lee & Buss (2008)
introduction ("null stiffness is assigned for the constrained motion control to
guarantee a zero force tracking error combined with an adaptive control
feature"); the update law for Phi, in the form that Duan et al.'s variable-
damping law reuses (see :mod:`baselines.duan_variable_damping` for that source).
What is not: the paper's exact impedance equation and its sign convention,
fixed here by the stability argument above.

Preset ``default``. ``SEARCH_SPACE`` bounds the tuning search.
"""

from __future__ import annotations

import dataclasses
from typing import ClassVar

import numpy as np

from baselines.controller import Controller, Gains, column
from baselines.impedance_filter import DISCRETIZATIONS, ImpedanceFilter
from fti_env.validation import choice, non_negative, positive


@dataclasses.dataclass(frozen=True)
class JungHsiaBonitzGains(Gains):
    m_kg: float = 1.0
    b_n_s_per_m: float = 400.0
    eta: float = 0.005
    discretization: str = "zoh"

    def __post_init__(self):
        positive("gains.m_kg", self.m_kg)
        positive("gains.b_n_s_per_m", self.b_n_s_per_m)
        non_negative("gains.eta", self.eta)
        choice("gains.discretization", self.discretization, DISCRETIZATIONS)


class JungHsiaBonitz(Controller):
    name = "jung_hsia_bonitz"
    GAINS = JungHsiaBonitzGains
    PRESETS = {"default": JungHsiaBonitzGains()}
    SEARCH_SPACE: ClassVar[dict[str, tuple[float, float, str]]] = {
        "m_kg": (0.01, 10.0, "log"),
        "b_n_s_per_m": (50.0, 1.0e4, "log"),
        "eta": (0.0, 0.5, "linear"),
    }

    def __init__(self, gains: JungHsiaBonitzGains, num_envs: int = 1):
        super().__init__(gains, num_envs)
        n = self.num_envs
        self.filter = ImpedanceFilter(n, gains.discretization)
        self.phi_m_per_s = np.zeros(n)  # the adaptive term Phi
        self.e_f_prev = np.zeros(n)

    def _reset_rows(self, ids: np.ndarray) -> None:
        g = self.gains
        self.filter.reset(ids, 0.0, 0.0)
        self.filter.set_params(ids, g.m_kg, g.b_n_s_per_m, 0.0, self.dt_s)
        self.phi_m_per_s[ids] = self.e_f_prev[ids] = 0.0

    def compute_x_dc(self, ids: np.ndarray, obs: np.ndarray, first: np.ndarray | None) -> np.ndarray:
        g = self.gains
        e_f = column(obs, "e_f_n")
        self._start_filter_at_tool(ids, obs, first)
        phi = self.phi_m_per_s[ids]
        phi_next = phi + g.eta * self.e_f_prev[ids] / g.b_n_s_per_m  # Phi(t) = Phi(t-T) + eta e_f(t-T) / b
        phi = phi_next if first is None else np.where(first, phi, phi_next)
        self.phi_m_per_s[ids] = phi
        self.e_f_prev[ids] = e_f
        return self.filter.step(ids, -e_f - g.b_n_s_per_m * phi)

    def trace_rows(self, ids: np.ndarray) -> dict[str, np.ndarray]:
        return {"x_dc_m": self.x_dc[ids], "phi_m_per_s": self.phi_m_per_s[ids],
                "x_dc_rate_m_per_s": self.filter.v[ids]}
