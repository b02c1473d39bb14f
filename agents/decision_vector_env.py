"""The agents' decision envs (:class:`agents.decision_env.DecisionEnv`: ``FTI/GainTuning-v1``,
``FTI/Residual-v0``) as native Gymnasium vector envs over the batched plant.

Sub-env i is the single decision env with seed s + i, bit for bit
(``tests/test_decision_vector_env.py``): its own *schedule* object (the law and
features the policy acts through, the same class the single env and
:class:`agents.policy_controller.PolicyController` run) acts on its own
observation row at every control step, while the N arms step together in one
:class:`fti_env.vector_env.ForceTrackingVectorEnv`. A sub-env whose episode ends
inside a decision window stops stepping for the rest of that window, as the
single env breaks out of it. Next-step autoreset, Gymnasium's seeding (s + i),
info as a dict of arrays with ``_key`` masks.

Not batched: ``randomize`` (domain randomisation changes each plant's model and
gains per episode) and ``reset(options={"scenario": ...})``; both are refused.
"""

from __future__ import annotations

import math
from typing import Any, Callable

import numpy as np
from gymnasium import spaces
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from agents.decision_env import WORST_DECISION_REWARD
from fti_env.safety import SAFETY_FACTOR
from fti_env.validation import ConfigError, as_int
from fti_env.vector_env import ForceTrackingVectorEnv, sub_env_seeds


