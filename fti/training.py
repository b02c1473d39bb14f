"""``fti train``: the harness side of training. Picks the config (the shipped
``configs/agents/<algo>.yml`` unless ``--config``), the eval suite (``dev``,
the first ``n_eval_episodes`` of its scenarios) and the provenance record, then
runs :func:`agents.train.train`.
"""

from __future__ import annotations

import json
from pathlib import Path

from fti.evaluation import git_commit, software_versions
from fti.suites import load_suite
from fti_env.config_files import config_path
from fti_env.validation import ConfigError

EVAL_SUITE = "dev"


def train_from_cli(args) -> int:
    from agents.train import train

    config = Path(args.config) if args.config else config_path("agents", f"{args.algo}.yml")
    if not config.is_file():
        raise ConfigError(f"--config: {config} does not exist")
    s = train(args.algo, config, load_suite(EVAL_SUITE).scenarios, seed=args.seed,
              run_dir=Path(args.run_dir) if args.run_dir else None, resume=args.resume,
              n_timesteps=args.n_timesteps, progress=not args.no_progress,
              provenance={**software_versions(), "git_commit": git_commit()})
    print(json.dumps(s, indent=1))
    return 0
