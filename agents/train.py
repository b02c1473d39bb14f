"""``fti train``: stable-baselines3 on one of the agents' envs (``configs/agents/*.yml``).

Config: RL-Zoo-format YAML, so ``python -m rl_zoo3.train --env <id> --gym-packages fti
--conf-file configs/agents/ppo.yml`` reads the same file. The top-level key is the env id
(one of :data:`ENV_IDS`); under it only what RL Zoo understands: ``n_timesteps``,
``policy``, ``n_envs``, ``normalize`` (a mapping of VecNormalize options, or false),
``env_kwargs``, ``policy_kwargs`` (a mapping: unlike RL Zoo we never ``eval`` strings)
and the algorithm's own hyperparameters, each checked against its constructor: a typo
is an error. fti's own settings sit under a second top-level key ``fti`` that RL Zoo
never reads: ``eval_freq`` (env steps between evaluations), ``n_eval_episodes``,
``checkpoint_freq`` and ``nthread`` (the physics threads of the native vector env; default 1).

A run writes ``runs/<algo>/<id>/`` (id ``seed<seed>`` unless ``--run-dir``):
``config.yml`` (the run record: algo, seed, env id, the env's settings and fti's),
``versions.json``, ``monitor/`` (``Monitor`` CSVs; an env id with a native vector env, its
``vector_entry_point`` (every id has one), trains on it through :mod:`agents.sb3_vec_env`; with
``randomize``, and for the ids of :data:`DUMMY_VEC_ENV_IDS`, on SB3's ``DummyVecEnv``;
``summary.json``'s ``vec_env`` says which), ``tb/`` (TensorBoard: SB3's scalars plus, at every evaluation, ``fti/force_rmse_n``,
``fti/score``, ``fti/failure_rate`` and ``fti/termination/<reason>`` on the eval scenarios), ``curves.jsonl`` (the same numbers,
one line per evaluation, for :mod:`agents.learning_curves`), ``checkpoints/``
(with VecNormalize statistics), ``best/`` (the best model by mean score, with its
VecNormalize statistics and record), ``model.zip`` + ``vecnormalize.pkl`` (final) and
``summary.json``. ``--resume`` continues from the newest checkpoint (with SAC's replay
buffer). Training draws scenarios from the training family only (``env_kwargs.scenario``,
default ``random/train``). ``track=True`` mirrors the run to Weights & Biases (``wandb``).

Scoring lives in the harness (``fti``, a layer above): it hands :func:`train` an
``evaluator(controller) -> dict`` that plays the eval scenarios with a controller.
"""

from __future__ import annotations

import inspect
import json
import re
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
from stable_baselines3.common.callbacks import BaseCallback

from fti_env.config_files import dump_yaml
from fti_env.validation import ConfigError, as_int, check_keys

# ids that train faster on DummyVecEnv than on their native vector env: Residual-v1's decision windows
# differ in length (one control step while the boost is on, the rest of the episode after it), and a
# native step waits for the longest window in the batch, few sub-envs live for most of its control steps
DUMMY_VEC_ENV_IDS = ("FTI/Residual-v1",)
ENV_IDS = ("FTI/GainTuning-v0", "FTI/GainTuning-v1", "FTI/Residual-v0", "FTI/Residual-v1", "FTI/ForceTracking-v1")
ZOO_KEYS = ("n_timesteps", "policy", "n_envs", "normalize", "env_kwargs", "policy_kwargs")
FTI_KEY = "fti"
FTI_KEYS = ("eval_freq", "n_eval_episodes", "checkpoint_freq", "nthread")
FTI_DEFAULTS = {"eval_freq": 10000, "n_eval_episodes": 12, "checkpoint_freq": 20000, "nthread": 1}
ALGOS = ("ppo", "sac")

Evaluator = Callable[[object], dict]


