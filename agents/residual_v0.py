"""``FTI/Residual-v0``: a policy adds a bounded correction to a classical law's x_dc.

At every control step the base law (any ``baselines.registry`` name, default
``seraji_colbaugh:tuned``, the best classical law on the leaderboard; or ``lee_buss:tuned``)
computes its compliant offset x_dc; the env applies ``x_dc + a * max_correction_m``
(clipped to the env's action range), the correction held for ``control_steps_per_decision``
steps. a = 0 is the base law exactly, so training starts from the classical law.

## Action Space

``Box(-1, 1, (1,))``: the correction over ``max_correction_m`` (default 0.5 mm: 5 N on a 1e4 N/m wall).

## Observation Space

``Box(low, high, (15,))``: v0's 14 window features (:mod:`agents.gain_schedule`, with their bounds)
and the previous action, in [-1, 1].

Rewards, episode end, ``randomize``, the action and state checks and pickling: :mod:`agents.decision_env`.
``gymnasium.make("FTI/Residual-v0", scenario="random/train", base="seraji_colbaugh:tuned",
max_correction_m=0.0005, control_steps_per_decision=5, randomize=None)``

## Version History

- v0, metadata, not a new version (no number the env produces changed): finite observation bounds (the
  features' own clip), ``render_fps`` the decision rate from construction on, ``human`` and ``depth_array``
  rendering.
- v0: first release.
"""

from __future__ import annotations

import numpy as np

from agents.decision_env import DecisionEnv
from agents.gain_schedule import GainScheduleFeatures, window_feature_bounds
from fti_env.validation import as_int, positive

N_ACTIONS = 1
N_FEATURES = 14 + N_ACTIONS
DEFAULT_BASE = "seraji_colbaugh:tuned"


class ResidualSchedule:
    observation_shape = (N_FEATURES,)
    action_shape = (N_ACTIONS,)

    def __init__(self, base: str = DEFAULT_BASE, max_correction_m: float = 0.0005, control_steps_per_decision: int = 5):
        from baselines.registry import make_controller

        self.base_spec = str(base)
        self.base = make_controller(self.base_spec)  # a bad name is a ConfigError here, before any work
        self.max_correction_m = positive("max_correction_m", max_correction_m)
        self.n = as_int("control_steps_per_decision", control_steps_per_decision, low=1)
        self.window = GainScheduleFeatures(N_ACTIONS)
        self._action = None
        self.correction_m = 0.0

    def reset(self, obs: np.ndarray, dt_s: float, x_dc_scale_m: float) -> np.ndarray:
        from baselines.registry import make_controller

        self.base = make_controller(self.base_spec)
        self.base.reset(dt_s, x_dc_scale_m)
        self.x_dc_scale_m = float(x_dc_scale_m)
        self._action = None
        self.correction_m = 0.0
        self.window.reset(obs)
        self.window.add(obs)
        return self.features()

    def observation_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """(low, high) of the features (:func:`agents.gain_schedule.window_feature_bounds`)."""
        return window_feature_bounds(N_ACTIONS)

    def decide(self, action) -> None:
        self._action = action
        self.correction_m = float(np.clip(np.asarray(action, dtype=np.float64).reshape(-1)[0], -1.0, 1.0)) \
            * self.max_correction_m

    def act(self, obs: np.ndarray) -> np.ndarray:
        self.base.act(obs)
        self.x_dc = float(self.base.x_dc[0]) + self.correction_m
        return np.array([min(1.0, max(-1.0, self.x_dc / self.x_dc_scale_m))], dtype=np.float32)

    def observe(self, obs: np.ndarray) -> None:
        self.window.add(obs)

    def features(self) -> np.ndarray:
        return self.window.features(self._action)

    def trace(self) -> dict[str, float]:
        return {"x_dc_m": self.x_dc, "x_dc_base_m": float(self.base.x_dc[0]), "correction_m": self.correction_m}


def schedule_from_kwargs(env_kwargs: dict) -> ResidualSchedule:
    return ResidualSchedule(env_kwargs.get("base", DEFAULT_BASE), env_kwargs.get("max_correction_m", 0.0005),
                            env_kwargs.get("control_steps_per_decision", 5))


class ResidualEnv(DecisionEnv):
    def __init__(self, scenario="random/train", base: str = DEFAULT_BASE, max_correction_m: float = 0.0005,
                 control_steps_per_decision: int = 5, randomize: dict | None = None, render_mode: str | None = None):
        super().__init__(ResidualSchedule(base, max_correction_m, control_steps_per_decision), scenario, randomize,
                         render_mode, ezpickle_args=(scenario, base, max_correction_m, control_steps_per_decision,
                                                     randomize, render_mode))
