"""The env of the agents' decision-rate methods: a *schedule* (what a policy's action means,
and the classical law it acts through) run inside ``FTI/ForceTracking-v0`` once per decision.

The same schedule object is what :class:`agents.policy_controller.PolicyController`
runs at evaluation, so a policy acts on exactly what it was trained on by construction.
``FTI/GainTuning-v0`` (:mod:`agents.gain_tuning_v0`, with its own fixed terminal penalty),
``FTI/GainTuning-v1`` (:mod:`agents.gain_tuning_v1`) and ``FTI/Residual-v0``
(:mod:`agents.residual_v0`) are this env with their schedule.

Rewards, per decision, each term a mean over the window's control steps, true force f
(as ``FTI/GainTuning-v0``): ``reward_tracking = -mean(min(|f_d - f| / f_d, 2))``,
``reward_safety = -mean(f > SAFETY_FACTOR f_d)``, ``reward_contact = -mean(f == 0
after first contact)``, so every decision earns at least ``-WORST_DECISION_REWARD`` = -4.
On termination ``reward_terminal = -WORST_DECISION_REWARD x (decisions left)``: at least
the worst the rest of the episode could have earned, so ending early never pays (v0's
fixed -50 is less than 13 decisions' worth).

Observation: the schedule's features, in the Box of its ``observation_bounds()`` (each env's table
says what bounds each feature; the schedule clips where nothing else does).

Rendering is the plant's (:mod:`fti_env.force_tracking_v0`: ``human``, ``rgb_array``, ``depth_array``;
``human`` shows every control step). ``metadata["render_fps"]`` is the decision rate, the env's step
rate (one ``render()`` frame per ``step``), set from the scenario at construction and at every reset;
``FTI/Residual-v1``, whose decisions are control steps while its boost is on, has the control rate.

Episode end as the wrapped env. ``randomize`` (:mod:`agents.domain_randomization`)
draws the plant and sensor afresh at every reset. The decision rate is
``control_hz / control_steps_per_decision`` of the scenario played.

Actions and state are checked as in ``FTI/ForceTracking-v0``: an action must be real numbers
(float or int) of the action space's shape exactly, all finite; out-of-range values are
clipped by the schedule; bool, complex, string or ``None`` entries, another shape, NaN or
inf raise ``ValueError`` naming ``action`` and the value. ``step`` before ``reset`` or after
the episode ended raises ``RuntimeError``. ``pickle`` (``EzPickle``, also ``copy.deepcopy``)
rebuilds a fresh env from the constructor's arguments: an env pickled mid-episode comes back
unstarted and needs ``reset`` (stepping it before is that ``RuntimeError``).
"""

from __future__ import annotations

import math
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.utils import EzPickle

from agents.domain_randomization import DomainRandomization, PlantRandomizer
from fti_env.force_tracking_v0 import ForceTrackingEnv
from fti_env.safety import SAFETY_FACTOR
from fti_env.scenario import Scenario
from fti_env.scenario_family import ScenarioFamily
from fti_env.validation import as_int
from fti_env.vector_env import check_action_array

WORST_DECISION_REWARD = 4.0  # tracking (2) + safety (1) + contact (1)


class DecisionEnv(gym.Env, EzPickle):
    metadata = {"render_modes": ForceTrackingEnv.metadata["render_modes"], "render_fps": 50}

    def __init__(self, schedule, scenario: Any = "random/train", randomize: dict | None = None,
                 render_mode: str | None = None, ezpickle_args: tuple = ()):
        EzPickle.__init__(self, *ezpickle_args)
        self.schedule = schedule
        self.n_inner = schedule.n  # validated by the schedule
        self.randomize = DomainRandomization.from_config(randomize)
        # the plant is FTI/ForceTracking-v0's env, built from its class (what gym.make(...).unwrapped is)
        self.inner = ForceTrackingEnv(scenario=scenario, render_mode=render_mode)
        self._plant = PlantRandomizer(self.inner) if self.randomize else None
        self.render_mode = render_mode
        self.action_space = spaces.Box(-1.0, 1.0, shape=schedule.action_shape, dtype=np.float32)
        low, high = schedule.observation_bounds()
        self.observation_space = spaces.Box(low, high, shape=schedule.observation_shape, dtype=np.float32)
        self._set_render_fps()
        self._episode_end: str | None = "not started"  # why step() must wait for reset(), or None

    @property
    def scenario(self):
        return self.inner.scenario

    @property
    def decision_hz(self) -> float:
        return self.scenario.control_hz / self.n_inner

    def _set_render_fps(self) -> None:
        """``metadata["render_fps"]``: the decision rate of the scenario in play (one frame per step)."""
        self.metadata = {**type(self).metadata, "render_fps": self.decision_hz}

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        inner_seed = int(self.np_random.integers(2**31 - 1))
        if self.randomize is not None:
            draw = self.randomize.draw(self.np_random)
            self._plant.apply(draw)
            spec = (options or {}).get("scenario", self.inner.source)
            src = spec if isinstance(spec, (Scenario, ScenarioFamily)) else None
            if src is None:
                from fti_env.scenario_catalog import load_scenario

                src = load_scenario(spec)
            sc = src.sample(self.np_random) if isinstance(src, ScenarioFamily) else src
            options = {**(options or {}), "scenario": self.randomize.scenario_config(sc.to_config(), draw)}
        obs, info = self.inner.reset(seed=inner_seed, options=options)
        self._obs = obs
        self._had_contact = False
        self._left = math.ceil(self.scenario.n_control_steps / self.n_inner)
        self._set_render_fps()
        self._episode_end = None
        return self.schedule.reset(obs, self.inner.dt, self.inner.x_dc_scale_m), info

    def _check_action(self, action) -> np.ndarray:
        """The action as float64 of the action space's shape, by the single env's rules; only inside an
        episode (checked before the schedule or the plant is touched)."""
        if self._episode_end is not None:
            if self._episode_end == "not started":
                raise RuntimeError("step() called before reset(); call reset() first")
            raise RuntimeError(f"step() called after the episode ended ({self._episode_end}); call reset() first")
        return check_action_array("action", action, self.action_space.shape)

    def _end_episode(self, terminated: bool, truncated: bool, info: dict) -> None:
        """Record why the episode ended (the next step() must wait for reset())."""
        if terminated:
            self._episode_end = f"terminated ({info.get('termination_reason')})"
        elif truncated:
            self._episode_end = f"truncated at duration_s = {self.scenario.duration_s!r} s"

    def step(self, action):
        a = self._check_action(action)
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
        self._left -= 1
        self._end_episode(terminated, truncated, info)
        terms = {"reward_tracking": track / n, "reward_safety": safety / n, "reward_contact": contact / n,
                 "reward_terminal": self._terminal_reward(max(self._left, 0)) if terminated else 0.0}
        info = {**info, **terms, **self._step_info()}
        return self.schedule.features(), sum(terms.values()), terminated, truncated, info

    def _terminal_reward(self, decisions_left: int) -> float:
        """The reward of a terminating decision: the worst the decisions left could have earned."""
        return -WORST_DECISION_REWARD * decisions_left

    def _step_info(self) -> dict:
        """What a step adds to ``info``: the schedule's internal signals."""
        return self.schedule.trace()

    def render(self):
        return self.inner.render()

    def close(self):
        self.inner.close()
