"""``fti train``: the harness side of training. Picks the config (the shipped
``configs/agents/<algo>.yml`` unless ``--config``: a shipped config's name, or a
path), the eval suite (``dev``,
the first ``n_eval_episodes`` of its scenarios) and the provenance record, then
runs :func:`agents.train.train`.
"""

from __future__ import annotations

import json
from pathlib import Path

from fti.evaluation import git_commit
from fti.provenance import software_versions
from fti.suites import load_suite
from fti_env.config_files import config_path
from fti_env.validation import ConfigError

EVAL_SUITE = "dev"


def scenario_evaluator(scenarios, seeds=(0,)):
    """``evaluator(controller) -> dict`` for :func:`agents.train.train`: plays every (scenario, seed) on
    ForceTracking-v0 and returns the mean force RMSE (N), mean score, failure rate and the fraction of
    episodes per termination reason (``termination/<reason>``, ``termination/none`` = ran to the end)."""
    import gymnasium as gym
    import numpy as np

    from fti.metrics import trace_metrics
    from fti.rollout import run_episode
    from fti.score import episode_score, reference_rms_n

    env = gym.make("FTI/ForceTracking-v0", scenario="paper/fig6")
    jobs = [(sc, seed, reference_rms_n(sc)) for sc in scenarios for seed in seeds]

    def evaluate(controller) -> dict:
        rmse, scores, failed, reasons = [], [], [], {}
        for sc, seed, f_d_rms in jobs:
            trace = run_episode(env, controller, seed=seed, scenario=sc)
            m = trace_metrics(trace, sc)
            if m["force_rmse"] is not None and np.isfinite(m["force_rmse"]):
                rmse.append(m["force_rmse"])
            scores.append(episode_score(m["force_rmse"], f_d_rms, m["failed"]))
            failed.append(bool(m["failed"]))
            key = f"termination/{trace.termination_reason or 'none'}"
            reasons[key] = reasons.get(key, 0) + 1
        out = {"score": float(np.mean(scores)), "failure_rate": float(np.mean(failed))}
        if rmse:  # over the episodes that have one (strict JSON: no NaN)
            out["force_rmse_n"] = float(np.mean(rmse))
        return {**out, **{k: v / len(jobs) for k, v in sorted(reasons.items())}}

    return evaluate


def shipped_configs() -> list[str]:
    """The names of the shipped agent configs (``configs/agents/<name>.yml``)."""
    return sorted(p.stem for p in config_path("agents").glob("*.yml"))


def config_file(spec: str | None, algo: str) -> Path:
    """``--config``: a shipped config's name (``residual_v1_ppo``, no suffix and no folder: found in the installed
    package, so it works from a wheel) or a YAML path; none is the shipped ``<algo>``."""
    spec = spec or algo
    if "/" not in spec and not spec.endswith((".yml", ".yaml")):
        if spec not in shipped_configs():
            raise ConfigError(f"--config: {spec!r} is not a shipped config ({', '.join(shipped_configs())}); "
                              "give one of those names or a YAML path")
        return config_path("agents", f"{spec}.yml")
    config = Path(spec)
    if not config.is_file():
        raise ConfigError(f"--config: {config} does not exist")
    return config


def train_from_cli(args) -> int:
    from agents.train import load_config, train

    config = config_file(args.config, args.algo)
    _, _, own = load_config(config, args.algo)  # a bad config fails before the eval suite is built
    s = train(args.algo, config, scenario_evaluator(load_suite(EVAL_SUITE).scenarios[:own["n_eval_episodes"]]),
              seed=args.seed, run_dir=Path(args.run_dir) if args.run_dir else None, resume=args.resume,
              n_timesteps=args.n_timesteps, progress=not args.no_progress,
              provenance={**software_versions(), "git_commit": git_commit()}, track=args.track)
    print(json.dumps(s, indent=1))
    return 0
