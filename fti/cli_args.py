"""Checks of the command line's numbers and paths, run before any work starts.

Each raises :class:`fti_env.validation.ConfigError` naming the flag, the value and
what is allowed; ``fti``'s ``main`` turns it into one line on stderr and exit code 2.
An output path is checked by creating (and removing) a probe file in the nearest
folder that exists, so a read-only folder, ``/proc`` or a path through a file
fails in the first second instead of after an evaluation.
"""

from __future__ import annotations

import os
import re
import tempfile
from collections.abc import Sequence
from pathlib import Path

from fti_env.validation import ConfigError

_UNSAFE = re.compile(r"[^A-Za-z0-9._-]+")


def slug(text: str) -> str:
    """``text`` as one safe file-name component: runs of anything but letters, digits, ``.``,
    ``_`` and ``-`` become ``_``, ``:`` becomes ``-``, and no leading dot (so ``../../x`` or an
    absolute path can never leave the folder it is put in)."""
    out = _UNSAFE.sub("_", text.replace(":", "-")).lstrip(".")
    return out[:120] or "unnamed"


def _probe(folder: Path, flag: str, target: Path) -> None:
    """Create and remove a file in ``folder``, the nearest existing ancestor of ``target``."""
    if not folder.is_dir():
        raise ConfigError(f"{flag}: {str(target)!r} lies under {str(folder)!r}, which is not a folder")
    try:
        with tempfile.TemporaryFile(dir=folder, prefix=".fti-probe-"):
            pass
    except OSError as exc:
        raise ConfigError(f"{flag}: cannot write under {str(folder)!r} ({exc.strerror or exc})") from None


def _nearest_existing(path: Path) -> Path:
    p = path.absolute()
    while not p.exists() and p != p.parent:
        p = p.parent
    return p


def output_file(flag: str, value: str | Path, *, suffix: str | None = None,
                companions: Sequence[Path] = ()) -> Path:
    """A file the command will write: not a folder, with ``suffix`` if given, in a place we can
    write (its missing parent folders are created when it is written); ``companions`` are files
    written beside it (a results file's traces and table), checked the same way."""
    path = Path(value)
    if suffix is not None and path.suffix != suffix:
        raise ConfigError(f"{flag}: {str(path)!r} must end in {suffix!r}")
    for p in (path, *companions):
        if p.is_dir():
            raise ConfigError(f"{flag}: {str(p)!r} is a folder; give a file path")
    _probe(_nearest_existing(path.parent), flag, path)
    return path


def output_folder(flag: str, value: str | Path) -> Path:
    """A folder the command will write into (created if missing)."""
    path = Path(value)
    if path.exists() and not path.is_dir():
        raise ConfigError(f"{flag}: {str(path)!r} exists and is not a folder")
    _probe(_nearest_existing(path), flag, path)
    return path


def workers(flag: str, value: int, n_jobs: int | None = None) -> int:
    """Worker processes: 1 .. the CPU count; never more than there are jobs (the surplus would
    only start idle processes)."""
    cores = os.cpu_count() or 1
    if isinstance(value, bool) or not isinstance(value, int) or not 1 <= value <= cores:
        raise ConfigError(f"{flag}: must be an integer in 1..{cores} (this machine's CPUs), got {value!r}")
    return value if n_jobs is None else max(1, min(value, n_jobs))


def seeds(flag: str, values: Sequence[int] | None) -> list[int] | None:
    """Env seeds: non-negative integers, no repeats (a repeat counts one episode twice)."""
    if values is None:
        return None
    values = list(values)
    if not values:
        raise ConfigError(f"{flag}: give at least one seed")
    bad = [v for v in values if isinstance(v, bool) or not isinstance(v, int) or v < 0]
    if bad:
        raise ConfigError(f"{flag}: seeds must be integers >= 0, got {bad}")
    repeated = sorted({v for v in values if values.count(v) > 1})
    if repeated:
        raise ConfigError(f"{flag}: seeds must be distinct, {repeated} repeated")
    return values


def non_negative_int(flag: str, value: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < 0:
        raise ConfigError(f"{flag}: must be an integer >= 0, got {value!r}")
    return value


def positive_int(flag: str, value: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < 1:
        raise ConfigError(f"{flag}: must be an integer >= 1, got {value!r}")
    return value


def distinct_paths(flag: str, values: Sequence[str]) -> list[str]:
    """Input files named once each (the same file twice counts its episodes twice)."""
    seen: dict[Path, str] = {}
    for v in values:
        key = Path(v).resolve()
        if key in seen:
            raise ConfigError(f"{flag}: {v!r} is given twice (as {seen[key]!r})")
        seen[key] = v
    return list(values)


def write_text_atomic(path: Path, text: str) -> Path:
    """Write ``text`` to a temporary file beside ``path`` (mode 0644), then move it into place: a
    reader sees the old file or the new one, never a half-written one."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path
