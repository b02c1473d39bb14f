"""Many episodes at once on the batched plant: :func:`run_episodes` gives, for N
(controller, scenario, seed) episodes, exactly the traces :func:`fti.rollout.run_episode`
gives one by one (``tests/test_batched_rollout.py`` checks it bit for bit).

The N arms step together in one :class:`fti_env.vector_env.ForceTrackingVectorEnv`
(sub-env i reset with seed ``seeds[i]`` on ``scenarios[i]``). Only the sub-envs whose
episode is still running are stepped (``step_some``): an ended one costs nothing
until the batch's longest episode ends. Each step's info is recorded as whole rows
(one copy per key per step, into a (steps + 1, N) buffer per key); each episode's
trace is its column, cut at its length.

Controllers: the controllers of one law and gains act together as that law built
with one row per episode (:class:`baselines.controller.Controller`: one numpy call
per operation for all of them, a row's numbers those of the law alone); so do the episodes of one
learned policy (:func:`agents.batched_policy.batched_policy`: its schedule batched,
its decisions on one control step normalised together and predicted row by row, bit
for bit a ``PolicyController`` per episode); any other controller is its own object,
acting on its own observation row, unchanged.
All episodes of one call share the control and physics rates.
"""

from __future__ import annotations

import numpy as np

from agents.batched_policy import batched_policy
from agents.policy_controller import PolicyController
from baselines.controller import Controller
from fti.rollout import INFO_KEYS, Trace
from fti_env.scenario import Scenario
from fti_env.validation import ConfigError
from fti_env.vector_env import ForceTrackingVectorEnv


class _PerEnv:
    """Controllers that are not a :class:`baselines.controller.Controller` nor a learned policy: one ``act``
    (and ``trace``) call each per step."""

    def __init__(self, controllers: list):
        self.controllers = controllers
        self.has_trace = any(hasattr(c, "trace") for c in controllers)

    def act_rows(self, idx: np.ndarray, obs: np.ndarray) -> np.ndarray:
        cs = self.controllers
        return np.array([cs[j].act(o)[0] for j, o in zip(idx.tolist(), obs)], np.float32)

    def trace_each(self, idx: np.ndarray) -> list[dict]:
        """Each controller's own ``trace()`` (its keys may differ from the others')."""
        cs = self.controllers
        return [cs[j].trace() if hasattr(cs[j], "trace") else {} for j in idx.tolist()] if self.has_trace else []


def _laws(controllers: list, dt_s: float, x_dc_scale_m: float) -> list[tuple[np.ndarray, object]]:
    """(member sub-envs, law) pairs: the controllers of one law and gains as that law with one row per member,
    the episodes of one learned policy (``PolicyController.batch_key``) as one batched policy (each reset for
    the episode), the rest one by one."""
    by_law: dict[tuple, list[int]] = {}
    for i, c in enumerate(controllers):
        key = ("policy", *c.batch_key) if isinstance(c, PolicyController) else (type(c), getattr(c, "gains", None))
        by_law.setdefault(key, []).append(i)
    laws, rest = [], []
    for members in by_law.values():
        c0 = controllers[members[0]]
        if isinstance(c0, PolicyController):
            law = batched_policy(c0, len(members))
        elif isinstance(c0, Controller):
            law = type(c0)(c0.gains, num_envs=len(members))
        else:
            rest += members
            continue
        law.reset_rows(np.arange(len(members)), dt_s, x_dc_scale_m)
        laws.append((np.array(members), law))
    if rest:
        rest.sort()
        laws.append((np.array(rest), _PerEnv([controllers[i] for i in rest])))
    return laws


def _extra_row(extra: dict, has_extra: dict, key: str, n_max: int, n: int) -> np.ndarray:
    """The (steps + 1, N) buffer of controller signal ``key`` (NaN until recorded)."""
    if key not in extra:
        extra[key] = np.full((n_max + 1, n), np.nan)
        has_extra[key] = np.zeros(n, bool)
    return extra[key]


