"""``fti bench``: env control steps/s against the raw physics rate of the same model.

Both are measured in one process, interleaved, on the same MjModel/MjData with
the arm pressing on the spring wall (the wall actuator active): the env's
``step`` (from ``gymnasium.make``, wrappers included, and unwrapped) and a bare
``mj_step(m, d, substeps)`` loop. Each is timed ``repeats`` times; the report
gives medians and the ratio env/physics, the fraction of the physics-limited
rate that the env reaches.
"""

from __future__ import annotations

import statistics
import time

import gymnasium as gym
import mujoco
import numpy as np


def _rate(fn, n: int) -> float:
    t0 = time.perf_counter()
    fn(n)
    return n / (time.perf_counter() - t0)


def measure(scenario: str = "paper/fig6", n_steps: int = 2000, repeats: int = 7) -> dict:
    env = gym.make("FTI/ForceTracking-v0", scenario=scenario)
    u = env.unwrapped
    env.reset(seed=0)
    action = np.array([0.05], np.float32)  # x_c 1 cm behind x_d: pressing on the wall
    substeps = u.scenario.substeps

    def env_steps(n, step=env.step):
        for _ in range(n):
            _, _, term, trunc, _ = step(action)
            if term or trunc:
                env.reset(seed=0)

    def physics_steps(n, m=u.model, d=u.data):
        for _ in range(n):
            mujoco.mj_step(m, d, substeps)

    env_steps(500)  # warm up and bring the tool into contact
    rates = {"env": [], "env_unwrapped": [], "physics": []}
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
        rates["env_unwrapped"].append(_rate(lambda n: env_steps(n, step=u.step), n_steps))
    med = {k: statistics.median(v) for k, v in rates.items()}
    return {
        "scenario": scenario, "substeps": substeps, "repeats": repeats, "n_steps": n_steps,
        "env_steps_per_s": med["env"], "env_unwrapped_steps_per_s": med["env_unwrapped"],
        "physics_steps_per_s": med["physics"],
        "ratio": med["env"] / med["physics"], "ratio_unwrapped": med["env_unwrapped"] / med["physics"],
        "runs": rates,
    }


def format_report(r: dict) -> str:
    return (
        f"fti bench on {r['scenario']} ({r['substeps']} physics substeps per control step; "
        f"medians of {r['repeats']} runs of {r['n_steps']} steps)\n"
        f"  raw physics  mj_step(m, d, {r['substeps']}): {r['physics_steps_per_s']:9.0f} control steps/s\n"
        f"  env (gym.make, wrappers):     {r['env_steps_per_s']:9.0f} control steps/s   "
        f"ratio {r['ratio']:.2f}\n"
        f"  env (unwrapped):              {r['env_unwrapped_steps_per_s']:9.0f} control steps/s   "
        f"ratio {r['ratio_unwrapped']:.2f}"
    )
