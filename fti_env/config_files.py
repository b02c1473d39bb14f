"""The project's YAML configs (scenarios, suites, tuned gains, agent hyperparameters).

The repository keeps them in ``configs/`` at its top; ``fti_env/configs`` is a
link to that folder, so an editable install reads the checkout's files and a
wheel carries them as package data of ``fti_env`` (found through
:mod:`importlib.resources`, never through a path beside the source tree).
These files are read-only at run time: commands that write (``fti tune``,
``fti suite build``, ``fti train``, the studies) write to the paths they are
given, or under the working directory.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path
from typing import Any

import yaml

from fti_env.validation import ConfigError

#: the shipped configs folder (inside the installed package)
CONFIG_ROOT = Path(str(resources.files("fti_env") / "configs"))


def config_path(*parts: str) -> Path:
    """A path inside the shipped configs, e.g. ``config_path("suites", "dev.yaml")``."""
    return CONFIG_ROOT.joinpath(*parts)


def read_yaml(path: Path) -> Any:
    """Parse a YAML file; a syntax error names the file and line."""
    try:
        with open(path) as fh:
            return yaml.safe_load(fh)
    except yaml.YAMLError as exc:
        raise ConfigError(f"{path}: malformed YAML: {exc}") from None