def load_config(path: Path, algo: str) -> tuple[str, dict, dict]:
    """(env id, the env id's RL-Zoo settings, fti's settings with defaults) of a config file."""
    from stable_baselines3 import PPO, SAC

    from fti_env.config_files import read_yaml

    if algo not in ALGOS:
        raise ConfigError(f"algo: {algo!r} is not one of {list(ALGOS)}")
    raw = read_yaml(path)
    if not isinstance(raw, dict):
        raise ConfigError(f"{path}: expected a mapping with an env id as a top-level key (RL-Zoo format)")
    ids = [k for k in raw if k != FTI_KEY]
    unknown = [k for k in ids if k not in ENV_IDS]
    if unknown or len(ids) != 1:
        raise ConfigError(f"{path}: expected exactly one env id among {list(ENV_IDS)} (and optionally "
                          f"{FTI_KEY!r}) as top-level keys, got {list(raw)}")
    env_id = ids[0]
    cfg = dict(raw[env_id] or {})
    algo_cls = {"ppo": PPO, "sac": SAC}[algo]
    allowed = set(inspect.signature(algo_cls.__init__).parameters) - {"self", "env", "policy", "tensorboard_log",
                                                                      "seed", "verbose", "device", "_init_setup_model"}
    stray = sorted(set(cfg) & set(FTI_KEYS))
    if stray:
        raise ConfigError(f"{path}: {env_id}: {stray} are fti settings: put them under the top-level key "
                          f"{FTI_KEY!r} (RL Zoo would pass them to {algo_cls.__name__})")
    check_keys(f"{path}: {env_id}", cfg, [*ZOO_KEYS, *sorted(allowed)], required=["n_timesteps", "policy"])
    for key in ("env_kwargs", "policy_kwargs"):
        if not isinstance(cfg.get(key, {}), dict):
            raise ConfigError(f"{path}: {key}: expected a mapping (strings are not evaluated)")
    norm = cfg.get("normalize", False)
    if norm is not False and not isinstance(norm, dict):
        raise ConfigError(f"{path}: normalize: expected false or a mapping of VecNormalize options")
    own = raw.get(FTI_KEY) or {}
    check_keys(f"{path}: {FTI_KEY}", own, list(FTI_KEYS))
    own = {k: as_int(f"{FTI_KEY}.{k}", own.get(k, FTI_DEFAULTS[k]), low=1) for k in FTI_KEYS}
    return env_id, cfg, own


class ScenarioMetrics(BaseCallback):
    """Every ``eval_freq`` env steps: play the eval scenarios with the current policy as a
    controller (the harness's ``evaluator``), log the fti scalars to TensorBoard and
    ``curves.jsonl``, and keep the best model by mean score in ``best/``."""

    def __init__(self, run: Path, eval_freq: int, evaluator: Evaluator, controller_factory):
        super().__init__()
        self.run, self.eval_freq, self.evaluator = run, eval_freq, evaluator
        self.controller_factory = controller_factory
        self.best = -np.inf
        self._next = eval_freq

    def _on_step(self) -> bool:
        if self.num_timesteps >= self._next:
            self._next += self.eval_freq
            self.evaluate()
        return True

    def evaluate(self) -> dict:
        controller = self.controller_factory(self.model, self.model.get_vec_normalize_env())
        m = self.evaluator(controller)
        for key, value in m.items():
            self.logger.record(f"fti/{key}", value)
        self.logger.dump(self.num_timesteps)
        with open(self.run / "curves.jsonl", "a") as fh:
            fh.write(json.dumps({"timesteps": int(self.num_timesteps), **m}) + "\n")
        if m["score"] > self.best:
            self.best = m["score"]
            best = self.run / "best"
            best.mkdir(parents=True, exist_ok=True)
            self.model.save(best / "model.zip")
            vec = self.model.get_vec_normalize_env()
            if vec is not None:
                vec.save(str(best / "vecnormalize.pkl"))
            (best / "config.yml").write_text((self.run / "config.yml").read_text())
        return m


def _latest_checkpoint(run: Path) -> tuple[Path, Path | None, int] | None:
    best = None
    for p in (run / "checkpoints").glob("rl_model_*_steps.zip"):
        steps = int(re.search(r"_(\d+)_steps", p.name).group(1))
        if best is None or steps > best[2]:
            norm = run / "checkpoints" / f"rl_model_vecnormalize_{steps}_steps.pkl"
            best = (p, norm if norm.is_file() else None, steps)
    return best


def _start_tracking(run: Path, record: dict):
    try:
        import wandb
    except ImportError:
        raise ConfigError("--track: needs Weights & Biases (`pip install wandb`), which is not installed") from None
    return wandb.init(project="fti", name=f"{record['algo']}-{run.name}", config=record, sync_tensorboard=True,
                      dir=str(run))


