"""A classical 1-D force-tracking law of ``baselines/`` acting along the estimated normal on
``FTI/SurfaceTracking-v0``.

The surface controller interface (:class:`SurfaceController`): ``reset(dt_s, x_dc_scale_m, x_d_depth_m)``
starts an episode (``x_d_depth_m``: how deep x_d lies below the nominal path along its normal, part of the
command's definition ``x_c = x_d - x_dc`` and observed in the 1-D task as x_d; the env gives it in
``info["x_d_depth_m"]`` and ``scenario.x_d_depth_m``), ``act(obs)`` maps one 26-value observation to one
3-D action. A controller with ``privileged = True`` (only :class:`baselines.oracle.Oracle`) also gets
``observe_info(info)`` from the rollout (:func:`baselines.surface_rollout.run_surface_episode`); no other
controller ever sees ``info``.

:class:`AlongNormal` wraps a 1-D law (``lee_buss:tuned@surface`` in :mod:`baselines.registry`):

1. the normal estimate n_hat (:class:`baselines.normal_estimate.NormalEstimate`, outward) from the wrist
   force, the tool's velocity and the nominal normal;
2. the law's 1-D observation (:mod:`fti_env.observation`) along the inward normal -n_hat, the 1-D task's
   axis (its x grows into the wall), positions relative to the nominal path point p:

   | 1-D field | from the surface observation |
   |-----------|------------------------------|
   | f_n | f_c . n_hat (f_c: the contact force, the reading less the tool's weight) |
   | f_d_n | f_d |
   | e_f_n | f_d - f |
   | de_f_dt_n_per_s | the 1-D env's: ``de += alpha ((e_k - e_{k-1}) / T - de)``, 0 at the first step (a) |
   | x_m, xdot_m_per_s | -(x - p) . n_hat, -v . n_hat |
   | s_m, sdot_m_per_s | (x - p_0) . t, v . t (t the path's tangent, p_0 the first path point; no law reads them) |
   | x_d_m | -(x_d - p) . n_hat with x_d = p - x_d_depth_m n_nominal |
   | x_dc_m | the last applied x_dc along -n_hat: x_dc_scale_m (a_last . -n_hat) |
   | phase | phase |

   (a) alpha = 1 - exp(-2 pi 50 Hz T), the 1-D env's default ``de_f_cutoff_hz``. f, e_f and de_f/dt are
   clipped to the 1-D bounds as the 1-D env clips them;
3. the law's action a (1-D, x_dc = a x_dc_scale_m along the inward normal) back to the world:
   ``a_3 = a (-n_hat)`` (the env's sign: ``x_c = x_d - x_dc``, so x_dc along -n_hat moves the command out
   of the part and a negative a pushes in, as in 1-D); no tangential component: the inner loop follows
   the path.

On a plane with outward normal -x (today's wall) this is the 1-D law itself: x_m is the 1-D x less the
path point's x, a constant that every law uses only through differences.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from typing import ClassVar

import numpy as np

from baselines.controller import Controller
from baselines.normal_estimate import NormalEstimate
from fti_env.force_sensor import lowpass_alpha
from fti_env.observation import SIZE, clipped_bounds, write
from fti_env.validation import ConfigError, non_negative, positive

#: the 1-D env's de_f/dt low-pass cutoff, ``FTI/ForceTracking-v0``'s default ``de_f_cutoff_hz``
DE_F_CUTOFF_HZ = 50.0
# the surface observation's fields (fti_env.surface_tracking_v0's table)
FORCE, POS, VEL, PATH, TANGENT, NORMAL, F_D, LAST_ACTION, PHASE = (
    slice(0, 3), slice(6, 9), slice(9, 12), slice(12, 15), slice(15, 18), slice(18, 21), 21, slice(22, 25), 25)


class SurfaceController(ABC):
    """Maps surface observations (26) to 3-D actions at the control rate; see the module docstring."""

    name: ClassVar[str]
    privileged: ClassVar[bool] = False  # True: the rollout passes it info (the oracle only)

    def reset(self, dt_s: float, x_dc_scale_m: float, x_d_depth_m: float) -> None:
        """Start an episode: control period (s), the env's action scale (m), x_d's depth below the path (m)."""
        self.dt_s = positive("dt_s", dt_s)
        self.x_dc_scale_m = positive("x_dc_scale_m", x_dc_scale_m)
        self.x_d_depth_m = non_negative("x_d_depth_m", x_d_depth_m)
        self._reset_state()

    @abstractmethod
    def _reset_state(self) -> None:
        """Clear per-episode state."""

    @abstractmethod
    def act(self, obs: np.ndarray) -> np.ndarray:
        """One action (3,) float32 in [-1, 1] from one observation (26,)."""

    def trace(self) -> dict[str, float]:
        """Internal signals for plots; override."""
        return {}


class AlongNormal(SurfaceController):
    """A 1-D law of ``baselines/`` acting along the normal estimate (module docstring)."""

    def __init__(self, law: Controller, spec: str = "", **estimate_kwargs):
        if not isinstance(law, Controller):
            raise ConfigError(f"law: expected a baselines Controller, got {type(law).__name__}")
        self.law = law
        self.name = spec or f"{law.name}@surface"
        self.estimate_kwargs = estimate_kwargs
        self.estimate: NormalEstimate | None = None

    def _reset_state(self) -> None:
        self.law.reset(self.dt_s, self.x_dc_scale_m)
        self.estimate = NormalEstimate(1, self.dt_s, **self.estimate_kwargs)
        self._de_alpha = lowpass_alpha(DE_F_CUTOFF_HZ, self.dt_s)
        self._e_f = math.nan  # e_f of the last step; NaN before the first
        self._de_f = 0.0
        self._path0 = None
        self.obs_1d = np.zeros(SIZE, np.float32)
        self._clip = clipped_bounds()  # the 1-D env's clip of f, e_f and de_f/dt

    def observation_1d(self, obs: np.ndarray) -> np.ndarray:
        """Update the estimate and the derivative with one surface observation; the law's 1-D observation."""
        o = np.asarray(obs, dtype=np.float64)
        n = self.estimate.update(o[None, FORCE], o[None, VEL], o[None, NORMAL])[0]
        f_c = self.estimate.contact_force(o[None, FORCE])[0]
        f = float(f_c @ n)
        f_d = float(o[F_D])
        e_f = f_d - f
        if not math.isnan(self._e_f):  # FTI/ForceTracking-v0's _after_step; 0 at the reset sample
            self._de_f += self._de_alpha * ((e_f - self._e_f) / self.dt_s - self._de_f)
        self._e_f = e_f
        p, t = o[PATH], o[TANGENT]
        if self._path0 is None:
            self._path0 = p.copy()
        x_d = p - self.x_d_depth_m * o[NORMAL]
        f_lo, f_hi, e_lo, e_hi, de_lo, de_hi = self._clip
        values = {
            "f_n": min(f_hi, max(f_lo, f)), "f_d_n": f_d, "e_f_n": min(e_hi, max(e_lo, e_f)),
            "de_f_dt_n_per_s": min(de_hi, max(de_lo, self._de_f)),
            "x_m": -float((o[POS] - p) @ n), "xdot_m_per_s": -float(o[VEL] @ n),
            "s_m": float((o[POS] - self._path0) @ t), "sdot_m_per_s": float(o[VEL] @ t),
            "x_d_m": -float((x_d - p) @ n), "x_dc_m": self.x_dc_scale_m * float(o[LAST_ACTION] @ -n),
            "phase": float(o[PHASE]),
        }
        return write(self.obs_1d, values)

    def act(self, obs: np.ndarray) -> np.ndarray:
        obs_1d = self.observation_1d(obs)
        a = float(np.asarray(self.law.act(obs_1d))[0])  # in [-1, 1]: the law clips
        return (a * -self.estimate.n_hat[0]).astype(np.float32)

    @property
    def n_hat(self) -> np.ndarray:
        """The current normal estimate (3,)."""
        return self.estimate.n_hat[0].copy()

    def trace(self) -> dict[str, float]:
        n = self.estimate.n_hat[0]
        return {**self.law.trace(), "n_hat_x": float(n[0]), "n_hat_y": float(n[1]), "n_hat_z": float(n[2])}
