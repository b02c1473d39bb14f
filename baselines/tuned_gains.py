"""Where the ``tuned`` presets live: the shipped ``configs/tuned/<controller>.yaml``, written by ``fti tune``
(which writes under the working directory, ``runs/tuned/`` by default; ``make tune``, run from the checkout's
root, replaces the shipped presets with ``--out-dir configs/tuned --force``).

Each file records the gains, the search that found them and its objective, so
a ``tuned`` preset is reproducible: re-running the command in ``generated_by``
regenerates the file.
"""

from __future__ import annotations

import copy
import functools
from pathlib import Path

from fti_env.config_files import config_path, dump_yaml, read_yaml
from fti_env.validation import ConfigError

TUNED_DIR = config_path("tuned")


def tuned_path(controller: str) -> Path:
    return TUNED_DIR / f"{controller}.yaml"


def load_tuned_gains(controller: str, gains_cls):
    """The tuned gains of ``controller`` or None if it has not been tuned."""
    path = tuned_path(controller)
    if not path.is_file():
        return None
    stat = path.stat()  # read again only when the file changed (a controller is made per evaluated episode)
    cfg = _read_tuned(str(path), stat.st_mtime_ns, stat.st_size)
    if not isinstance(cfg, dict) or "gains" not in cfg:
        raise ConfigError(f"{path}: expected a mapping with 'gains'")
    try:
        return gains_cls.from_dict(copy.deepcopy(cfg["gains"]))  # the cached mapping stays as read
    except ConfigError as exc:
        raise ConfigError(f"{path}: {exc}") from None


@functools.lru_cache(maxsize=32)
def _read_tuned(path: str, mtime_ns: int, size: int):
    """A tuned preset file's contents, cached by path, modification time and size."""
    return read_yaml(Path(path))


def write_tuned_gains(controller: str, record: dict, out_dir: Path = Path("runs") / "tuned") -> Path:
    """Write a tuned preset to ``out_dir/<controller>.yaml`` (relative to the working directory)."""
    path = Path(out_dir) / f"{controller}.yaml"
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w") as fh:
        dump_yaml(record, fh, sort_keys=False)  # quoted where read_yaml would read text as a number
    return path
