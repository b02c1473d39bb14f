"""``fti train --algo ppo|sac``: stable-baselines3 on ``FTI/GainTuning-v0``.

Config: RL-Zoo-format YAML, ``configs/agents/<algo>.yml``: the top-level key is
the env id, under it ``n_timesteps``, ``policy``, ``n_envs``, ``normalize``
(a mapping of VecNormalize options, or false), ``env_kwargs``, ``policy_kwargs``
(a mapping: unlike RL Zoo we never ``eval`` strings), ``eval_freq``,
``n_eval_episodes``, ``checkpoint_freq`` and the algorithm's own
hyperparameters, each checked against its constructor: a typo is an error.

A run writes ``runs/<algo>/<id>/`` (id ``seed<seed>`` unless ``--run-dir``):
``config.yml`` (the config used, with algo and seed), ``versions.json``,
``monitor/`` (``Monitor`` CSVs), ``tb/`` (tensorboard), ``checkpoints/``
(``CheckpointCallback`` with VecNormalize statistics), ``best/`` (the
``EvalCallback``'s best model on the first ``n_eval_episodes`` of the eval scenarios (the
``dev`` suite from ``fti train``), with its VecNormalize statistics and config), ``model.zip`` +
``vecnormalize.pkl`` (final) and ``summary.json`` (wall time, fps, best eval).
``--resume`` continues from the newest checkpoint (with SAC's replay buffer). Training draws scenarios
from the training family only (``env_kwargs.scenario``, default ``random/train``).
"""

from __future__ import annotations

import inspect
import json
import re
import time
from pathlib import Path

import gymnasium as gym
import numpy as np
import yaml
from stable_baselines3.common.callbacks import BaseCallback

from fti_env.validation import ConfigError, as_int, check_keys

ENV_ID = "FTI/GainTuning-v0"
TRAIN_KEYS = ("n_timesteps", "policy", "n_envs", "normalize", "env_kwargs", "policy_kwargs", "eval_freq",
              "n_eval_episodes", "checkpoint_freq")


class SaveVecNormalizeOnBest(BaseCallback):
    """``callback_on_new_best`` for EvalCallback: store the VecNormalize statistics and the config
    beside ``best/best_model.zip``, so the best model loads as a policy on its own."""

    def __init__(self, run: Path):
        super().__init__()
        self.run = run

    def _on_step(self) -> bool:
        best = self.run / "best"
        best.mkdir(parents=True, exist_ok=True)
        vec = self.model.get_vec_normalize_env()
        if vec is not None:
            vec.save(str(best / "vecnormalize.pkl"))
        (best / "config.yml").write_text((self.run / "config.yml").read_text())
        return True


class SuiteCycle(gym.Wrapper):
    """Each reset plays the next scenario of a suite (EvalCallback resets without options)."""

    def __init__(self, env, scenarios):
        super().__init__(env)
        self._scenarios = list(scenarios)
        self._i = 0

    def reset(self, *, seed=None, options=None):
        sc = self._scenarios[self._i % len(self._scenarios)]
        self._i += 1
        return self.env.reset(seed=seed, options={"scenario": sc})


def load_config(path: Path, algo: str) -> dict:
    from stable_baselines3 import PPO, SAC

    from fti_env.config_files import read_yaml

    raw = read_yaml(path)
    if not isinstance(raw, dict) or ENV_ID not in raw:
        raise ConfigError(f"{path}: expected the env id {ENV_ID!r} as the top-level key (RL-Zoo format)")
    cfg = dict(raw[ENV_ID])
    algo_cls = {"ppo": PPO, "sac": SAC}[algo]
    allowed = set(inspect.signature(algo_cls.__init__).parameters) - {"self", "env", "policy", "tensorboard_log",
                                                                      "seed", "verbose", "device", "_init_setup_model"}
    check_keys(f"{path}: {ENV_ID}", cfg, [*TRAIN_KEYS, *sorted(allowed)], required=["n_timesteps", "policy"])
    for key in ("env_kwargs", "policy_kwargs"):
        if not isinstance(cfg.get(key, {}), dict):
            raise ConfigError(f"{path}: {key}: expected a mapping (strings are not evaluated)")
    norm = cfg.get("normalize", False)
    if norm is not False and not isinstance(norm, dict):
        raise ConfigError(f"{path}: normalize: expected false or a mapping of VecNormalize options")
    return cfg


def _latest_checkpoint(run: Path) -> tuple[Path, Path | None, int] | None:
    best = None
    for p in (run / "checkpoints").glob("rl_model_*_steps.zip"):
        steps = int(re.search(r"_(\d+)_steps", p.name).group(1))
        if best is None or steps > best[2]:
            norm = run / "checkpoints" / f"rl_model_vecnormalize_{steps}_steps.pkl"
            best = (p, norm if norm.is_file() else None, steps)
    return best


