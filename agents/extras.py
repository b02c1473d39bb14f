"""What the learned controllers need beyond ``pip install fti``: the ``rl`` extra.

``pip install fti`` gives the env, the classical laws, evaluation and the leaderboard, and nothing it
imports pulls torch. Loading, running or training a stable-baselines3 policy needs ``pip install
"fti[rl]"``; the commands that do call :func:`require_rl` first, so a missing extra is one line that
names it instead of a traceback from deep inside an import.
"""

from __future__ import annotations

import importlib.util

from fti_env.validation import ConfigError

#: what loading and running a policy imports
RL_PACKAGES = ("torch", "stable_baselines3")
#: what training imports besides: TensorBoard logs, SB3's progress bar
TRAIN_PACKAGES = (*RL_PACKAGES, "tensorboard", "rich", "tqdm")


def _installed(name: str) -> bool:
    try:
        return importlib.util.find_spec(name) is not None
    except ImportError:  # an import hook that refuses the package counts as its absence
        return False


def require_rl(what: str, packages: tuple[str, ...] = RL_PACKAGES) -> None:
    """Raise ``ConfigError('<what> needs the rl extra: pip install "fti[rl]"')`` unless every one of
    ``packages`` is installed. Looks the packages up without importing them."""
    if not all(_installed(name) for name in packages):
        raise ConfigError(f'{what} needs the rl extra: pip install "fti[rl]"')
