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
from pathlib import Path

import gymnasium as gym
import mujoco
import numpy as np

from fti.provenance import record
from fti_env.validation import ConfigError, as_int
from fti_env.vector_env import ForceTrackingVectorEnv

NUM_ENVS = (1, 8, 32, 128, 512, 1024)  # the best ratio is at the large batches, where the per-step Python is amortised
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
            done = vector_steps(max(n_steps, 20 * n), n)  # at least 20 batch steps per timing (N = 1024: 20)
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
        "runs": rates, **record(),
    }


def format_report(r: dict) -> str:
    lines = [
        f"fti bench on {r['scenario']} ({r['substeps']} physics substeps per control step; "
        f"medians of {r['repeats']} interleaved runs; {r['cpu_count']} CPUs, load {r['load_average_1min']:.1f})",
        f"  on {r['machine']['cpu_model']}, mujoco {r['versions']['mujoco']}, numpy {r['versions']['numpy']}, "
        f"python {r['versions']['python']}",
        f"  raw physics  mj_step(m, d, {r['substeps']}), 1 thread: {r['raw_physics_steps_per_s']:9.0f} control steps/s",
        f"  env (gym.make, wrappers):     {r['env_steps_per_s']:9.0f} control steps/s   ratio {r['ratio_env']:.2f}",
        f"  env (unwrapped):              {r['env_unwrapped_steps_per_s']:9.0f} control steps/s   "
        f"ratio {r['ratio_env_unwrapped']:.2f}",
    ]
    for n, rate in r["vector_env_steps_per_s"].items():
        lines.append(f"  vector env, {int(n):4d} sub-envs:  {rate:9.0f} control steps/s   "
                     f"ratio {r['ratio_vector_env'][n]:.2f}  ({r['nthread']} physics threads)")
    return "\n".join(lines)


