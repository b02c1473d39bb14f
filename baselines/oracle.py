"""``oracle:default``: a privileged controller of ``FTI/SurfaceTracking-v0`` that knows the true surface and
k_e. It estimates each scenario's ceiling: an estimate (a good controller with the truth), never a bound,
and never ranked beside the laws.

Only this controller reads ``info``: ``privileged = True`` makes the rollout
(:func:`baselines.surface_rollout.run_surface_episode`) call :meth:`Oracle.observe_info` after the reset
and after every step; the observation it acts on is then the true state of that same instant (no sensor
noise, bias or delay). From ``info`` it reads the true outward normal at the tool (``normal_true``), the
sphere's penetration p (``penetration_m``), the true normal force (``f_n_true_n``) and k_e(t)
(``k_e_n_per_m``); f_d comes from the observation. mu is not needed: friction is tangential to the true
normal it acts along.

The law, along the true normal n (the 1-D axis into the part, as :mod:`baselines.along_normal`):

- the command's penetration p_c (how deep x_c lies below the true surface's tangent plane at the tool) is
  the feedforward ``f_d / k_e + f_d / K_ARM`` (the spring's and the inner loop's deflection at f_d: the arm
  is a spring of stiffness :data:`K_ARM_N_PER_M` between x_c and the tool, measured below) plus an integral
  of the true force error, ``I += T (f_d - f) / (k_eff tau_i)`` with ``k_eff = k_e K_ARM / (k_e + K_ARM)``
  the series stiffness (the force error then decays with time constant tau_i, quasi-statically);
- the approach (until the tool first touches, p > 0): the tool's speed toward the surface v_n is made to
  follow ``v*(gap) = min(v_max, sqrt(v_hit^2 + 2 a_brake gap))``, braking to the impact speed ``v_hit =
  min(v_impact, overshoot_ratio f_d / sqrt(k_e M_IMPACT_KG))`` (the spring's overshoot at an impact is
  about v sqrt(k_e m)), through the inner loop's own law (the env's default gains, acceleration
  ``k_v (k_x (x_c - x) - v)``): x_c leads the tool by ``(k_track (v* - v_n) + k_v v_n) / (k_v k_x)``;
- ``x_c``'s coordinate along -n: the tool's plus ``p_c - p`` (the tangent plane at the tool); x_dc =
  x_d - x_c along n only (``a = (x_dc_n / x_dc_scale_m) (-n)``), no tangential part: the inner loop
  follows the path.

K_ARM_N_PER_M: on ``surface/plane_fig6`` a constant push of 4 mm gives 210 N with x_c 3.0 mm below the
tool (7.0e4 N/m, 6.97e4 to 7.17e4 over the stroke).
"""

from __future__ import annotations

import math
from typing import ClassVar

import numpy as np

from baselines.along_normal import F_D, POS, VEL, SurfaceController
from fti_env.arm import InnerLoopGains
from fti_env.validation import ConfigError, positive

K_ARM_N_PER_M = 7.0e4  # the inner loop's stiffness between x_c and the tool along the normal (module docstring)
M_IMPACT_KG = 1.0  # the mass that meets the spring at an impact (the tool and the arm's share), a round guess
INNER = InnerLoopGains()  # the env's default inner loop (inner_loop=None)


class Oracle(SurfaceController):
    """The privileged ceiling estimate (module docstring)."""

    name = "oracle"
    privileged = True
    # chosen on 8 draws of surface/train, 1 s each (a grid over v_max, a_brake, k_track, tau_i; README of
    # docs/analysis/surface_baselines): the plateau's safest point (largest impact overshoot 1.16 f_d)
    PRESETS: ClassVar[dict[str, dict[str, float]]] = {
        "default": {"tau_i_s": 0.1, "v_max_m_s": 1.0, "v_impact_m_s": 0.2, "a_brake_m_s2": 40.0,
                    "k_track_per_s": 200.0, "overshoot_ratio": 0.3}}

    def __init__(self, tau_i_s: float = 0.1, v_max_m_s: float = 1.0, v_impact_m_s: float = 0.2,
                 a_brake_m_s2: float = 40.0, k_track_per_s: float = 200.0, overshoot_ratio: float = 0.3):
        self.tau_i_s = positive("tau_i_s", tau_i_s)
        self.v_max_m_s = positive("v_max_m_s", v_max_m_s)
        self.v_impact_m_s = positive("v_impact_m_s", v_impact_m_s)
        self.a_brake_m_s2 = positive("a_brake_m_s2", a_brake_m_s2)
        self.k_track_per_s = positive("k_track_per_s", k_track_per_s)
        self.overshoot_ratio = positive("overshoot_ratio", overshoot_ratio)
        self.info: dict | None = None

    @classmethod
    def from_preset(cls, preset: str) -> Oracle:
        if preset not in cls.PRESETS:
            raise ConfigError(f"preset: oracle has no preset {preset!r}; available: {sorted(cls.PRESETS)}")
        return cls(**cls.PRESETS[preset])

    def _reset_state(self) -> None:
        self.info = None
        self.p_c = math.nan  # the command's penetration (m)
        self.integral_m = 0.0
        self.touched = False
        self.x_dc_n = 0.0

    def observe_info(self, info: dict) -> None:
        """The env's info of the instant the next observation is from (the rollout calls this)."""
        self.info = info

    def act(self, obs: np.ndarray) -> np.ndarray:
        info = self.info
        if info is None:
            raise RuntimeError("oracle: act() before observe_info(); the rollout must pass it the env's info")
        n = np.asarray(info["normal_true"], dtype=np.float64)
        p, f, k_e = float(info["penetration_m"]), float(info["f_n_true_n"]), float(info["k_e_n_per_m"])
        f_d = float(obs[F_D])
        x = np.asarray(obs[POS], dtype=np.float64)
        self.touched = self.touched or p > 0.0
        k_eff = k_e * K_ARM_N_PER_M / (k_e + K_ARM_N_PER_M)
        if self.touched:
            self.integral_m += self.dt_s * (f_d - f) / (k_eff * self.tau_i_s)
            self.p_c = f_d / k_e + f_d / K_ARM_N_PER_M + self.integral_m
        else:  # approach: the tool's speed toward the surface follows v*(gap), braking to v_impact
            v_n = -float(np.asarray(obs[VEL], dtype=np.float64) @ n)
            # the impact speed whose spring overshoot v sqrt(k_e m) is overshoot_ratio f_d, at most v_impact
            v_hit = min(self.v_impact_m_s, self.overshoot_ratio * f_d / math.sqrt(k_e * M_IMPACT_KG))
            v_star = min(self.v_max_m_s, math.sqrt(v_hit**2 + 2.0 * self.a_brake_m_s2 * -p))
            # the inner loop's acceleration k_v (k_x (x_c - x) - v) made k_track (v* - v_n)
            lead = (self.k_track_per_s * (v_star - v_n) + INNER.k_v_per_s * v_n) / (INNER.k_v_per_s * INNER.k_x_per_s)
            self.p_c = p + lead
        x_d = np.asarray(info["x_d_m"], dtype=np.float64)
        y_c = -float(x @ n) + (self.p_c - p)  # x_c along -n: the tool's plus the penetration still to go
        self.x_dc_n = -float(x_d @ n) - y_c  # x_dc = x_d - x_c along -n
        a = np.clip(self.x_dc_n / self.x_dc_scale_m, -1.0, 1.0)
        return (a * -n).astype(np.float32)

    def trace(self) -> dict[str, float]:
        return {"x_dc_m": self.x_dc_n, "p_c_m": self.p_c, "integral_m": self.integral_m}
