"""The agents' decision envs (:class:`agents.decision_env.DecisionEnv`: ``FTI/GainTuning-v0``,
``FTI/GainTuning-v1``, ``FTI/Residual-v0``, ``FTI/Residual-v1``) as native Gymnasium vector envs over the
batched plant.

Sub-env i is the single decision env with seed s + i, bit for bit
(``tests/test_decision_vector_env.py``): the schedule (the law and features the
policy acts through) runs batched over the sub-envs (:mod:`agents.batched_schedules`,
the scalar schedule's arithmetic on arrays; one scalar schedule per sub-env where
a residual's base law has no batched form), while the N arms step together in one
:class:`fti_env.vector_env.ForceTrackingVectorEnv`. A sub-env whose episode ends
inside a decision window stops stepping for the rest of that window, as the
single env breaks out of it. Next-step autoreset, Gymnasium's seeding (s + i),
info as a dict of arrays with ``_key`` masks.

``FTI/Residual-v1`` (:class:`ResidualV1VectorEnv`) has no fixed window: a sub-env's step lasts one
control step while its boost is on and the rest of its episode (or its reward horizon) once the boost
has ended, so sub-envs take different numbers of decisions per episode. Each sub-env steps until its
own window closes, the others of the batch wait (not stepped) until the last one's has, and each
ends, is autoreset and starts its next episode on its own; the step's wall time is the longest window
in the batch.

Not batched: ``randomize`` (domain randomisation changes each plant's model and
gains per episode) and ``reset(options={"scenario": ...})``; both are refused.

Actions as the single decision env's, one row per sub-env (``(N, *action_shape)``, real finite
numbers; bool, complex, string or ``None`` entries, another shape, NaN or inf raise
``ValueError``); ``step`` before ``reset`` raises ``RuntimeError``. Pickling (and
``copy.deepcopy``) rebuilds a fresh vector env from the constructor's arguments (``EzPickle``),
which needs ``reset``; ``make_schedules`` must then be picklable (the entry points' are; a
lambda is refused with a ``TypeError`` that says so).
"""

from __future__ import annotations

import functools
import math
import pickle
from typing import Any, Callable

import numpy as np
from gymnasium import spaces
from gymnasium.utils import EzPickle, seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from agents.decision_env import WORST_DECISION_REWARD
from fti_env.safety import SAFETY_FACTOR
from fti_env.validation import ConfigError, as_int, positive
from fti_env.vector_env import ForceTrackingVectorEnv, check_action_array, sub_env_seeds