class DecisionVectorEnv(VectorEnv):
    """N decision envs of one schedule kind on the batched plant (see the module docstring)."""

    metadata = {"render_modes": [], "autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(self, num_envs: int, make_schedule: Callable[[], Any], scenario: Any = "random/train",
                 randomize: dict | None = None, render_mode: str | None = None, nthread: int = 1):
        n = self.num_envs = as_int("num_envs", num_envs, low=1)
        if randomize:
            raise ConfigError("randomize: domain randomisation is not batched; use gymnasium.make (or SB3's "
                              "DummyVecEnv) for randomised training")
        if render_mode is not None:
            raise ConfigError(f"render_mode: the vector env does not render, got {render_mode!r}")
        self.render_mode = None
        self.plant = ForceTrackingVectorEnv(n, scenario=scenario, nthread=nthread)
        self.schedules = [make_schedule() for _ in range(n)]
        s0 = self.schedules[0]
        self.n_inner = s0.n
        self.single_action_space = spaces.Box(-1.0, 1.0, shape=s0.action_shape, dtype=np.float32)
        self.single_observation_space = spaces.Box(-np.inf, np.inf, shape=s0.observation_shape, dtype=np.float32)
        self.action_space = batch_space(self.single_action_space, n)
        self.observation_space = batch_space(self.single_observation_space, n)
        self._rngs: list = [None] * n
        self._seeds: list = [None] * n
        self._obs = None  # the plant's last observation per sub-env
        self._features = np.zeros((n, *s0.observation_shape), np.float32)
        self._had_contact = np.zeros(n, bool)
        self._left = np.zeros(n, np.int64)
        self._autoreset = np.zeros(n, bool)
        self._started = False

    # ------------------------------------------------------------------ API
    def reset(self, *, seed: int | list | None = None, options: dict | None = None):
        n = self.num_envs
        seeds = sub_env_seeds(seed, n)
        mask = np.ones(n, bool)
        if options is not None:
            if not isinstance(options, dict) or set(options) - {"reset_mask"}:
                raise ConfigError(f"options: the decision vector env takes only 'reset_mask', got {options!r}")
            mask = np.asarray(options["reset_mask"])
            if mask.shape != (n,) or mask.dtype != np.bool_ or not mask.any():
                raise ConfigError(f"options.reset_mask: expected a bool array of shape ({n},) with a True, "
                                  f"got {options['reset_mask']!r}")
        info = self._reset(mask, seeds)
        self._started = True
        return self._features.copy(), info

    def _reset(self, mask: np.ndarray, seeds: list) -> dict:
        """DecisionEnv.reset for the sub-envs in ``mask``: the plant reseeded from each one's generator."""
        inner = [None] * self.num_envs
        for i in np.flatnonzero(mask):
            if seeds[i] is not None:
                self._rngs[i], self._seeds[i] = seeding.np_random(int(seeds[i]))
            elif self._rngs[i] is None:
                self._rngs[i], self._seeds[i] = seeding.np_random()
            inner[i] = int(self._rngs[i].integers(2**31 - 1))
        obs, info = self.plant.reset(seed=inner, options={"reset_mask": mask})
        self._obs = obs if self._obs is None else np.where(mask[:, None], obs, self._obs)
        p = self.plant
        for i in np.flatnonzero(mask):
            self._features[i] = self.schedules[i].reset(obs[i], p.period_s, p.x_dc_scale_m)
            self._had_contact[i] = False
            self._left[i] = math.ceil(p.scenarios[i].n_control_steps / self.n_inner)
        self._autoreset[mask] = False
        return info

    def step(self, actions):
        if not self._started:
            raise RuntimeError("step() called before reset()")
        n = self.num_envs
        a = np.asarray(actions, dtype=np.float64).reshape(n, -1)
        if a.shape != (n, *self.single_action_space.shape) or not np.all(np.isfinite(a)):
            raise ValueError(f"actions: expected {n} rows of {self.single_action_space.shape[0]} finite numbers, "
                             f"got {np.shape(actions)}")
        resetting = self._autoreset.copy()
        rewards = np.zeros(n)
        terminated = np.zeros(n, bool)
        truncated = np.zeros(n, bool)
        track, safety, contact, count = np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n, np.int64)
        final: dict[str, np.ndarray] = {}
        if resetting.any():
            reset_info = self._reset(resetting, [None] * n)
            final.update(reset_info)
        live = ~resetting
        for i in np.flatnonzero(live):
            self.schedules[i].decide(a[i])
        plant_actions = np.zeros((n, 1), np.float32)
        obs = self._obs
        while live.any():
            for i in np.flatnonzero(live):
                plant_actions[i] = self.schedules[i].act(obs[i])
            obs_p, _, term, trunc, info = self.plant.step_some(plant_actions, live)
            for i in np.flatnonzero(live):
                self.schedules[i].observe(obs_p[i])
                count[i] += 1
                f, f_d = float(info["f_true_n"][i]), float(info["f_d_n"][i])
                track[i] -= min(abs(f_d - f) / f_d, 2.0)
                safety[i] -= float(f > SAFETY_FACTOR * f_d)
                if f > 0:
                    self._had_contact[i] = True
                elif self._had_contact[i]:
                    contact[i] -= 1.0
            ended = live & (term | trunc)
            terminated |= live & term
            truncated |= live & trunc
            done_window = live & (count >= self.n_inner)
            stop = ended | done_window
            for key, value in info.items():  # the step info of each sub-env's last control step
                if key.startswith("_"):
                    continue
                mask = info["_" + key] & stop
                if not mask.any():
                    continue
                if key not in final:
                    final[key] = np.zeros(n, dtype=value.dtype) if value.dtype != object else \
                        np.full(n, None, dtype=object)
                    final["_" + key] = np.zeros(n, bool)
                final[key][mask] = value[mask]
                final["_" + key] = final["_" + key] | mask
            obs = np.where(live[:, None], obs_p, obs)
            live &= ~stop
        self._obs = obs
        stepped = ~resetting
        self._left[stepped] -= 1
        per = np.maximum(count, 1)
        terms = {"reward_tracking": np.where(stepped, track / per, 0.0),
                 "reward_safety": np.where(stepped, safety / per, 0.0),
                 "reward_contact": np.where(stepped, contact / per, 0.0),
                 "reward_terminal": np.where(terminated, -WORST_DECISION_REWARD * np.maximum(self._left, 0), 0.0)}
        for i in np.flatnonzero(stepped):
            rewards[i] = sum(terms[k][i] for k in ("reward_tracking", "reward_safety", "reward_contact",
                                                      "reward_terminal"))
            self._features[i] = self.schedules[i].features()
            for key, value in self.schedules[i].trace().items():
                if key not in final:
                    final[key] = np.zeros(n)
                    final["_" + key] = np.zeros(n, bool)
                final[key][i] = value
                final["_" + key][i] = True
        for key, value in terms.items():  # beside a resetting sub-env's reset info (which has reward_terminal)
            if key in final:
                final[key] = np.where(stepped, value, final[key])
                final["_" + key] = stepped | final["_" + key]
            else:
                final[key] = value
                final["_" + key] = stepped.copy()
        self._autoreset = terminated | truncated
        return self._features.copy(), rewards, terminated, truncated, final

    @property
    def np_random_seed(self) -> tuple:
        return tuple(self._seeds)

    def close_extras(self, **kwargs) -> None:
        self.plant.close()


def gain_tuning_v1(num_envs: int, scenario: Any = "random/train", control_steps_per_decision: int = 10,
                   randomize: dict | None = None, render_mode: str | None = None) -> DecisionVectorEnv:
    """``FTI/GainTuning-v1``'s vector_entry_point."""
    from agents.gain_tuning_v1 import GainSchedulerV1

    n = as_int("control_steps_per_decision", control_steps_per_decision, low=1)
    return DecisionVectorEnv(num_envs, lambda: GainSchedulerV1(n), scenario, randomize, render_mode)


def residual_v0(num_envs: int, scenario: Any = "random/train", base: str | None = None,
                max_correction_m: float = 0.0005, control_steps_per_decision: int = 5,
                randomize: dict | None = None, render_mode: str | None = None) -> DecisionVectorEnv:
    """``FTI/Residual-v0``'s vector_entry_point."""
    from agents.residual_v0 import DEFAULT_BASE, ResidualSchedule

    b = DEFAULT_BASE if base is None else base
    return DecisionVectorEnv(num_envs, lambda: ResidualSchedule(b, max_correction_m, control_steps_per_decision),
                             scenario, randomize, render_mode)
