"""Control steps per second of ``FTI/SurfaceTracking-v0`` beside ``FTI/ForceTracking-v0``, in one run.

``python -m fti.surface_bench [--repeats 5] [--steps 1000] [--num-envs 64] [--vector-steps 100]`` prints, for
each case, the median and the range of ``--repeats`` timed runs after one warm-up run (numba compilation,
caches), then the ratios to today's task and ``uptime``'s load. Constant actions; a single env that ends
is reset inside the timing (as a rollout would).

Cases: today's single env and vector env on ``paper/fig6``; the surface task on ``surface/plane_fig6`` (today's
task as its special case: the plane's analytic contact) and on ``surface/train`` (every surface kind: a curved
or featured row queries its surface once per control step).
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import time

import gymnasium as gym
import numpy as np

import fti_env  # noqa: F401  (registers the ids)
from fti_env.surface_tracking_v0 import SurfaceTrackingEnv, SurfaceTrackingVectorEnv


def _single(env, action, steps: int) -> float:
    env.reset(seed=0)
    t = time.perf_counter()
    for _ in range(steps):
        _, _, terminated, truncated, _ = env.step(action)
        if terminated or truncated:
            env.reset()
    return steps / (time.perf_counter() - t)


def _vector(env, action, steps: int) -> float:
    env.reset(seed=0)
    t = time.perf_counter()
    for _ in range(steps):
        env.step(action)
    return steps * env.num_envs / (time.perf_counter() - t)


def measure_surface(repeats: int = 5, steps: int = 1000, num_envs: int = 64, vector_steps: int = 100) -> dict:
    """{case: (median, min, max) control steps/s} (a vector env's rate counts every row's step), plus
    ``"ratios"`` of the surface cases to today's task's and ``"uptime"``."""
    n = num_envs
    push, push3 = np.array([-0.05], np.float32), np.array([-0.05, 0.0, 0.0], np.float32)
    cases = {
        "today single paper/fig6": lambda: _single(
            gym.make("FTI/ForceTracking-v0", scenario="paper/fig6").unwrapped, push, steps),
        "surface single surface/plane_fig6": lambda: _single(SurfaceTrackingEnv("surface/plane_fig6"), push3, steps),
        "surface single surface/train": lambda: _single(SurfaceTrackingEnv("surface/train"), np.zeros(3, np.float32),
                                                        steps),
        f"today vector N={n} paper/fig6": lambda: _vector(
            gym.make_vec("FTI/ForceTracking-v0", num_envs=n, vectorization_mode="vector_entry_point",
                         scenario="paper/fig6"), np.tile(push, (n, 1)), vector_steps),
        f"surface vector N={n} surface/plane_fig6": lambda: _vector(
            SurfaceTrackingVectorEnv(n, scenario="surface/plane_fig6"), np.tile(push3, (n, 1)), vector_steps),
        f"surface vector N={n} surface/train": lambda: _vector(
            SurfaceTrackingVectorEnv(n, scenario="surface/train"), np.zeros((n, 3), np.float32), vector_steps),
    }
    out: dict = {}
    for name, run in cases.items():
        run()
        rates = [run() for _ in range(repeats)]
        out[name] = (statistics.median(rates), min(rates), max(rates))
    single, vector = out["today single paper/fig6"][0], out[f"today vector N={n} paper/fig6"][0]
    out["ratios"] = {name: out[name][0] / (single if "single" in name else vector)
                     for name in cases if name.startswith("surface")}
    out["uptime"] = subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip()
    return out


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--steps", type=int, default=1000)
    p.add_argument("--num-envs", type=int, default=64)
    p.add_argument("--vector-steps", type=int, default=100)
    a = p.parse_args(argv)
    res = measure_surface(a.repeats, a.steps, a.num_envs, a.vector_steps)
    for name, value in res.items():
        if isinstance(value, tuple):
            print(f"{name:44s} median {value[0]:9.0f}  [{value[1]:.0f}, {value[2]:.0f}] steps/s")
    for name, r in res["ratios"].items():
        print(f"ratio {name:38s} {r:.3f}")
    print("uptime:", res["uptime"])


if __name__ == "__main__":
    main()