class DecisionVectorEnv(VectorEnv, EzPickle):
    """N decision envs of one schedule kind on the batched plant (see the module docstring)."""

    metadata = {"render_modes": [], "autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(self, num_envs: int, make_schedules: Callable[[int], Any], scenario: Any = "random/train",
                 randomize: dict | None = None, render_mode: str | None = None, nthread: int = 1):
        # pickled as its constructor's arguments (the plant's MuJoCo batch is not picklable)
        EzPickle.__init__(self, num_envs, make_schedules, scenario, randomize, render_mode, nthread)
        n = self.num_envs = as_int("num_envs", num_envs, low=1)
        if randomize:
            raise ConfigError("randomize: domain randomisation is not batched; use gymnasium.make (or SB3's "
                              "DummyVecEnv) for randomised training")
        if render_mode is not None:
            raise ConfigError(f"render_mode: the vector env does not render, got {render_mode!r}")
        self.render_mode = None
        self.schedule = make_schedules(n)  # validates its arguments before the plant is built
        self.plant = ForceTrackingVectorEnv(n, scenario=scenario, nthread=nthread)
        s = self.schedule
        self.n_inner = s.n
        self.single_action_space = spaces.Box(-1.0, 1.0, shape=s.action_shape, dtype=np.float32)
        low, high = s.scalar.observation_bounds()  # the single decision env's Box
        self.single_observation_space = spaces.Box(low, high, shape=s.observation_shape, dtype=np.float32)
        self.action_space = batch_space(self.single_action_space, n)
        self.observation_space = batch_space(self.single_observation_space, n)
        self._rngs: list = [None] * n
        self._seeds: list = [None] * n
        self._obs = None  # the plant's last observation per sub-env
        self._features = np.zeros((n, *s.observation_shape), np.float32)
        self._had_contact = np.zeros(n, bool)
        self._left = np.zeros(n, np.int64)
        self._autoreset = np.zeros(n, bool)
        self._started = False

    def __getstate__(self) -> dict:
        """EzPickle's state (the constructor's arguments), refused with a clear TypeError where
        ``make_schedules`` cannot be pickled (a lambda or a local function)."""
        make_schedules = self._ezpickle_args[1]
        try:
            pickle.dumps(make_schedules)
        except Exception as exc:
            raise TypeError(f"cannot pickle this {type(self).__name__}: it is rebuilt from its constructor's "
                            f"arguments, and make_schedules {make_schedules!r} cannot be pickled ({exc}); "
                            "pass a module-level function or a functools.partial of one, or build the env with "
                            "gymnasium.make_vec") from None
        return EzPickle.__getstate__(self)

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
        ids = np.flatnonzero(mask)
        for i in ids:
            if seeds[i] is not None:
                self._rngs[i], self._seeds[i] = seeding.np_random(int(seeds[i]))
            elif self._rngs[i] is None:
                self._rngs[i], self._seeds[i] = seeding.np_random()
            inner[i] = int(self._rngs[i].integers(2**31 - 1))
        obs, info = self.plant.reset(seed=inner, options={"reset_mask": mask})
        self._obs = obs if self._obs is None else np.where(mask[:, None], obs, self._obs)
        p = self.plant
        self._features[ids] = self.schedule.reset(ids, obs[ids], p.period_s, p.x_dc_scale_m)
        self._had_contact[ids] = False
        self._left[ids] = [math.ceil(p.scenarios[i].n_control_steps / self.n_inner) for i in ids]
        self._autoreset[mask] = False
        return info

    def _start_step(self, actions) -> tuple[dict, np.ndarray, np.ndarray, np.ndarray]:
        """Every step()'s opening: the action check, the autoreset of the sub-envs that ended last step and the
        decision of the others; returns (the info so far, resetting, live, stepped: live's indices)."""
        if not self._started:
            raise RuntimeError("step() called before reset(); call reset() first")
        n = self.num_envs
        a = check_action_array("actions", actions, (n, *self.single_action_space.shape))
        resetting = self._autoreset.copy()
        final: dict[str, np.ndarray] = {}
        if resetting.any():
            final.update(self._reset(resetting, [None] * n))
        live = ~resetting
        stepped = np.flatnonzero(live)
        if len(stepped):
            self.schedule.decide(stepped, a[stepped])
        return final, resetting, live, stepped

    def step(self, actions):
        final, resetting, live, stepped = self._start_step(actions)
        n = self.num_envs
        sched = self.schedule
        terminated = np.zeros(n, bool)
        truncated = np.zeros(n, bool)
        track, safety, contact, count = np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n, np.int64)
        plant_actions = np.zeros((n, 1), np.float32)
        obs = self._obs
        ids = stepped
        while len(ids):
            plant_actions[ids, 0] = sched.act(ids, obs[ids])
            obs_p, _, term, trunc, info = self.plant.step_some(plant_actions, live)
            sched.observe(ids, obs_p[ids])
            count[ids] += 1
            # DecisionEnv.step's reward terms, each sub-env's in the scalar code's order
            f, f_d = info["f_true_n"][ids], info["f_d_n"][ids]
            track[ids] -= np.minimum(np.abs(f_d - f) / f_d, 2.0)
            safety[ids] -= (f > SAFETY_FACTOR * f_d).astype(np.float64)
            touching = f > 0
            lost = ~touching & self._had_contact[ids]
            contact[ids] = np.where(lost, contact[ids] - 1.0, contact[ids])
            self._had_contact[ids] |= touching
            ended = live & (term | trunc)
            terminated |= live & term
            truncated |= live & trunc
            stop = ended | (live & (count >= self.n_inner))
            if stop.any():
                self._keep_last_info(final, info, stop)
            obs = obs_p if live.all() else np.where(live[:, None], obs_p, obs)
            live &= ~stop
            ids = np.flatnonzero(live)
        self._obs = obs
        self._left[stepped] -= 1
        per = np.maximum(count, 1)
        was_stepped = ~resetting
        terms = {"reward_tracking": np.where(was_stepped, track / per, 0.0),
                 "reward_safety": np.where(was_stepped, safety / per, 0.0),
                 "reward_contact": np.where(was_stepped, contact / per, 0.0),
                 "reward_terminal": np.where(terminated, self._terminal_reward(np.maximum(self._left, 0)), 0.0)}
        rewards = np.where(was_stepped, 0.0 + terms["reward_tracking"] + terms["reward_safety"]
                           + terms["reward_contact"] + terms["reward_terminal"], 0.0)
        self._merge_step_info(final, terms, stepped, was_stepped)
        self._autoreset = terminated | truncated
        return self._features.copy(), rewards, terminated, truncated, final

    def _merge_step_info(self, final: dict, terms: dict, stepped: np.ndarray, was_stepped: np.ndarray) -> None:
        """The stepped sub-envs' features, then the schedule's trace and the reward terms into ``final``
        (the plant's last info and, for the sub-envs reset in this step, their reset info)."""
        n = self.num_envs
        if len(stepped):
            self._features[stepped] = self.schedule.features(stepped)
            extra = self._step_info(stepped)
            for key, value in extra.items():
                if key not in final:
                    dtype = np.asarray(value).dtype
                    final[key] = np.full(n, None, dtype=object) if dtype == object else np.zeros(n, dtype)
                    final["_" + key] = np.zeros(n, bool)
                final[key][stepped] = value
                final["_" + key] = final["_" + key] | was_stepped
        for key, value in terms.items():  # beside a resetting sub-env's reset info (which has reward_terminal)
            if key in final:
                final[key] = np.where(was_stepped, value, final[key])
                final["_" + key] = was_stepped | final["_" + key]
            else:
                final[key] = value
                final["_" + key] = was_stepped.copy()

    @staticmethod
    def _keep_last_info(final: dict, info: dict, stop: np.ndarray) -> None:
        """The plant's step info of the sub-envs in ``stop`` (each one's last control step of this decision)."""
        n = len(stop)
        for key, value in info.items():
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

    def _terminal_reward(self, decisions_left: np.ndarray) -> np.ndarray:
        """DecisionEnv._terminal_reward: the worst the decisions left could have earned."""
        return -WORST_DECISION_REWARD * decisions_left

    def _step_info(self, ids: np.ndarray) -> dict:
        """What a step adds to ``info`` for the sub-envs ``ids`` (DecisionEnv._step_info): the schedule's trace."""
        return self.schedule.trace(ids)

    @property
    def np_random_seed(self) -> tuple:
        return tuple(self._seeds)

    def close_extras(self, **kwargs) -> None:
        self.plant.close()


