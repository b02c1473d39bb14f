"""Lee & Buss (2008): force-tracking impedance control with variable target stiffness.

Eqs. (6)-(9) of the paper:

    m x_dc'' + b x_dc' + k(t) x_dc = f                 (6)
    e_f = f_d - f                                      (7)
    k(t) x_dc = k0 (k_f e_f + k_v de_f/dt)             (8), (9)

The law never forms k(t): the filter is driven by ``w = f - k0 (k_f e_f + k_v
de_f/dt)``, so x_dc = 0 is no singularity and a negative k(t) needs no special
case. k(t) = k0 alpha / x_dc is reported for plots only, NaN where
``|x_dc| < 1e-9 m``. The filter is sampled exactly (zero-order hold, see
:mod:`baselines.impedance_filter`); de_f/dt is the env's filtered derivative.
It starts at rest at x_dc = x_d - x (first observation): the compliant
trajectory starts at the tool, as the paper's ideal inner loop (x = x_c)
implies at its just-contact start; starting at x_dc = 0 would instead command
the full x_d - x_e penetration in the first period (4 kN into a 1e5 N/m wall
4 cm deep, far past any safety limit).

Continuous time with an ideal inner loop, the steady-state error is
``f_d / (k0 k_f + 1)`` (eq. 13). Sampled at 2 ms, the paper's gains diverge
within a step (``docs/sampled_stability.md``): the ``tuned`` preset is what a
sampled 500 Hz loop can use, found by ``fti tune lee_buss`` on ``random/train``.

Presets: ``paper`` = (m, b, k0, k_f, k_v) = (1, 1e2, 1e3, 1e3, 26);
``paper_sampled`` = the paper's law with its derivative term moved into the
damping, (1, 2.6e8, 1e3, 1e3, 0); ``tuned`` (``configs/tuned/lee_buss.yaml``).
"""

from __future__ import annotations

import dataclasses
import math
from typing import ClassVar

import numpy as np

from baselines.controller import Controller, Gains, column
from baselines.impedance_filter import DISCRETIZATIONS, ImpedanceFilter
from fti_env.validation import ConfigError, choice, non_negative, positive

K_GUARD_M = 1e-9


@dataclasses.dataclass(frozen=True)
class LeeBussGains(Gains):
    m_kg: float = 1.0
    b_n_s_per_m: float = 100.0
    k0_n_per_m: float = 1.0e3
    k_f: float = 1.0e3
    k_v_s: float = 26.0
    discretization: str = "zoh"

    def __post_init__(self):
        positive("gains.m_kg", self.m_kg)
        positive("gains.b_n_s_per_m", self.b_n_s_per_m)
        positive("gains.k0_n_per_m", self.k0_n_per_m)
        non_negative("gains.k_f", self.k_f)
        non_negative("gains.k_v_s", self.k_v_s)
        choice("gains.discretization", self.discretization, DISCRETIZATIONS)


# The paper's section 4 gains, (m, b, k0, k_f, k_v) = (1, 1e2, 1e3, 1e3, 26): the one home of these numbers
# (the defaults of LeeBussGains; the studies and presets read them from here).
PAPER_GAINS = LeeBussGains()


def paper_wall_k_e_n_per_m() -> float:
    """The paper's wall stiffness k_e (N/m), read from ``configs/scenarios/paper/fig6.yaml`` (1e4)."""
    from fti_env.scenario_catalog import load_scenario

    return load_scenario("paper/fig6").wall.stiffness.values_n_per_m[0]


def sampled_equivalent_gains(gains: LeeBussGains, k_e_nominal_n_per_m: float) -> LeeBussGains:
    """The paper's law with its derivative term moved into the damping: b' = b + k0 k_v k_e, k_v = 0.

    In continuous time and in contact, de_f/dt = k_e x_dc' (flat wall, constant f_d), so
    k0 k_v de_f/dt = k0 k_v k_e x_dc' is a damping term: the closed loop of (6)-(9) is that of
    the filter m x'' + (b + k0 k_v k_e) x' = f - k0 k_f e_f (same poles, same e_ss, same
    tau = 26 ms for the paper's gains). Sampled, that damping sits inside the exactly
    discretized filter instead of acting through a measured, filtered, delayed derivative,
    and the ZOH limit K < 2 b'/T becomes 1e10 < 2.6e11 at 500 Hz: stable. Exact only at
    k_e = k_e_nominal (the wall's k_e is unknown); elsewhere tau scales with k_e,nominal/k_e.
    """
    if not isinstance(gains, LeeBussGains):
        raise ConfigError(f"gains: expected LeeBussGains, got {type(gains).__name__}")
    k_e = positive("k_e_nominal_n_per_m", k_e_nominal_n_per_m)
    return gains.replace(b_n_s_per_m=gains.b_n_s_per_m + gains.k0_n_per_m * gains.k_v_s * k_e, k_v_s=0.0)