def train(algo: str, config_path: Path, evaluator: Evaluator | None = None, seed: int = 0,
          run_dir: Path | None = None, resume: bool = False, n_timesteps: int | None = None, progress: bool = True,
          provenance: dict | None = None, track: bool = False) -> dict:
    """Train ``algo`` with the RL-Zoo-format config; ``evaluator`` scores the policy every ``eval_freq`` steps.

    ``provenance`` (software versions, git commit) is written to ``versions.json`` in the run dir.
    """
    import gymnasium as gym
    import torch
    from stable_baselines3 import PPO, SAC
    from stable_baselines3.common.callbacks import CallbackList, CheckpointCallback
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    import agents  # noqa: F401  (registers the agents' env ids)
    from agents.policy_controller import controller_for_model

    torch.set_num_threads(1)
    env_id, cfg, own = load_config(config_path, algo)
    total = as_int("n_timesteps", n_timesteps if n_timesteps is not None else cfg["n_timesteps"], low=1)
    run = Path(run_dir) if run_dir else Path("runs") / algo / f"seed{seed}"
    if run.exists() and any(run.iterdir()) and not resume:
        raise ConfigError(f"run dir {run} exists; pass --resume to continue it or --run-dir for a new one")
    env_kwargs = {"scenario": "random/train", **cfg.get("env_kwargs", {})}
    n_envs = as_int("n_envs", cfg.get("n_envs", 1), low=1)
    record = {"algo": algo, "seed": seed, "env_id": env_id, **cfg, "n_timesteps": total, "env_kwargs": env_kwargs,
              FTI_KEY: own}
    tracker = _start_tracking(run, record) if track else None  # fail before any work when wandb is missing
    run.mkdir(parents=True, exist_ok=True)
    (run / "config.yml").write_text(dump_yaml(record, sort_keys=False))
    (run / "versions.json").write_text(json.dumps(provenance or {}, indent=1))

    # a native (batched) vector env through helper E's adapter; domain randomisation is not batched
    if (gym.spec(env_id).vector_entry_point is not None and not env_kwargs.get("randomize")
            and env_id not in DUMMY_VEC_ENV_IDS):
        from stable_baselines3.common.vec_env import VecMonitor

        from agents.sb3_vec_env import make_sb3_vec_env

        (run / "monitor").mkdir(exist_ok=True)
        venv = VecMonitor(make_sb3_vec_env(env_id, n_envs, seed=seed, env_kwargs=env_kwargs, nthread=own["nthread"]),
                          filename=str(run / "monitor" / "vec"))
        vec_env = "native"
    else:
        venv = make_vec_env(env_id, n_envs=n_envs, seed=seed, env_kwargs=env_kwargs, vec_env_cls=DummyVecEnv,
                            monitor_dir=str(run / "monitor"))
        vec_env = "dummy"
    norm = cfg.get("normalize", False)
    ckpt = _latest_checkpoint(run) if resume else None
    if norm is not False:
        venv = VecNormalize.load(str(ckpt[1]), venv) if ckpt and ckpt[1] else VecNormalize(venv, **norm)

    algo_cls = {"ppo": PPO, "sac": SAC}[algo]
    hyper = {k: v for k, v in cfg.items() if k not in ZOO_KEYS}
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
    callbacks = [CheckpointCallback(save_freq=max(1, own["checkpoint_freq"] // n_envs),
                                    save_path=str(run / "checkpoints"), save_vecnormalize=True,
                                    save_replay_buffer=algo == "sac")]
    metrics = None
    if evaluator is not None:
        metrics = ScenarioMetrics(run, own["eval_freq"], evaluator,
                                  lambda m, vec: controller_for_model(env_id, m, vec, env_kwargs, label="training"))
        callbacks.append(metrics)
    remaining = max(0, total - done)
    t0 = time.perf_counter()
    try:
        model.learn(total_timesteps=remaining, callback=CallbackList(callbacks), progress_bar=progress,
                    reset_num_timesteps=not ckpt, tb_log_name=algo)
        wall = time.perf_counter() - t0
        model.save(run / "model.zip")
        if isinstance(venv, VecNormalize):
            venv.save(str(run / "vecnormalize.pkl"))
        final = metrics.evaluate() if metrics is not None else None
    finally:
        if tracker is not None:
            tracker.finish()
    summary = {"algo": algo, "env_id": env_id, "seed": seed, "n_envs": n_envs, "vec_env": vec_env,
               "timesteps": int(model.num_timesteps),
               "trained_this_call": remaining, "wall_time_s": wall, "fps": remaining / wall if wall > 0 else None,
               "final_eval": final, "best_eval_score": metrics.best if metrics is not None and np.isfinite(metrics.best) else None}
    (run / "summary.json").write_text(json.dumps(summary, indent=1))
    return summary