# the entry points' make_schedules: module-level functions (under functools.partial), so the envs pickle
def _gain_v1_schedules(control_steps_per_decision: int, n: int):
    from agents.batched_schedules import BatchedGainSchedulerV1

    return BatchedGainSchedulerV1(n, control_steps_per_decision)


def _gain_v0_schedules(control_steps_per_decision: int, n: int):
    from agents.batched_schedules import BatchedGainScheduler

    return BatchedGainScheduler(n, control_steps_per_decision)


def _residual_v0_schedules(base: str, max_correction_m: float, control_steps_per_decision: int, n: int):
    from agents.batched_schedules import residual
    from agents.residual_v0 import ResidualSchedule

    return residual(n, lambda: ResidualSchedule(base, max_correction_m, control_steps_per_decision))


def gain_tuning_v1(num_envs: int, scenario: Any = "random/train", control_steps_per_decision: int = 10,
                   randomize: dict | None = None, render_mode: str | None = None,
                   nthread: int = 1) -> DecisionVectorEnv:
    """``FTI/GainTuning-v1``'s vector_entry_point (``nthread``: the plant's physics threads)."""
    return DecisionVectorEnv(num_envs, functools.partial(_gain_v1_schedules, control_steps_per_decision),
                             scenario, randomize, render_mode, nthread)