class LeeBuss(Controller):
    """The law over ``num_envs`` rows; each row may run its own gains (:meth:`set_gains`, gain scheduling)."""

    name = "lee_buss"
    GAINS = LeeBussGains
    PRESETS = {
        "paper": PAPER_GAINS,
        # the paper's gains with k0 k_v de_f/dt moved into the damping at the paper's wall (k_e = 1e4 N/m):
        # b' = b + k0 k_v k_e, k_v = 0; same continuous-time poles and e_ss, stable when sampled
        # (docs/sampled_stability.md)
        "paper_sampled": sampled_equivalent_gains(PAPER_GAINS, paper_wall_k_e_n_per_m()),
    }  # "tuned": configs/tuned/lee_buss.yaml, written by `fti tune lee_buss`
    SEARCH_SPACE: ClassVar[dict[str, tuple[float, float, str]]] = {
        # only (1 + k0 k_f) / b sets the sampled loop's speed while e_ss = f_d / (1 + k0 k_f):
        # the range lets the search scale both up together (docs/sampled_stability.md)
        "b_n_s_per_m": (1.0e2, 1.0e10, "log"),
        "k_f": (1.0e-3, 1.0e5, "log"),
        "k_v_s": (1.0e-8, 1.0e-2, "log"),
    }

    def __init__(self, gains: LeeBussGains, num_envs: int = 1):
        super().__init__(gains, num_envs)
        n = self.num_envs
        self.filter = ImpedanceFilter(n, gains.discretization)
        # each row's gains in force
        self.k0_n_per_m, self.k_f, self.k_v_s, self.b_n_s_per_m = (np.full(n, math.nan) for _ in range(4))
        self.k_t = np.full(n, math.nan)  # k(t) of the last step (N/m), NaN until then
        self.alpha = np.zeros(n)  # alpha = k_f e_f + k_v de_f/dt of the last step (N)

    def _reset_rows(self, ids: np.ndarray) -> None:
        self.filter.reset(ids, 0.0, 0.0)
        self.set_gains(self.gains, ids)
        self.k_t[ids] = math.nan
        self.alpha[ids] = 0.0

    def set_gains(self, gains: LeeBussGains, ids: np.ndarray | None = None) -> None:
        """Change the gains of rows ``ids`` (default every row, and then ``self.gains``) mid-episode (gain
        scheduling); the filter state is kept."""
        if gains.discretization != self.filter.discretization:
            raise ConfigError(f"gains.discretization: this law's filter is {self.filter.discretization!r}, "
                              f"got {gains.discretization!r}")
        if ids is None:
            self.gains, ids = gains, np.arange(self.num_envs)
        self.set_gain_values(ids, gains.m_kg, gains.k0_n_per_m, gains.k_f, gains.k_v_s, gains.b_n_s_per_m)

    def set_gain_values(self, ids: np.ndarray, m_kg, k0_n_per_m, k_f, k_v_s, b_n_s_per_m) -> None:
        """:meth:`set_gains` of rows ``ids`` from the gains' values (one value, or one per row)."""
        self.k0_n_per_m[ids], self.k_f[ids], self.k_v_s[ids], self.b_n_s_per_m[ids] = k0_n_per_m, k_f, k_v_s, b_n_s_per_m
        self.filter.set_params(ids, m_kg, b_n_s_per_m, 0.0, self.dt_s)

    def compute_x_dc(self, ids: np.ndarray, obs: np.ndarray, first: np.ndarray | None) -> np.ndarray:
        self._start_filter_at_tool(ids, obs, first)
        alpha = self.k_f[ids] * column(obs, "e_f_n") + self.k_v_s[ids] * column(obs, "de_f_dt_n_per_s")
        k_x_dc = self.k0_n_per_m[ids] * alpha  # the product k(t) x_dc, eqs. (8)-(9)
        x_dc = self.filter.step(ids, column(obs, "f_n") - k_x_dc)
        # k(t) as the paper would plot it: the stiffness that produced this step's product
        self.k_t[ids] = np.where(np.abs(x_dc) > K_GUARD_M, k_x_dc / x_dc, math.nan)
        self.alpha[ids] = alpha
        return x_dc

    def trace_rows(self, ids: np.ndarray) -> dict[str, np.ndarray]:
        return {"x_dc_m": self.x_dc[ids], "k_t_n_per_m": self.k_t[ids], "alpha": self.alpha[ids]}
