"""``FTI/ForceTracking-v1``: ``FTI/ForceTracking-v0`` with a reward that ending early never pays and
an optional normalised observation.

The arm, the wall, the scenario, the action and the observation are those of v0
(:mod:`fti_env.force_tracking_v0`); v0 stays as it was (frozen; the benchmark scores on it).

## Action Space

``Box(-1, 1, (1,), float32)``, applied once per control period (500 Hz by default).

| idx | action | scaling | unit |
|-----|--------|---------|------|
| 0 | compliant offset x_dc along the wall normal | ``x_dc = a * x_dc_scale_m`` (default 0.2 m) | m |

Out-of-range actions are clipped to [-1, 1] (``info["action_clipped"]``); an action that is not a
real finite number of shape (1,) raises ``ValueError``.

## Observation Space

``Box(low, high, (11,), float32)``. With ``normalize_obs=False`` (default) the fields are v0's, in SI
units, with v0's bounds (:mod:`fti_env.observation`: what bounds each field, and which are clipped);
with ``normalize_obs=True`` each field and its bounds are ``(value - offset) / scale``
(:func:`fti_env.observation.normalize`, which a controller can also apply to a v0 observation):

| idx | name            | meaning                                   | offset | scale            |
|-----|-----------------|-------------------------------------------|--------|------------------|
| 0   | f_n             | measured normal force f (N)               | 0      | 100 N            |
| 1   | f_d_n           | desired force f_d (N)                     | 0      | 100 N            |
| 2   | e_f_n           | force error f_d - f (N)                   | 0      | 100 N            |
| 3   | de_f_dt_n_per_s | de_f/dt, low-passed (N/s)                 | 0      | 1000 N/s         |
| 4   | x_m             | tool position along the normal (m)        | 0.4 m  | 0.01 m           |
| 5   | xdot_m_per_s    | tool velocity along the normal (m/s)      | 0      | 0.1 m/s          |
| 6   | s_m             | distance along the wall (m)               | 0      | 0.4 m            |
| 7   | sdot_m_per_s    | velocity along the wall (m/s)             | 0      | 0.2 m/s          |
| 8   | x_d_m           | desired trajectory x_d (m)                | 0.4 m  | 0.01 m           |
| 9   | x_dc_m          | compliant offset x_dc (m)                 | 0      | ``x_dc_scale_m`` |
| 10  | phase           | t / duration                              | 0      | 1                |

The scales are the magnitudes the suites produce (forces up to about 100 N, de_f/dt with a standard
deviation near 200 N/s, positions within a centimetre or two of the nominal wall at 0.4 m, the motion's
0.4 m at up to about 0.2 m/s), so a normalised field is of order one.

## Rewards

Per control step, ``reward = reward_force + reward_smooth + reward_terminal``, the first two as in v0:

- ``reward_force = -min(|f_d - f_true| / f_d, 2)``, in [-2, 0];
- ``reward_smooth = -smooth_weight * (a_t - a_{t-1})^2``, in [-4 smooth_weight, 0] since a is in [-1, 1];
- ``reward_terminal``, on the step that terminates after k of the episode's N steps:
  ``-(termination_penalty + (N - k) * (2 + 4 smooth_weight))``, i.e. a fixed penalty plus the worst
  return the remaining N - k steps could have earned. Any continuation from step k scores at least
  ``-(N - k) (2 + 4 smooth_weight)``, so terminating never returns more than carrying on, whatever
  the policy does afterwards; with ``termination_penalty > 0`` it returns strictly less.

## Episode End, Starting State, Arguments

As v0 (truncation at the scenario's ``duration_s``; termination ``diverged``, ``safety_limit``,
``contact_lost``, ``joint_limit``). ``gymnasium.make("FTI/ForceTracking-v1", scenario="paper/fig6",
x_dc_scale_m=0.2, de_f_cutoff_hz=50.0, smooth_weight=1.0, termination_penalty=1.0,
normalize_obs=False, inner_loop=None, render_mode=None, width=640, height=480)``.

``metadata["render_fps"]`` is the scenario's control rate (one rendered frame per control step), so
``gymnasium.wrappers.RecordVideo`` plays in real time. Rendering (``human``, ``rgb_array``,
``depth_array``) is v0's.

## Version History

- v1, metadata (no number the env produces changed, as v0's entry of the same date): finite observation
  bounds, ``human`` and ``depth_array`` rendering.
- v1: termination penalty covering the rest of the episode; ``normalize_obs``; ``render_fps`` from dt.
- v0: first release (:mod:`fti_env.force_tracking_v0`).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces
from gymnasium.utils import EzPickle

from fti_env import observation as obs_layout
from fti_env.force_tracking_v0 import ForceTrackingEnv, Sample
from fti_env.validation import ConfigError

# worst reward_force per step; reward_smooth's worst per step is 4 * smooth_weight
WORST_FORCE_REWARD = 2.0
MAX_ACTION_JUMP = 2.0  # |a_t - a_{t-1}| with a in [-1, 1]


class ForceTrackingEnvV1(ForceTrackingEnv):
    """See the module docstring."""

    def __init__(self, scenario: Any = "paper/fig6", x_dc_scale_m: float = 0.2, de_f_cutoff_hz: float = 50.0,
                 smooth_weight: float = 1.0, termination_penalty: float = 1.0, normalize_obs: bool = False,
                 inner_loop: Any = None, render_mode: str | None = None, width: int = 640, height: int = 480):
        if not isinstance(normalize_obs, bool):
            raise ConfigError(f"normalize_obs: expected true or false, got {normalize_obs!r}")
        super().__init__(scenario=scenario, x_dc_scale_m=x_dc_scale_m, de_f_cutoff_hz=de_f_cutoff_hz,
                         smooth_weight=smooth_weight, termination_penalty=termination_penalty,
                         inner_loop=inner_loop, render_mode=render_mode, width=width, height=height)
        EzPickle.__init__(self, scenario, x_dc_scale_m, de_f_cutoff_hz, smooth_weight, termination_penalty,
                          normalize_obs, inner_loop, render_mode, width, height)
        self.normalize_obs = normalize_obs
        if normalize_obs:  # the normalisation is affine with positive scales: it maps the bounds to the bounds
            self.observation_space = spaces.Box(obs_layout.normalize(self._obs_low, self.x_dc_scale_m),
                                                obs_layout.normalize(self._obs_high, self.x_dc_scale_m),
                                                dtype=np.float32)

    def worst_rest_return(self, k: int) -> float:
        """The lowest return steps k+1..N could earn (<= 0): each step's reward is at least
        ``-(2 + 4 smooth_weight)``."""
        per_step = WORST_FORCE_REWARD + self.smooth_weight * MAX_ACTION_JUMP**2
        return -(self.scenario.n_control_steps - k) * per_step

    def _reward(self, smp: Sample, a: float, terminated: bool) -> tuple[float, float, float]:
        r_force, r_smooth, _ = super()._reward(smp, a, False)
        r_term = -self.termination_penalty + self.worst_rest_return(self._k) if terminated else 0.0
        return r_force, r_smooth, r_term

    def _observation(self) -> np.ndarray:
        obs = super()._observation()
        return obs_layout.normalize(obs, self.x_dc_scale_m) if self.normalize_obs else obs
