"""The ideal 1-DoF plant of the paper's analysis, sampled like the env.

The inner loop is perfect (x = x_c = x_d - x_dc at every control instant) and
the wall is the paper's spring, f = k_e(t) max(0, x - x_e). ``step(action)``
takes the same action as ``FTI/ForceTracking-v0`` and returns an observation in
the same layout (:mod:`fti_env.observation`), so any controller can be run on
both: this plant isolates the force law and its sampling from arm dynamics.
``control_hz`` defaults to a scenario's (:attr:`fti_env.scenario.Scenario.control_hz`).
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from fti_env import observation as obs_layout
from fti_env.force_sensor import lowpass_alpha
from fti_env.scenario import Scenario
from fti_env.validation import as_float, positive


class IdealPlant:
    def __init__(self, k_e_n_per_m: float | Callable[[float], float], f_d_n: float | Callable[[float], float],
                 x_d_m: float, x_e_m: float = 0.4, control_hz: float = Scenario.control_hz, x_dc_scale_m: float = 0.2,
                 de_f_cutoff_hz: float = 50.0, x0_m: float | None = None):
        self.k_e = k_e_n_per_m if callable(k_e_n_per_m) else (lambda t, k=positive("k_e_n_per_m", k_e_n_per_m): k)
        self.f_d = f_d_n if callable(f_d_n) else (lambda t, f=positive("f_d_n", f_d_n): f)
        self.x_d_m = as_float("x_d_m", x_d_m)
        self.x_e_m = as_float("x_e_m", x_e_m)
        self.dt = 1.0 / positive("control_hz", control_hz)
        self.x_dc_scale_m = positive("x_dc_scale_m", x_dc_scale_m)
        self._alpha = lowpass_alpha(positive("de_f_cutoff_hz", de_f_cutoff_hz), self.dt)
        self.x0_m = self.x_e_m if x0_m is None else as_float("x0_m", x0_m)

    def force_n(self, x_m: float, t_s: float) -> float:
        p = x_m - self.x_e_m
        return self.k_e(t_s) * p if p > 0 else 0.0

    def reset(self) -> np.ndarray:
        self.t = 0.0
        self.k = 0
        self.x = self.x0_m
        self.x_dc = 0.0
        self.f = self.force_n(self.x, 0.0)
        self.e_f = self.f_d(0.0) - self.f
        self.de_f = 0.0
        self.xdot = 0.0
        return self._obs()

    def step(self, action) -> np.ndarray:
        a = float(np.clip(np.asarray(action, dtype=np.float64).reshape(-1)[0], -1.0, 1.0))
        self.k += 1
        self.t = self.k * self.dt
        self.x_dc = a * self.x_dc_scale_m
        x_new = self.x_d_m - self.x_dc
        self.xdot = (x_new - self.x) / self.dt
        self.x = x_new
        self.f = self.force_n(self.x, self.t)
        e_f = self.f_d(self.t) - self.f
        self.de_f += self._alpha * ((e_f - self.e_f) / self.dt - self.de_f)
        self.e_f = e_f
        return self._obs()

    def _obs(self) -> np.ndarray:
        """The env's layout; the plant has no motion along the wall and no episode length (s, phase: 0)."""
        return obs_layout.write(np.zeros(obs_layout.SIZE, dtype=np.float32), {
            "f_n": self.f, "f_d_n": self.f_d(self.t), "e_f_n": self.e_f, "de_f_dt_n_per_s": self.de_f,
            "x_m": self.x, "xdot_m_per_s": self.xdot, "s_m": 0.0, "sdot_m_per_s": 0.0, "x_d_m": self.x_d_m,
            "x_dc_m": self.x_dc, "phase": 0.0,
        })
