"""``FTI/GainTuning-v0``: an agent schedules the Lee & Buss gains; the law runs inside ``step``.

## Description

Wraps ``FTI/ForceTracking-v0``: the Lee & Buss (2008) law
(:class:`baselines.lee_buss.LeeBuss`) runs at the scenario's control rate (``control_hz``, 500 Hz by default) inside
each ``step``, and the agent chooses its gains once per decision, every
``control_steps_per_decision`` control steps (default 10): the decision rate
``decision_hz = control_hz / control_steps_per_decision``, 50 Hz at 500 Hz. The
loop is :class:`agents.gain_schedule.GainScheduler`, the one the policy
controller runs at evaluation. The
sampled-loop analysis (``docs/sampled_stability.md``) shows that the stable
range of k0 k_f scales with the damping b over k_e T, so the agent sets b too.

## Action Space

``Box(-1, 1, (3,), float32)``: (k_f, k_v, b) on the log scale tabulated in
:mod:`agents.gain_schedule` (centre = the tuned preset frozen for v0, ends
reaching the paper preset). Out-of-range actions are clipped; NaN raises.

## Observation Space

``Box(-inf, inf, (17,), float32)``: what the law sees, a short history of e_f
and the current gains; table in :mod:`agents.gain_schedule`. Never NaN.

## Rewards

Per decision, each term a mean over the window's control steps, true force f:
``reward = reward_tracking + reward_safety + reward_contact + reward_terminal`` with
``reward_tracking = -mean(min(|f_d - f| / f_d, 2))``,
``reward_safety = -mean(f > 1.5 f_d)``,
``reward_contact = -mean(f == 0 after first contact)`` and
``reward_terminal = -50`` on the decision that terminates. Terms in ``info``.

## Episode End

As the wrapped env: terminations carry ``info["termination_reason"]``;
truncation at the scenario's duration. ``reset(options={"scenario": ...})``
swaps the scenario for one episode.

## Arguments

``gymnasium.make("FTI/GainTuning-v0", scenario="random/train", control_steps_per_decision=10)``

## Version History

- v0: first release.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.utils import EzPickle

from agents.gain_schedule import N_ACTIONS, N_FEATURES, GainScheduler
from fti_env.safety import SAFETY_FACTOR
from fti_env.validation import as_int

TERMINAL_PENALTY = 50.0


class GainTuningEnv(gym.Env, EzPickle):
    metadata = {"render_modes": ["rgb_array"], "render_fps": 50}

    def __init__(self, scenario: Any = "random/train", control_steps_per_decision: int = 10,
                 render_mode: str | None = None):
        EzPickle.__init__(self, scenario, control_steps_per_decision, render_mode)
        self.n_inner = as_int("control_steps_per_decision", control_steps_per_decision, low=1)
        self.inner = gym.make("FTI/ForceTracking-v0", scenario=scenario, render_mode=render_mode).unwrapped
        self.render_mode = render_mode
        self.schedule = GainScheduler(self.n_inner)
        self.action_space = spaces.Box(-1.0, 1.0, shape=(N_ACTIONS,), dtype=np.float32)
        self.observation_space = spaces.Box(-np.inf, np.inf, shape=(N_FEATURES,), dtype=np.float32)

    @property
    def scenario(self):
        return self.inner.scenario

    @property
    def decision_hz(self) -> float:
        """Decisions per second: the scenario's control rate over the control steps per decision."""
        return self.scenario.control_hz / self.n_inner

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        # the inner env draws the scenario and sensor noise from its own RNG, seeded from ours
        obs, info = self.inner.reset(seed=int(self.np_random.integers(2**31 - 1)), options=options)
        self._obs = obs
        self._had_contact = False
        self.metadata = {**self.metadata, "render_fps": self.decision_hz}  # one frame per step
        return self.schedule.reset(obs, self.inner.dt, self.inner.x_dc_scale_m), info

    def step(self, action):
        a = np.asarray(action, dtype=np.float64).reshape(-1)
        if a.shape != (N_ACTIONS,) or not np.all(np.isfinite(a)):
            raise ValueError(f"action: expected {N_ACTIONS} finite numbers, got {action!r}")
        self.schedule.decide(a)
        track = safety = contact = 0.0
        obs, n = self._obs, 0
        terminated = truncated = False
        info: dict = {}
        for _ in range(self.n_inner):
            obs, _, terminated, truncated, info = self.inner.step(self.schedule.act(obs))
            self.schedule.observe(obs)
            n += 1
            f, f_d = info["f_true_n"], info["f_d_n"]
            track -= min(abs(f_d - f) / f_d, 2.0)
            safety -= float(f > SAFETY_FACTOR * f_d)
            if f > 0:
                self._had_contact = True
            elif self._had_contact:
                contact -= 1.0
            if terminated or truncated:
                break
        self._obs = obs
        terms = {"reward_tracking": track / n, "reward_safety": safety / n, "reward_contact": contact / n,
                 "reward_terminal": -TERMINAL_PENALTY if terminated else 0.0}
        info = {**info, **terms, "gains": self.schedule.gains.to_dict()}
        return self.schedule.features(), sum(terms.values()), terminated, truncated, info

    def render(self):
        return self.inner.render()

    def close(self):
        self.inner.close()
