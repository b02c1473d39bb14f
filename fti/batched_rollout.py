"""Many episodes at once on the batched plant: :func:`run_episodes` gives, for N
(controller, scenario, seed) episodes, exactly the traces :func:`fti.rollout.run_episode`
gives one by one (``tests/test_batched_rollout.py`` checks it bit for bit).

The N arms step together in one :class:`fti_env.vector_env.ForceTrackingVectorEnv`
(sub-env i reset with seed ``seeds[i]`` on ``scenarios[i]``); each controller is its
own object, acting on its own observation row, so any controller or learned policy
runs unchanged. A sub-env whose episode has ended idles (its next-step autoreset
and later steps are ignored) until the batch's longest episode ends. All episodes
of one call share the control and physics rates.
"""

from __future__ import annotations

import numpy as np

from fti.rollout import INFO_KEYS, Trace
from fti_env.scenario import Scenario
from fti_env.validation import ConfigError
from fti_env.vector_env import ForceTrackingVectorEnv


def run_episodes(controllers: list, scenarios: list[Scenario], seeds: list[int], nthread: int = 1) -> list[Trace]:
    """One trace per (controller, scenario, seed), as ``run_episode(env, controller, seed, scenario)``."""
    n = len(controllers)
    if n == 0 or len(scenarios) != n or len(seeds) != n:
        raise ConfigError(f"episodes: need as many controllers, scenarios and seeds (>= 1), got "
                          f"{n}, {len(scenarios)}, {len(seeds)}")
    venv = ForceTrackingVectorEnv(n, scenario=list(scenarios), nthread=nthread)
    obs, info = venv.reset(seed=[int(s) for s in seeds])
    rows = [{k: [info[k][i].item()] for k in INFO_KEYS} for i in range(n)]
    extra: list[dict[str, list]] = [{} for _ in range(n)]
    totals = [0.0] * n
    reasons: list[str | None] = [None] * n
    for i, c in enumerate(controllers):
        c.reset(venv.period_s, venv.x_dc_scale_m)
    live = np.ones(n, bool)
    actions = np.zeros((n, 1), np.float32)
    k = 0
    while live.any():
        for i in np.flatnonzero(live):
            actions[i] = controllers[i].act(obs[i])
        obs, rewards, terminated, truncated, info = venv.step(actions)
        k += 1
        for i in np.flatnonzero(live):
            totals[i] += float(rewards[i])
            for key in INFO_KEYS:
                rows[i][key].append(info[key][i].item())
            c = controllers[i]
            if hasattr(c, "trace"):
                for key, value in c.trace().items():
                    extra[i].setdefault(key, [np.nan]).append(value)
            if terminated[i] or truncated[i]:
                if terminated[i]:
                    reasons[i] = info["termination_reason"][i]
                live[i] = False
                actions[i] = 0.0
    traces = []
    for i in range(n):
        sc = venv.scenarios[i]
        signals = {key: np.asarray(v, dtype=float) for key, v in rows[i].items()}
        signals.update({f"ctrl_{key}": np.asarray(v, dtype=float) for key, v in extra[i].items()})
        traces.append(Trace(scenario=sc.name, signals=signals, termination_reason=reasons[i], x_d_m=sc.x_d_m,
                            reward=totals[i], spec=sc))
    venv.close()
    return traces