def train(algo: str, config_path: Path, eval_scenarios, seed: int = 0, run_dir: Path | None = None,
          resume: bool = False, n_timesteps: int | None = None, progress: bool = True,
          provenance: dict | None = None) -> dict:
    """Train ``algo`` with the RL-Zoo-format config; EvalCallback plays ``eval_scenarios`` in turn.

    ``provenance`` (software versions, git commit) is written to ``versions.json`` in the run dir.
    """
    import torch
    from stable_baselines3 import PPO, SAC
    from stable_baselines3.common.callbacks import CallbackList, CheckpointCallback, EvalCallback
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.monitor import Monitor
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    import agents  # noqa: F401  (registers FTI/GainTuning-v0)

    torch.set_num_threads(1)
    cfg = load_config(config_path, algo)
    total = as_int("n_timesteps", n_timesteps if n_timesteps is not None else cfg["n_timesteps"], low=1)
    run = Path(run_dir) if run_dir else Path("runs") / algo / f"seed{seed}"
    if run.exists() and any(run.iterdir()) and not resume:
        raise ConfigError(f"run dir {run} exists; pass --resume to continue it or --run-dir for a new one")
    run.mkdir(parents=True, exist_ok=True)
    env_kwargs = {"scenario": "random/train", **cfg.get("env_kwargs", {})}
    n_envs = int(cfg.get("n_envs", 1))
    (run / "config.yml").write_text(yaml.safe_dump({"algo": algo, "seed": seed, "env_id": ENV_ID, **cfg,
                                                    "n_timesteps": total, "env_kwargs": env_kwargs}, sort_keys=False))
    (run / "versions.json").write_text(json.dumps(provenance or {}, indent=1))

    venv = make_vec_env(ENV_ID, n_envs=n_envs, seed=seed, env_kwargs=env_kwargs, vec_env_cls=DummyVecEnv,
                        monitor_dir=str(run / "monitor"))
    n_eval = int(cfg.get("n_eval_episodes", 12))
    eval_env = DummyVecEnv([lambda: Monitor(SuiteCycle(gym.make(ENV_ID, **{**env_kwargs, "scenario": "paper/fig6"}),
                                                       list(eval_scenarios)[:n_eval]))])
    norm = cfg.get("normalize", False)
    ckpt = _latest_checkpoint(run) if resume else None
    if norm is not False:
        if ckpt and ckpt[1]:
            venv = VecNormalize.load(str(ckpt[1]), venv)
        else:
            venv = VecNormalize(venv, **norm)
        eval_env = VecNormalize(eval_env, training=False, norm_obs=norm.get("norm_obs", True), norm_reward=False)

    algo_cls = {"ppo": PPO, "sac": SAC}[algo]
    hyper = {k: v for k, v in cfg.items() if k not in TRAIN_KEYS}
    done = 0
    if ckpt:
        model = algo_cls.load(ckpt[0], env=venv, device="cpu", tensorboard_log=str(run / "tb"))
        done = ckpt[2]
        buffer = run / "checkpoints" / f"rl_model_replay_buffer_{done}_steps.pkl"
        if hasattr(model, "replay_buffer") and buffer.is_file():  # off-policy: continue with its experience
            model.load_replay_buffer(buffer)
        print(f"resuming {run} from {ckpt[0].name} ({done} steps done)")
    else:
        model = algo_cls(cfg["policy"], venv, seed=seed, verbose=0, device="cpu", tensorboard_log=str(run / "tb"),
                         policy_kwargs=cfg.get("policy_kwargs") or None, **hyper)
    eval_freq = max(1, int(cfg.get("eval_freq", 10000)) // n_envs)
    callbacks = CallbackList([
        CheckpointCallback(save_freq=max(1, int(cfg.get("checkpoint_freq", 20000)) // n_envs),
                           save_path=str(run / "checkpoints"), save_vecnormalize=True,
                           save_replay_buffer=algo == "sac"),
        EvalCallback(eval_env, n_eval_episodes=n_eval, eval_freq=eval_freq, deterministic=True,
                     best_model_save_path=str(run / "best"), log_path=str(run / "eval"),
                     callback_on_new_best=SaveVecNormalizeOnBest(run)),
    ])
    remaining = max(0, total - done)
    t0 = time.perf_counter()
    model.learn(total_timesteps=remaining, callback=callbacks, progress_bar=progress, reset_num_timesteps=not ckpt,
                tb_log_name=algo)
    wall = time.perf_counter() - t0
    model.save(run / "model.zip")
    if isinstance(venv, VecNormalize):
        venv.save(str(run / "vecnormalize.pkl"))
    evals = np.load(run / "eval" / "evaluations.npz") if (run / "eval" / "evaluations.npz").is_file() else None
    summary = {"algo": algo, "seed": seed, "timesteps": int(model.num_timesteps), "trained_this_call": remaining,
               "wall_time_s": wall, "fps": remaining / wall if wall > 0 else None,
               "best_eval_mean_reward": float(evals["results"].mean(axis=1).max()) if evals is not None else None}
    (run / "summary.json").write_text(json.dumps(summary, indent=1))
    return summary
