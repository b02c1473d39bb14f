"""``fti bench``: env control steps/s against the raw physics rate of the same model.

Everything is measured in one process, interleaved round by round, with the
arm pressing on the spring wall (the wall actuator active):

- ``raw_physics_steps_per_s``: a bare ``mj_step(m, d, substeps)`` loop on the
  single env's MjModel/MjData, one thread: the physics limit of one core;
- ``env_steps_per_s``: the single env's ``step`` from ``gymnasium.make``
  (wrappers included), and ``env_unwrapped_steps_per_s`` without them;
- ``vector_env_steps_per_s``: the vector env (:mod:`fti_env.vector_env`) with N
  sub-envs, sub-env control steps summed, for each N, its physics on
  ``nthread`` threads.

Each is timed ``repeats`` times; the report gives medians and each rate's ratio to
the raw physics rate of the same rounds (the fraction of one core's physics
limit reached; on c cores the vector env can reach up to about c). The machine is
shared, so only ratios measured in one run mean anything.
"""

from __future__ import annotations

import os
import statistics
import time

import gymnasium as gym
import mujoco
import numpy as np

from fti_env.validation import ConfigError, as_int
from fti_env.vector_env import ForceTrackingVectorEnv

NUM_ENVS = (1, 8, 32, 128)
ACTION = 0.05  # x_c 1 cm behind x_d: pressing on the wall


def _rate(fn, n: int) -> float:
    t0 = time.perf_counter()
    fn(n)
    return n / (time.perf_counter() - t0)


