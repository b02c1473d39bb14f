"""The direct method: a policy sets x_dc itself, trained on ``FTI/ForceTracking-v1`` (helper A's env).

There is no classical law underneath: every control step the policy maps the v1
observation (optionally normalised, :func:`fti_env.observation.normalize`) to the action
``x_dc / x_dc_scale_m``. :class:`DirectSchedule` is that map in the decision-loop form of
:mod:`agents.policy_controller`, so the trained policy runs as ``policy:<run dir>`` on the
v0 evaluation env: v1's dynamics and raw observation are v0's, only the reward differs.
"""

from __future__ import annotations

import numpy as np

from fti_env import observation as obs_layout


class DirectSchedule:
    observation_shape = (obs_layout.SIZE,)
    action_shape = (1,)
    n = 1

    def __init__(self, normalize_obs: bool = False):
        self.normalize_obs = bool(normalize_obs)
        self.a = 0.0

    def reset(self, obs: np.ndarray, dt_s: float, x_dc_scale_m: float) -> np.ndarray:
        self.x_dc_scale_m = float(x_dc_scale_m)
        self.a = 0.0
        self._last = obs
        return self.features()

    def decide(self, action) -> None:
        self.a = float(np.clip(np.asarray(action, dtype=np.float64).reshape(-1)[0], -1.0, 1.0))

    def act(self, obs: np.ndarray) -> np.ndarray:
        return np.array([self.a], dtype=np.float32)

    def observe(self, obs: np.ndarray) -> None:
        self._last = obs

    def features(self) -> np.ndarray:
        return obs_layout.normalize(self._last, self.x_dc_scale_m) if self.normalize_obs else self._last

    def trace(self) -> dict[str, float]:
        return {"x_dc_m": self.a * self.x_dc_scale_m}


def schedule_from_kwargs(env_kwargs: dict) -> DirectSchedule:
    return DirectSchedule(env_kwargs.get("normalize_obs", False))
