"""Seraji & Colbaugh (1997): force tracking in impedance control, the indirect adaptive scheme.

Impedance control about a reference position x_r, with the contact force fed
back against the desired one,

    m e'' + b e' + k e = f_d - f,        e = x_c - x_r,

on a spring wall f = k_e (x - x_e) and an ideal inner loop (x = x_c) gives the
steady force ``f_ss = k_e (k (x_r - x_e) + f_d) / (k + k_e)``, which equals f_d
for every k exactly when ``x_r = x_e + f_d / k_e``. The indirect adaptive scheme
estimates k_e and x_e on line from the measured position and force and uses

    x_r = x_e_hat + f_d / k_e_hat.

Estimator (our choice; the paper's estimator equations could not be read here):
recursive least squares in its Kalman-filter form, on the contact model
``f = k_e (x - x_0) + c`` (x_0 the first observed position, c = k_e (x_0 - x_e)),
regressor phi = [x - x_0, 1] with x the measured tool position, theta =
[k_e_hat, c_hat] a random walk with per-step covariance Q = T diag(q_k^2, q_c^2),
measurement noise sigma_f:

    g = P phi / (sigma_f^2 + phi' P phi),  theta += g (f - phi' theta),
    P = (P - g phi' P) + Q,

updated only while f > ``f_contact_n`` (the model holds only in contact).
theta starts at [k_e0, f(0)] (c = f(0) is exact at the start), P at
diag(sigma_k0^2, sigma_c0^2), and P is scaled back whenever a diagonal entry
exceeds its initial value. x_e_hat = x_0 - c_hat / k_e_hat. Design notes, each
from a failure seen on the ideal plant or the 7-DoF env:

- a random walk, not a forgetting factor: forgetting winds the covariance up
  exponentially while the force is steady, and after a stiffness switch an
  ordinary RLS fits a line through the old and the new data whose slope is
  near zero or negative; x_r then jumps out of contact. With q_c >> q_k a sudden
  force change is explained first as a shift of the wall (c), not of the slope.
  Near the data the fit gives x_r = x + (f_d - f) / k_e_hat, so only the size of
  k_e_hat matters; it is kept >= ``k_e_min_n_per_m``;
- out of contact the model says only x <= x_e: where x_e_hat < x, c_hat is
  projected so that x_e_hat = x (otherwise a lost contact freezes a wrong x_r
  behind the tool for good, since the estimator is fed only in contact);
- a high k_e0 is the safe prior: it puts x_r shallow, so the first contact
  presses lightly and the impedance term pushes in;
- the regressor is the measured x, not the command x_c: on the 7-DoF arm x lags
  x_c during the contact transient, the apparent slope f / x_c collapses and
  the scheme hits the safety limit within 0.15 s.

In our frame (wall normal +x, the tool presses in +x, e_f = f_d - f): a force
below f_d pushes e, hence x_c = x_r + e, into the wall; the action is
``x_dc = x_d - x_r - e`` (x_d is not used otherwise). The filter is sampled
exactly (zero-order hold of e_f, :mod:`baselines.impedance_filter`) and starts
at rest at e = 0.

Steady state (analytic, ideal inner loop x = x_c): with exact estimates, x_r is
the force-tracking reference and f_ss = f_d, e_ss = 0. More generally, at any
rest point of the estimator its prediction is exact at the operating point,
f = k_e_hat (x - x_0) + c_hat, so f = f_d + k_e_hat e, while the filter at rest
gives k e = f_d - f; together (k + k_e_hat) e = 0: e = 0 and f_ss = f_d even
when the estimates have not converged to k_e, x_e (no excitation). With
excitation (the contact transient, a stiffness change) and noise-free data the
estimates converge to the true k_e, x_e. With an inner loop that settles at
x = x_c - delta (the 7-DoF arm: delta is about 0.5 mm at 50 N), the same argument
gives e_f,ss = k k_e_hat delta / (k + k_e_hat), about k delta: the reason for the
small default k = 100 N/m (0.05 N on paper/fig6; k = 1000 gives 0.43 N; k = 0
removes the error but also the role of x_r at steady state). Sampling: the loop
with converged estimates is pure impedance with stiffness k + k_e; the
``default`` preset (m, b, k) = (1, 1000, 100) is stable on the sampled ideal
plant up to k_e of about 1.5e6 N/m at 500 Hz (spectral radius < 1), and
converges on walls of 1e3 .. 1e5; its slowest pole is the filter's,
about (k + k_e) / b (1.1 1/s at k_e = 1e3).

Not implemented: the paper's direct adaptive scheme, the one that generates the
reference "without the estimation" (Lee & Buss's summary). Its adaptation laws
could not be read from any source available here: the stored documentation,
web-page and code corpora were searched for the paper, its title and its
direct/adaptive reference generator, and held only citations of it (Lee & Buss
2008; an admittance-control survey), no equations. Its structure (which signals
adapt, with which laws and gains) is therefore neither stated nor implemented,
rather than reconstructed from memory.

Reference: H. Seraji and R. Colbaugh (1997), "Force tracking in impedance
control", The International Journal of Robotics Research 16(1): 97-117
(as cited by Lee & Buss 2008: "an adaptive control scheme that generates a
desired trajectory in order to regulate a desired contact force either based on
the estimation of the environmental stiffness and location or without the
estimation"). The paper's text was not available here: the steady-state
relation and x_r above are derived in this docstring, the estimator is ours.

Preset ``default``. ``SEARCH_SPACE`` bounds the tuning search.
"""

