"""Run one episode of a controller on an env and record what happened.

A controller is anything with ``reset(dt_s, x_dc_scale_m)`` and ``act(obs) ->
action`` (see ``baselines.controller``; learned policies are wrapped to the
same interface), optionally ``trace() -> dict`` of internal signals such as
the target stiffness k(t). Only observations reach the controller: the true
k_e and x_e in ``info`` are recorded for metrics and plots.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fti_env.scenario import Scenario

INFO_KEYS = ("t_s", "f_true_n", "f_measured_n", "f_d_n", "k_e_n_per_m", "x_e_m", "penetration_m", "x_m", "s_m",
             "x_c_m", "x_dc_m")


@dataclass
class Trace:
    """Per-control-step arrays of one episode (SI units, as in the env's info)."""

    scenario: str
    signals: dict[str, np.ndarray]
    termination_reason: str | None
    x_d_m: float
    reward: float
    spec: Scenario | None = None  # the concrete scenario played (a family's draw), when known

    def __getitem__(self, key: str) -> np.ndarray:
        return self.signals[key]


def run_episode(env, controller, seed: int | None = None, scenario=None, frame_every: int = 0,
                frames: list | None = None) -> Trace:
    """Roll out ``controller`` on ``env`` (a gymnasium env) until termination or truncation.

    ``scenario`` swaps the env's scenario for this episode (``reset(options=...)``);
    with ``frame_every > 0`` every n-th step's ``env.render()`` is appended to ``frames``.
    """
    options = None if scenario is None else {"scenario": scenario}
    obs, info = env.reset(seed=seed, options=options)
    u = env.unwrapped
    controller.reset(u.dt, u.x_dc_scale_m)
    rows = {k: [info[k]] for k in INFO_KEYS}
    extra: dict[str, list] = {}
    total = 0.0
    reason = None
    k = 0
    while True:
        action = controller.act(obs)
        obs, r, terminated, truncated, info = env.step(action)
        total += r
        k += 1
        for key in INFO_KEYS:
            rows[key].append(info[key])
        if hasattr(controller, "trace"):
            for key, value in controller.trace().items():
                extra.setdefault(key, [np.nan]).append(value)
        if frame_every and frames is not None and k % frame_every == 0:
            frames.append(env.render())
        if terminated or truncated:
            reason = info.get("termination_reason")
            break
    signals = {k: np.asarray(v, dtype=float) for k, v in rows.items()}
    signals.update({f"ctrl_{k}": np.asarray(v, dtype=float) for k, v in extra.items()})
    sc = u.scenario
    return Trace(scenario=sc.name, signals=signals, termination_reason=reason, x_d_m=sc.x_d_m, reward=total,
                 spec=sc)