class GainTuningV0VectorEnv(DecisionVectorEnv):
    """``FTI/GainTuning-v0`` (:class:`agents.gain_tuning_v0.GainTuningEnv`): v0's fixed terminal penalty and
    the gains in force in ``info["gains"]`` (a dict per sub-env, an object array)."""

    def _terminal_reward(self, decisions_left: np.ndarray) -> np.ndarray:
        from agents.gain_tuning_v0 import TERMINAL_PENALTY

        return np.full(len(decisions_left), -TERMINAL_PENALTY)

    def _step_info(self, ids: np.ndarray) -> dict:
        gains = np.empty(len(ids), dtype=object)
        gains[:] = [self.schedule.gains[i].to_dict() for i in ids]
        return {"gains": gains}


def gain_tuning_v0(num_envs: int, scenario: Any = "random/train", control_steps_per_decision: int = 10,
                   render_mode: str | None = None, nthread: int = 1) -> GainTuningV0VectorEnv:
    """``FTI/GainTuning-v0``'s vector_entry_point (``nthread``: the plant's physics threads)."""
    return GainTuningV0VectorEnv(num_envs, functools.partial(_gain_v0_schedules, control_steps_per_decision),
                                 scenario, None, render_mode, nthread)


def residual_v0(num_envs: int, scenario: Any = "random/train", base: str | None = None,
                max_correction_m: float = 0.0005, control_steps_per_decision: int = 5,
                randomize: dict | None = None, render_mode: str | None = None, nthread: int = 1) -> DecisionVectorEnv:
    """``FTI/Residual-v0``'s vector_entry_point (``nthread``: the plant's physics threads)."""
    from agents.residual_v0 import DEFAULT_BASE

    b = DEFAULT_BASE if base is None else base
    return DecisionVectorEnv(num_envs, functools.partial(_residual_v0_schedules, b, max_correction_m,
                                                         control_steps_per_decision),
                             scenario, randomize, render_mode, nthread)