from __future__ import annotations

import dataclasses
import math
from typing import ClassVar

import numpy as np

from baselines.controller import Controller, Gains, column
from baselines.impedance_filter import DISCRETIZATIONS, ImpedanceFilter
from fti_env.validation import choice, non_negative, positive

@dataclasses.dataclass(frozen=True)
class SerajiColbaughGains(Gains):
    m_kg: float = 1.0
    b_n_s_per_m: float = 1000.0
    k_n_per_m: float = 100.0
    k_e0_n_per_m: float = 1.0e5
    sigma_k0_n_per_m: float = 1.0e5
    sigma_c0_n: float = 10.0
    sigma_f_n: float = 0.1
    q_k_n_per_m_sqrt_s: float = 1.0e3
    q_c_n_sqrt_s: float = 10.0
    f_contact_n: float = 1.0
    k_e_min_n_per_m: float = 300.0
    discretization: str = "zoh"

    def __post_init__(self):
        positive("gains.m_kg", self.m_kg)
        positive("gains.b_n_s_per_m", self.b_n_s_per_m)
        non_negative("gains.k_n_per_m", self.k_n_per_m)
        positive("gains.k_e0_n_per_m", self.k_e0_n_per_m)
        positive("gains.sigma_k0_n_per_m", self.sigma_k0_n_per_m)
        positive("gains.sigma_c0_n", self.sigma_c0_n)
        positive("gains.sigma_f_n", self.sigma_f_n)
        non_negative("gains.q_k_n_per_m_sqrt_s", self.q_k_n_per_m_sqrt_s)
        non_negative("gains.q_c_n_sqrt_s", self.q_c_n_sqrt_s)
        non_negative("gains.f_contact_n", self.f_contact_n)
        positive("gains.k_e_min_n_per_m", self.k_e_min_n_per_m)
        choice("gains.discretization", self.discretization, DISCRETIZATIONS)