def measure_ppo(scenario: str = "random/train", n_envs=(1, 8, 64), rollout: int = 2048, updates: int = 3,
                repeats: int = 3, dummy_n_envs=(8, 64), env_id: str = "FTI/ForceTracking-v0") -> dict:
    """PPO decisions (env steps) per second on ``env_id`` (a direct x_dc policy by default), timing ``learn`` over ``updates``
    rollouts of ``rollout`` decisions each (the same hyperparameters at every n_envs; n_steps =
    rollout / n_envs), interleaved ``repeats`` times: n_envs = 1 on SB3's DummyVecEnv over the single env,
    n_envs > 1 on the vector env through :mod:`agents.sb3_vec_env`, and each of ``dummy_n_envs`` on
    DummyVecEnv over that many single envs (``dummy<n>`` in the results), for comparison."""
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
    dummy_n_envs = [as_int("dummy_n_envs", n, low=1) for n in dummy_n_envs]
    kwargs = {"scenario": scenario}
    configs = [(str(n), n, n == 1) for n in n_envs] + [(f"dummy{n}", n, True) for n in dummy_n_envs]
    models = {}
    for label, n, dummy in configs:
        venv = (make_vec_env(env_id, n_envs=n, seed=0, env_kwargs=kwargs, vec_env_cls=DummyVecEnv)
                if dummy else make_sb3_vec_env(env_id, n_envs=n, seed=0, env_kwargs=kwargs))
        models[label] = (n, PPO("MlpPolicy", venv, n_steps=rollout // n, batch_size=256, n_epochs=10, seed=0,
                                device="cpu", policy_kwargs={"net_arch": [64, 64]}, verbose=0))
        models[label][1].learn(rollout // n * n)  # warm up
    rates: dict[str, list] = {label: [] for label in models}
    for _ in range(repeats):
        for label, (n, model) in models.items():
            steps = rollout // n * n * updates
            t0 = time.perf_counter()
            model.learn(steps, reset_num_timesteps=False)
            rates[label].append(steps / (time.perf_counter() - t0))
    med = {k: statistics.median(v) for k, v in rates.items()}
    base = med[str(n_envs[0])]
    return {"env_id": env_id, "scenario": scenario, "rollout": rollout, "updates": updates, "repeats": repeats,
            "ppo_decisions_per_s": med, "ratio_to_first": {k: v / base for k, v in med.items()}, "runs": rates,
            **record()}


def measure_training(config, algo: str = "ppo", n_envs=None, decisions: int = 4096, repeats: int = 3) -> dict:
    """``fti train``'s decisions (env steps) per second on a config (``configs/agents/*.yml``), learner included,
    interleaved ``repeats`` times, medians: n_envs = 1 on SB3's DummyVecEnv over the single env (the path of a
    config with ``n_envs: 1``) against each of ``n_envs`` (default: the config's) on the native vector env
    (:mod:`agents.sb3_vec_env`, as ``fti train``, on the config's ``fti.nthread`` physics threads). The config's
    hyperparameters and VecNormalize throughout; what depends on n_envs is scaled as the config states it at its own n_envs: PPO keeps the rollout
    (n_steps x n_envs), SAC the updates per decision (gradient_steps / n_envs, train_freq in steps). Each timing
    runs whole rollouts (PPO) or ``decisions`` rounded up to n_envs (SAC, after its learning_starts)."""
    from pathlib import Path

    import torch
    from stable_baselines3 import PPO, SAC
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    import agents  # noqa: F401  (registers the agents' env ids)
    from agents.sb3_vec_env import make_sb3_vec_env
    from agents.train import ZOO_KEYS, load_config

    torch.set_num_threads(1)  # as fti train
    env_id, cfg, own = load_config(Path(config), algo)
    n_cfg = as_int("n_envs", cfg.get("n_envs", 1), low=1)
    counts = [as_int("n_envs", n, low=1) for n in (n_envs if n_envs is not None else [n_cfg])]
    counts = [1] + [n for n in dict.fromkeys(counts) if n != 1]
    decisions, repeats = as_int("decisions", decisions, low=1), as_int("repeats", repeats, low=1)
    env_kwargs = {"scenario": "random/train", **cfg.get("env_kwargs", {})}
    algo_cls = {"ppo": PPO, "sac": SAC}[algo]
    models, chunk, settings = {}, {}, {}
    for n in counts:
        hyper = {k: v for k, v in cfg.items() if k not in ZOO_KEYS}
        if algo == "ppo":
            rollout = hyper.get("n_steps", 2048) * n_cfg
            hyper["n_steps"] = max(1, rollout // n)
            chunk[n] = hyper["n_steps"] * n * max(1, -(-decisions // (hyper["n_steps"] * n)))
        else:
            steps = hyper.get("gradient_steps", 1)
            if steps > 0:
                hyper["gradient_steps"] = max(1, round(steps * n / n_cfg))
            chunk[n] = n * -(-decisions // n)
        settings[str(n)] = {k: hyper[k] for k in ("n_steps", "gradient_steps", "train_freq") if k in hyper}
        venv = (make_vec_env(env_id, n_envs=1, seed=0, env_kwargs=env_kwargs, vec_env_cls=DummyVecEnv) if n == 1
                else make_sb3_vec_env(env_id, n, seed=0, env_kwargs=env_kwargs, nthread=own["nthread"]))
        norm = cfg.get("normalize", False)
        if norm is not False:
            venv = VecNormalize(venv, **norm)
        model = algo_cls(cfg["policy"], venv, seed=0, verbose=0, device="cpu",
                         policy_kwargs=cfg.get("policy_kwargs") or None, **hyper)
        warm = chunk[n] if algo == "ppo" else hyper.get("learning_starts", 100) + chunk[n]
        model.learn(warm)  # SAC: past learning_starts, so every timing includes its updates
        models[n] = model
    rates: dict[str, list] = {str(n): [] for n in counts}
    cpu_rates: dict[str, list] = {str(n): [] for n in counts}
    for _ in range(repeats):
        for n, model in models.items():
            before = model.num_timesteps
            t0, c0 = time.perf_counter(), time.process_time()
            model.learn(chunk[n], reset_num_timesteps=False)
            done = model.num_timesteps - before
            rates[str(n)].append(done / (time.perf_counter() - t0))
            cpu_rates[str(n)].append(done / (time.process_time() - c0))
    med = {k: statistics.median(v) for k, v in rates.items()}
    cpu = {k: statistics.median(v) for k, v in cpu_rates.items()}
    return {"config": str(config), "algo": algo, "env_id": env_id, "config_n_envs": n_cfg, "repeats": repeats,
            "nthread": own["nthread"], "settings": settings, "decisions_per_s": med,
            "ratio_to_n_envs_1": {k: v / med["1"] for k, v in med.items()},
            # per CPU second of this process (physics and torch on one thread unless fti.nthread): what a shared
            # machine's load distorts least
            "decisions_per_cpu_s": cpu, "cpu_ratio_to_n_envs_1": {k: v / cpu["1"] for k, v in cpu.items()},
            "cpu_count": os.cpu_count(), "load_average_1min": os.getloadavg()[0], "runs": rates, "cpu_runs": cpu_rates,
            **record()}


#: the leaderboard's controllers of one suite (the Makefile's BASELINES and POLICIES)
LEADERBOARD_CONTROLLERS = ("pure_impedance:paper", "lee_buss:paper", "lee_buss:paper_sampled", "lee_buss:tuned",
                           "admittance_pi:tuned", "seraji_colbaugh:tuned", "jung_hsia_bonitz:tuned",
                           "duan_variable_damping:tuned", "policy:ppo", "policy:sac")
#: the leaderboard's trained methods, all their seeds on each suite (the Makefile's METHODS)
LEADERBOARD_METHODS = ("residual_v1", "residual_sc", "residual_sc_dr", "residual_lb", "gain_v1", "direct")


def measure_eval(suites=("dev",), controllers=LEADERBOARD_CONTROLLERS, methods=LEADERBOARD_METHODS,
                 rounds: int = 1, workers: int = 2) -> dict:
    """``make leaderboard``'s evaluations of the given suites, whole processes, wall seconds: the old path
    against the batched one, interleaved ``rounds`` times (old, new, old, new, ...).

    Old, as the Makefile ran them before the batched plant: per suite, one ``fti eval C --backend pool
    --workers W`` per controller and one ``fti eval --policy M/seed* --method M --backend pool --workers W``
    per method. New, as the Makefile runs them now: per suite, one ``fti eval C1 C2 ... --methods M1 M2 ...
    --backend batched --out-dir D``. Returns each round's seconds (also per suite) and ratio, and whether
    every controller's and method's episodes (scores and metrics) are equal between the two."""
    import json
    import subprocess
    import sys
    import tempfile

    rounds, workers = as_int("rounds", rounds, low=1), as_int("workers", workers, low=1)
    suites, controllers, methods = list(suites), list(controllers), list(methods)
    if not suites or not (controllers or methods):
        raise ConfigError("measure_eval: give at least one suite and one controller or method")
    from agents.policy_controller import TRAINED_DIR, method_runs
    from fti.cli_args import slug
    from fti.stopping import run_command

    runs = {m: [str(r) for r in method_runs(TRAINED_DIR / m)] for m in methods}  # as --methods orders them
    fti = [sys.executable, "-m", "fti.cli", "eval"]
    # the results files' names, as fti eval --out-dir names them
    names = {**{c: slug(c) for c in controllers}, **{m: f"method-{slug(m)}" for m in methods}}

    def timed(commands) -> float:
        t0 = time.perf_counter()
        for cmd in commands:
            run_command(cmd, stdout=subprocess.DEVNULL)  # a stop is passed on: the child stops its workers
        return time.perf_counter() - t0

    pool_s, batched_s, equal = [], [], True
    per_suite = {s: {"pool_s": [], "batched_s": []} for s in suites}
    for _ in range(rounds):
        with tempfile.TemporaryDirectory() as tmp:
            for suite in suites:
                out = Path(tmp, "pool", suite)
                old = [[*fti, c, "--suite", suite, "--backend", "pool", "--workers", str(workers), "--quiet",
                        "--out", str(out / f"{names[c]}.json")] for c in controllers]
                old += [[*fti, "--policy", *runs[m], "--method", m, "--suite", suite, "--backend", "pool", "--workers",
                         str(workers), "--quiet", "--out", str(out / f"{names[m]}.json")] for m in methods]
                per_suite[suite]["pool_s"].append(timed(old))
            for suite in suites:
                methods_args = ["--methods", *(str(TRAINED_DIR / m) for m in methods)] if methods else []
                new = [*fti, *controllers, *methods_args, "--suite", suite, "--backend", "batched", "--workers",
                       str(workers), "--quiet", "--out-dir", str(Path(tmp, "batched", suite))]
                per_suite[suite]["batched_s"].append(timed([new]))
                for name in names.values():
                    a = json.loads(Path(tmp, "pool", suite, f"{name}.json").read_text())["episodes"]
                    b = json.loads(Path(tmp, "batched", suite, f"{name}.json").read_text())["episodes"]
                    equal &= len(a) == len(b) and all(x["score"] == y["score"] and x["metrics"] == y["metrics"]
                                                      for x, y in zip(a, b))
        pool_s.append(sum(v["pool_s"][-1] for v in per_suite.values()))
        batched_s.append(sum(v["batched_s"][-1] for v in per_suite.values()))
    ratios = [p / b for p, b in zip(pool_s, batched_s)]
    return {"suites": suites, "controllers": controllers, "methods": methods, "workers": workers, "rounds": rounds,
            "pool_s": pool_s, "batched_s": batched_s, "ratios": ratios, "median_ratio": statistics.median(ratios),
            "per_suite": per_suite, "results_equal": equal, "cpu_count": os.cpu_count(),
            "load_average_1min": os.getloadavg()[0], **record()}


def measure_backends(num_envs: int = 32, n_steps: int = 2000, repeats: int = 5) -> dict:
    """How to step N arms: control steps/s (summed over arms) of the ways this MuJoCo offers, from the same
    pressing state, interleaved, medians: one MjData in a loop (the raw rate); N datas in a Python loop;
    the same split over 2 Python threads (only faster if ``mj_step`` releases the GIL); ``mujoco.rollout``
    (its thread pool) over one control period at fixed ctrl; ``mujoco.batch.Batch`` (persistent rows,
    its thread pool), which the vector env uses. Plus a GIL probe: ``mj_step``'s time with a pure-Python
    thread spinning beside it (x1 if the GIL is released and a core is free, about x2 if not)."""
    import copy
    import threading

    import mujoco.batch
    from mujoco import rollout

    n = as_int("num_envs", num_envs, low=2)
    env = gym.make("FTI/ForceTracking-v0", scenario="paper/fig6").unwrapped
    env.reset(seed=0)
    for _ in range(300):
        env.step(np.array([ACTION], np.float32))
    m, d0, S = env.model, env.data, env.scenario.substeps
    d = copy.copy(d0)
    models = [copy.copy(m) for _ in range(n)]
    datas = [copy.copy(d0) for _ in range(n)]
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    state = np.zeros((n, mujoco.mj_stateSize(m, spec)))
    for i in range(n):
        mujoco.mj_getState(m, datas[i], state[i], spec)
    ctrl = np.tile(d0.ctrl, (n, S, 1))
    out_state = np.zeros((n, S, state.shape[1]))
    out_sens = np.zeros((n, S, m.nsensordata))
    pools = {k: rollout.Rollout(nthread=k) for k in (1, 2)}
    scratch = {k: [mujoco.MjData(m) for _ in range(k)] for k in (1, 2)}
    batches = {}
    for k in (1, 2):
        b = mujoco.batch.Batch(m, n, nthread=k, persistent=True)
        b.state[:] = 0.0
        for i in range(n):
            b.qpos[i], b.qvel[i], b.ctrl[i] = d0.qpos, d0.qvel, d0.ctrl
        b.forward()
        batches[k] = b
    rounds = max(1, n_steps // n)

    def raw():
        for _ in range(n_steps):
            mujoco.mj_step(m, d, S)
        return n_steps

    def loop(lo=0, hi=n):
        for _ in range(rounds):
            for j in range(lo, hi):
                mujoco.mj_step(models[j], datas[j], S)
        return rounds * (hi - lo)

    def threads():
        ts = [threading.Thread(target=loop, args=(0, n // 2)), threading.Thread(target=loop, args=(n // 2, n))]
        for t in ts:
            t.start()
        for t in ts:
            t.join()
        return rounds * (n // 2) * 2

    def roll(k):
        for _ in range(rounds):
            pools[k].rollout(models, scratch[k], state, ctrl, nstep=S, state=out_state, sensordata=out_sens,
                             skip_checks=True)
            state[:] = out_state[:, -1]
        return rounds * n

    def batch(k):
        for _ in range(rounds):
            batches[k].step(nstep=S, stage=mujoco.mjtStage.mjSTAGE_VEL)
        return rounds * n

    ways = {"raw_one_data": raw, "loop_n_datas": loop, "python_threads_2": threads,
            "rollout_nthread_1": lambda: roll(1), "rollout_nthread_2": lambda: roll(2),
            "batch_nthread_1": lambda: batch(1), "batch_nthread_2": lambda: batch(2)}
    rates: dict[str, list] = {k: [] for k in ways}
    spin_ratio = []
    for _ in range(repeats):
        for name, fn in ways.items():
            t0 = time.perf_counter()
            done = fn()
            rates[name].append(done / (time.perf_counter() - t0))
        t0 = time.perf_counter()
        raw()
        alone = time.perf_counter() - t0
        stop = [False]

        def spin():
            x = 0
            while not stop[0]:
                x += 1

        t = threading.Thread(target=spin)
        t.start()
        t0 = time.perf_counter()
        raw()
        spin_ratio.append((time.perf_counter() - t0) / alone)
        stop[0] = True
        t.join()
    for p in pools.values():
        p.close()
    med = {k: statistics.median(v) for k, v in rates.items()}
    return {"num_envs": n, "substeps": S, "repeats": repeats, "cpu_count": os.cpu_count(),
            "load_average_1min": os.getloadavg()[0], "control_steps_per_s": med,
            "ratio_to_raw": {k: v / med["raw_one_data"] for k, v in med.items()},
            "mj_step_slowdown_with_python_thread": statistics.median(spin_ratio), "runs": rates, **record()}


# python -m fti.bench [ppo [ENV_ID]|train CONFIG [ALGO] [N ...] [--decisions K]|backends|
#                      eval [SUITE ...] [--no-methods] [--rounds R]]
if __name__ == "__main__":
    import json
    import sys

    what = sys.argv[1] if len(sys.argv) > 1 else "ppo"
    if what not in ("ppo", "train", "backends", "eval"):
        raise SystemExit(f"usage: python -m fti.bench [ppo [ENV_ID]|train CONFIG [ALGO] [N ...]|backends|"
                         f"eval [SUITE ...] [--no-methods] [--rounds R]], got {what!r}")
    if what == "ppo":
        env_id = sys.argv[2] if len(sys.argv) > 2 else "FTI/ForceTracking-v0"
        print(json.dumps(measure_ppo(env_id=env_id)))
    elif what == "train":
        import argparse

        p = argparse.ArgumentParser(prog="python -m fti.bench train")
        p.add_argument("config")
        p.add_argument("algo", nargs="?", default="ppo", choices=["ppo", "sac"])
        p.add_argument("n_envs", nargs="*", type=int, help="n_envs to time besides 1 (default: the config's)")
        p.add_argument("--decisions", type=int, default=4096, help="decisions per timing (PPO: whole rollouts)")
        p.add_argument("--repeats", type=int, default=3)
        a = p.parse_args(sys.argv[2:])
        print(json.dumps(measure_training(a.config, a.algo, n_envs=a.n_envs or None, decisions=a.decisions,
                                          repeats=a.repeats)))
    elif what == "eval":
        import argparse

        p = argparse.ArgumentParser(prog="python -m fti.bench eval",
                                    description="make leaderboard's evaluations, old path (pool) vs batched")
        p.add_argument("suites", nargs="*", default=["dev"], help="suites [dev]; paper dev test: the whole target")
        p.add_argument("--no-methods", action="store_true", help="the controllers only, not the trained methods")
        p.add_argument("--rounds", type=int, default=1)
        p.add_argument("--workers", type=int, default=2)
        a = p.parse_args(sys.argv[2:])
        print(json.dumps(measure_eval(a.suites, methods=() if a.no_methods else LEADERBOARD_METHODS,
                                      rounds=a.rounds, workers=a.workers)))
    else:
        print(json.dumps(measure_backends()))