class ResidualV1VectorEnv(DecisionVectorEnv):
    """``FTI/Residual-v1`` (:class:`agents.residual_v1.ResidualV1Env`) on the batched plant: one scalar
    :class:`agents.residual_v1.BoostSchedule` per sub-env, each sub-env's step running until its own
    window closes (the boost's next decision, the episode's end or the reward's horizon), its reward
    terms the single env's arithmetic sub-env by sub-env. An episode ends with ``terminated`` (never
    ``truncated``), as the single env's."""

    def __init__(self, num_envs: int, scenario: Any = "random/train", base: str | None = None, boost: bool = True,
                 max_boost_s: float = 0.1, horizon_s: float | None = None, randomize: dict | None = None,
                 render_mode: str | None = None, nthread: int = 1):
        from agents.residual_v1 import DEFAULT_BASE

        self.horizon_s = None if horizon_s is None else positive("horizon_s", horizon_s)
        b = DEFAULT_BASE if base is None else base
        super().__init__(num_envs, functools.partial(_residual_v1_schedules, b, boost, max_boost_s), scenario,
                         randomize, render_mode, nthread)
        EzPickle.__init__(self, num_envs, scenario, base, boost, max_boost_s, horizon_s, randomize, render_mode,
                          nthread)
        n = self.num_envs
        self._inv_ms = np.zeros(n)  # 1 / RMS(f_d)^2 of each sub-env's episode
        self._n_h = np.zeros(n, np.int64)  # the control steps to the reward's horizon
        self._k = np.zeros(n, np.int64)  # control steps played
        self._return = np.zeros(n)
        self._first = np.zeros(n)  # the t = 0 sample's reward term, paid with the first decision

    def __getstate__(self) -> dict:
        return EzPickle.__getstate__(self)  # the constructor's arguments, all picklable

    def _reset(self, mask: np.ndarray, seeds: list) -> dict:
        """ResidualV1Env.reset's per-episode numbers for the sub-envs in ``mask``, beside the base reset."""
        info = super()._reset(mask, seeds)
        for i in np.flatnonzero(mask).tolist():
            sc = self.plant.scenarios[i]
            self._inv_ms[i] = inv_ms = 1.0 / sc.f_d_rms_n() ** 2
            n = sc.n_control_steps
            self._n_h[i] = n if self.horizon_s is None else min(n, math.ceil(self.horizon_s * sc.control_hz - 1e-9))
            self._k[i] = 0
            self._return[i] = 0.0
            self._first[i] = -(float(info["f_d_n"][i]) - float(info["f_true_n"][i])) ** 2 * inv_ms
        return info

    def step(self, actions):
        from agents.residual_v1 import FLOOR_NRMSE

        final, resetting, live, stepped = self._start_step(actions)
        n = self.num_envs
        sched = self.schedule
        failed = np.zeros(n, bool)  # terminated by the plant (safety limit, divergence, ...)
        ended = np.zeros(n, bool)  # the RL episode's end: the plant's end or the reward's horizon
        track = np.where(live, self._first, 0.0)
        self._first[stepped] = 0.0
        plant_actions = np.zeros((n, 1), np.float32)
        obs = self._obs
        ids = stepped
        while len(ids):
            plant_actions[ids, 0] = sched.act(ids, obs[ids])
            obs_p, _, term, trunc, info = self.plant.step_some(plant_actions, live)
            sched.observe(ids, obs_p[ids])
            self._k[ids] += 1
            f_d, f = info["f_d_n"], info["f_true_n"]
            for i in ids.tolist():  # ResidualV1Env.step's arithmetic, sub-env by sub-env
                track[i] -= (float(f_d[i]) - float(f[i])) ** 2 * self._inv_ms[i]
            failed |= live & term
            done = live & (term | trunc | (self._k >= self._n_h))
            ended |= done
            stop = done | (live & sched.deciding)  # the window closes: the episode ends, or the next decision
            if stop.any():
                self._keep_last_info(final, info, stop)
            obs = obs_p if live.all() else np.where(live[:, None], obs_p, obs)
            live &= ~stop
            ids = np.flatnonzero(live)
        self._obs = obs
        terminal = np.zeros(n)
        for i in stepped.tolist():
            self._return[i] += track[i]
            if failed[i]:  # down to the score floor's return, never above 0
                terminal[i] = min(0.0, -(int(self._n_h[i]) + 1) * FLOOR_NRMSE**2 - self._return[i])
            self._return[i] += terminal[i]
        was_stepped = ~resetting
        terms = {"reward_tracking": np.where(was_stepped, track, 0.0), "reward_terminal": terminal}
        rewards = np.where(was_stepped, track + terminal, 0.0)
        self._merge_step_info(final, terms, stepped, was_stepped)
        self._autoreset = ended
        return self._features.copy(), rewards, ended, np.zeros(n, bool), final


def _residual_v1_schedules(base: str, boost: bool, max_boost_s: float, n: int):
    from agents.batched_schedules import PerEnvSchedules
    from agents.residual_v1 import BoostSchedule

    return PerEnvSchedules(n, functools.partial(BoostSchedule, base, boost, max_boost_s))


def residual_v1(num_envs: int, scenario: Any = "random/train", base: str | None = None, boost: bool = True,
                max_boost_s: float = 0.1, horizon_s: float | None = None, randomize: dict | None = None,
                render_mode: str | None = None, nthread: int = 1) -> ResidualV1VectorEnv:
    """``FTI/Residual-v1``'s vector_entry_point (``nthread``: the plant's physics threads)."""
    return ResidualV1VectorEnv(num_envs, scenario, base, boost, max_boost_s, horizon_s, randomize, render_mode,
                               nthread)