def measure(scenario: str = "paper/fig6", n_steps: int = 2000, repeats: int = 7,
            num_envs=NUM_ENVS, nthread: int | None = None) -> dict:
    n_steps = as_int("steps", n_steps, low=1)
    repeats = as_int("repeats", repeats, low=1)
    if not isinstance(num_envs, (list, tuple)) or not num_envs:
        raise ConfigError(f"num_envs: expected a non-empty list of sub-env counts, got {num_envs!r}")
    num_envs = [as_int("num_envs", n, low=1) for n in num_envs]
    nthread = as_int("threads", (os.cpu_count() or 1) if nthread is None else nthread, low=1)
    env = gym.make("FTI/ForceTracking-v0", scenario=scenario)
    u = env.unwrapped
    env.reset(seed=0)
    action = np.array([ACTION], np.float32)
    substeps = u.scenario.substeps

    def env_steps(n, step=env.step):
        for _ in range(n):
            _, _, term, trunc, _ = step(action)
            if term or trunc:
                env.reset(seed=0)

    def physics_steps(n, m=u.model, d=u.data):
        for _ in range(n):
            mujoco.mj_step(m, d, substeps)

    vecs = {}
    for n in num_envs:
        v = ForceTrackingVectorEnv(n, scenario=scenario, nthread=nthread)
        v.reset(seed=0)
        vecs[n] = (v, np.full((n, 1), ACTION, np.float32))

    def vector_steps(total, n):
        v, a = vecs[n]
        for _ in range(max(1, total // n)):
            v.step(a)  # ends are autoreset inside
        return max(1, total // n) * n

    env_steps(500)  # warm up and bring the tool into contact
    for n in num_envs:
        vector_steps(max(200 * n, 500), n)
    rates: dict = {"physics": [], "env": [], "env_unwrapped": [], **{f"vector_{n}": [] for n in num_envs}}
    for _ in range(repeats):
        env.reset(seed=0)
        env_steps(200)
        rates["env"].append(_rate(env_steps, n_steps))
        state = (u.data.qpos.copy(), u.data.qvel.copy(), u.data.time)
        rates["physics"].append(_rate(physics_steps, n_steps))
        u.data.qpos[:], u.data.qvel[:], u.data.time = state
        mujoco.mj_forward(u.model, u.data)
        env.reset(seed=0)
        env_steps(200)
        rates["env_unwrapped"].append(_rate(lambda k: env_steps(k, step=u.step), n_steps))
        for n in num_envs:
            t0 = time.perf_counter()
            done = vector_steps(max(n_steps, 4 * n), n)
            rates[f"vector_{n}"].append(done / (time.perf_counter() - t0))
    med = {k: statistics.median(v) for k, v in rates.items()}
    raw = med["physics"]
    vec = {str(n): med[f"vector_{n}"] for n in num_envs}
    ratio_vec = {k: r / raw for k, r in vec.items()}
    best = max(ratio_vec, key=ratio_vec.get)
    return {
        "scenario": scenario, "substeps": substeps, "repeats": repeats, "n_steps": n_steps, "nthread": nthread,
        "cpu_count": os.cpu_count(), "load_average_1min": os.getloadavg()[0],
        "raw_physics_steps_per_s": raw,
        "env_steps_per_s": med["env"], "env_unwrapped_steps_per_s": med["env_unwrapped"],
        "vector_env_steps_per_s": vec,
        "ratio_env": med["env"] / raw, "ratio_env_unwrapped": med["env_unwrapped"] / raw,
        "ratio_vector_env": ratio_vec, "best_vector_num_envs": int(best), "best_vector_ratio": ratio_vec[best],
        "runs": rates,
    }


def format_report(r: dict) -> str:
    lines = [
        f"fti bench on {r['scenario']} ({r['substeps']} physics substeps per control step; "
        f"medians of {r['repeats']} interleaved runs; {r['cpu_count']} CPUs, load {r['load_average_1min']:.1f})",
        f"  raw physics  mj_step(m, d, {r['substeps']}), 1 thread: {r['raw_physics_steps_per_s']:9.0f} control steps/s",
        f"  env (gym.make, wrappers):     {r['env_steps_per_s']:9.0f} control steps/s   ratio {r['ratio_env']:.2f}",
        f"  env (unwrapped):              {r['env_unwrapped_steps_per_s']:9.0f} control steps/s   "
        f"ratio {r['ratio_env_unwrapped']:.2f}",
    ]
    for n, rate in r["vector_env_steps_per_s"].items():
        lines.append(f"  vector env, {int(n):4d} sub-envs:  {rate:9.0f} control steps/s   "
                     f"ratio {r['ratio_vector_env'][n]:.2f}  ({r['nthread']} physics threads)")
    return "\n".join(lines)


def measure_ppo(scenario: str = "random/train", n_envs=(1, 8), rollout: int = 1024, updates: int = 3,
                repeats: int = 3) -> dict:
    """PPO decisions (env steps) per second on ``FTI/ForceTracking-v0``, timing ``learn`` over ``updates``
    rollouts of ``rollout`` decisions each (the same hyperparameters at every n_envs; n_steps =
    rollout / n_envs), interleaved ``repeats`` times: n_envs = 1 on SB3's DummyVecEnv over the single env,
    n_envs > 1 on the vector env through :mod:`agents.sb3_vec_env`."""
    from stable_baselines3 import PPO
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import DummyVecEnv

    import torch

    from agents.sb3_vec_env import make_sb3_vec_env

    torch.set_num_threads(1)  # one learner thread: torch's pool fights the physics threads on a small machine
    if not isinstance(n_envs, (list, tuple)) or not n_envs:
        raise ConfigError(f"n_envs: expected a non-empty list, got {n_envs!r}")
    n_envs = [as_int("n_envs", n, low=1) for n in n_envs]
    rollout = as_int("rollout", rollout, low=max(n_envs))
    updates, repeats = as_int("updates", updates, low=1), as_int("repeats", repeats, low=1)
    models = {}
    for n in n_envs:
        kwargs = {"scenario": scenario}
        venv = (make_vec_env("FTI/ForceTracking-v0", n_envs=1, seed=0, env_kwargs=kwargs, vec_env_cls=DummyVecEnv)
                if n == 1 else make_sb3_vec_env("FTI/ForceTracking-v0", n_envs=n, seed=0, env_kwargs=kwargs))
        models[n] = PPO("MlpPolicy", venv, n_steps=rollout // n, batch_size=256, n_epochs=10, seed=0, device="cpu",
                        policy_kwargs={"net_arch": [64, 64]}, verbose=0)
        models[n].learn(rollout // n * n)  # warm up
    rates: dict[str, list] = {str(n): [] for n in n_envs}
    for _ in range(repeats):
        for n, model in models.items():
            steps = rollout // n * n * updates
            t0 = time.perf_counter()
            model.learn(steps, reset_num_timesteps=False)
            rates[str(n)].append(steps / (time.perf_counter() - t0))
    med = {k: statistics.median(v) for k, v in rates.items()}
    base = med[str(n_envs[0])]
    return {"scenario": scenario, "rollout": rollout, "updates": updates, "repeats": repeats,
            "ppo_decisions_per_s": med, "ratio_to_first": {k: v / base for k, v in med.items()}, "runs": rates}


if __name__ == "__main__":  # python -m fti.bench: the PPO measurement (fti bench times the envs)
    import json

    print(json.dumps(measure_ppo()))