def run_episodes(controllers: list, scenarios: list[Scenario], seeds: list[int], nthread: int = 1,
                 progress=None) -> list[Trace]:
    """One trace per (controller, scenario, seed), as ``run_episode(env, controller, seed, scenario)``.

    ``progress(episodes)``, if given, is called every 100 steps and at the end with the episodes done since
    its last call, counted in fractions (each step of an episode of n steps is 1 / n; an episode that ends
    early counts its rest then); the calls sum to N."""
    n = len(controllers)
    if n == 0 or len(scenarios) != n or len(seeds) != n:
        raise ConfigError(f"episodes: need as many controllers, scenarios and seeds (>= 1), got "
                          f"{n}, {len(scenarios)}, {len(seeds)}")
    venv = ForceTrackingVectorEnv(n, scenario=list(scenarios), nthread=nthread)
    obs, info = venv.reset(seed=[int(s) for s in seeds])
    for c in controllers:
        c.reset(venv.period_s, venv.x_dc_scale_m)
    laws = _laws(controllers, venv.period_s, venv.x_dc_scale_m)
    n_max = int(max(sc.n_control_steps for sc in venv.scenarios))
    rows = {key: np.empty((n_max + 1, n)) for key in INFO_KEYS}  # row k: every sub-env's value after step k
    for key in INFO_KEYS:
        rows[key][0] = info[key]
    extra: dict[str, np.ndarray] = {}  # ctrl_<key>: (n_max + 1, n), NaN where not recorded
    has_extra: dict[str, np.ndarray] = {}  # the sub-envs whose controller traces that key
    totals = np.zeros(n)
    lengths = np.zeros(n, np.int64)
    reasons: list[str | None] = [None] * n
    live = np.ones(n, bool)
    actions = np.zeros((n, 1), np.float32)
    per_step = 1.0 / np.array([sc.n_control_steps for sc in venv.scenarios], dtype=float)
    reported = 0.0
    k = 0
    while True:
        stepping = []
        for members, law in laws:
            on = live[members]
            idx = np.arange(len(members)) if on.all() else np.flatnonzero(on)
            if len(idx):
                ids = members[idx]
                actions[ids, 0] = law.act_rows(idx, obs[ids])
                stepping.append((ids, idx, law))
        obs, rewards, terminated, truncated, info = venv.step_some(actions, live)
        k += 1
        for key in INFO_KEYS:
            rows[key][k] = info[key]
        totals[live] += rewards[live]
        for ids, idx, law in stepping:
            if isinstance(law, _PerEnv):
                for i, values in zip(ids.tolist(), law.trace_each(idx)):
                    for key, v in values.items():
                        _extra_row(extra, has_extra, key, n_max, n)[k, i] = v
                        has_extra[key][i] = True
            else:
                for key, v in law.trace_rows(idx).items():
                    _extra_row(extra, has_extra, key, n_max, n)[k, ids] = v
                    has_extra[key][ids] = True
        ended = live & (terminated | truncated)
        if ended.any():
            for i in np.flatnonzero(ended).tolist():
                if terminated[i]:
                    reasons[i] = info["termination_reason"][i]
                lengths[i] = k
            live &= ~ended
            actions[ended] = 0.0
            if not live.any():
                break
        if progress is not None and k % 100 == 0:
            done = float(np.minimum(k * per_step, 1.0)[live].sum() + (n - live.sum()))
            progress(done - reported)
            reported = done
    if progress is not None:
        progress(n - reported)
    traces = []
    for i in range(n):
        sc = venv.scenarios[i]
        signals = {key: rows[key][: lengths[i] + 1, i].copy() for key in INFO_KEYS}
        signals.update({f"ctrl_{key}": v[: lengths[i] + 1, i].copy() for key, v in extra.items() if has_extra[key][i]})
        traces.append(Trace(scenario=sc.name, signals=signals, termination_reason=reasons[i], x_d_m=sc.x_d_m,
                            reward=float(totals[i]), spec=sc))
    venv.close()
    return traces