class SerajiColbaugh(Controller):
    name = "seraji_colbaugh"
    GAINS = SerajiColbaughGains
    PRESETS = {"default": SerajiColbaughGains()}
    SEARCH_SPACE: ClassVar[dict[str, tuple[float, float, str]]] = {
        "m_kg": (0.01, 10.0, "log"),
        "b_n_s_per_m": (100.0, 2.0e4, "log"),
        "k_n_per_m": (1.0, 1.0e4, "log"),
        "k_e0_n_per_m": (1.0e3, 1.0e6, "log"),
        "q_k_n_per_m_sqrt_s": (1.0, 1.0e5, "log"),
        "q_c_n_sqrt_s": (1.0, 1.0e4, "log"),
    }

    def __init__(self, gains: SerajiColbaughGains, num_envs: int = 1):
        super().__init__(gains, num_envs)
        n = self.num_envs
        self.filter = ImpedanceFilter(n, gains.discretization)  # e = x_c - x_r
        self.p0_diag = np.array([gains.sigma_k0_n_per_m**2, gains.sigma_c0_n**2])
        self.P = np.zeros((n, 2, 2))  # each row's RLS covariance
        self.theta = np.zeros((n, 2))  # each row's [k_e_hat, c_hat]
        self.x0 = np.full(n, math.nan)  # set from the first observation
        self.x_r = np.full(n, math.nan)

    def _reset_rows(self, ids: np.ndarray) -> None:
        g = self.gains
        self.filter.reset(ids, 0.0, 0.0)
        self.filter.set_params(ids, g.m_kg, g.b_n_s_per_m, g.k_n_per_m, self.dt_s)
        self.Q = self.dt_s * np.diag([g.q_k_n_per_m_sqrt_s**2, g.q_c_n_sqrt_s**2])
        self.P[ids] = np.diag(self.p0_diag)
        self.theta[ids] = [g.k_e0_n_per_m, 0.0]
        self.x0[ids] = self.x_r[ids] = math.nan

    def _rls_update(self, ids: np.ndarray, x: np.ndarray, f: np.ndarray) -> None:
        """One RLS step of rows ``ids``, phi = [x - x_0, 1], written out entry by entry."""
        g = self.gains
        P, theta = self.P[ids], self.theta[ids]
        dx = x - self.x0[ids]
        p_phi = P[:, :, 0] * dx[:, None] + P[:, :, 1]  # P phi
        gain = p_phi / (g.sigma_f_n**2 + (dx * p_phi[:, 0] + p_phi[:, 1]))[:, None]  # / (sigma_f^2 + phi' P phi)
        theta = theta + gain * (f - (dx * theta[:, 0] + theta[:, 1]))[:, None]
        P = P - gain[:, :, None] * p_phi[:, None, :] + self.Q
        scale = np.maximum(P[:, 0, 0] / self.p0_diag[0], P[:, 1, 1] / self.p0_diag[1])
        big = scale > 1.0
        if np.count_nonzero(big):
            P[big] /= scale[big, None, None]
        theta[:, 0] = np.maximum(theta[:, 0], g.k_e_min_n_per_m)
        self.P[ids], self.theta[ids] = P, theta

    @property
    def k_e_hat(self) -> np.ndarray:
        return self.theta[:, 0]

    @property
    def x_e_hat(self) -> np.ndarray:
        return self.x0 - self.theta[:, 1] / self.theta[:, 0]

    def compute_x_dc(self, ids: np.ndarray, obs: np.ndarray, first: np.ndarray | None) -> np.ndarray:
        g = self.gains
        x, f = column(obs, "x_m"), column(obs, "f_n")
        rls = f > g.f_contact_n
        out = ~rls & (x > self.x_e_hat[ids])  # no contact means x <= x_e: project the estimate onto that
        if first is not None:
            self.x0[ids[first]] = x[first]
            self.theta[ids[first], 1] = f[first]  # c = k_e (x_0 - x_e) = f(0) is exact at the start
            rls &= ~first
            out &= ~first
        if np.count_nonzero(rls):
            self._rls_update(ids[rls], x[rls], f[rls])
        if np.count_nonzero(out):
            j = ids[out]
            self.theta[j, 1] = self.theta[j, 0] * (self.x0[j] - x[out])
        x_r = self.x_e_hat[ids] + column(obs, "f_d_n") / self.k_e_hat[ids]
        self.x_r[ids] = x_r
        e = self.filter.step(ids, column(obs, "e_f_n"))
        return column(obs, "x_d_m") - (x_r + e)

    def trace_rows(self, ids: np.ndarray) -> dict[str, np.ndarray]:
        return {"x_dc_m": self.x_dc[ids], "k_e_hat_n_per_m": self.k_e_hat[ids], "x_e_hat_m": self.x_e_hat[ids],
                "x_r_m": self.x_r[ids], "e_m": self.filter.x[ids]}
