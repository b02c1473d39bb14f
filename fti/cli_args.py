"""Checks of the command line's numbers and paths, run before any work starts.

Each raises :class:`fti_env.validation.ConfigError` naming the flag, the value and
what is allowed; ``fti``'s ``main`` turns it into one line on stderr and exit code 2.
An output path is checked by creating (and removing) a probe file in the nearest
folder that exists, so a read-only folder, ``/proc`` or a path through a file
fails in the first second instead of after an evaluation.

The rules for outputs, the same for every command:

- an output (or a file written beside it) is never one of the files the command reads, by
  any name (a symlink or a hard link counts as the same file);
- an output never lies in the shipped data (the package's configs and its code, in a checkout
  or in an installed wheel) unless its path is given explicitly with ``--force``; defaults
  lie under ``runs/`` in the working directory;
- an output that exists is replaced only with ``--force``, except where replacing it is the
  command's documented job (``fti leaderboard --out``, ``fti bench --json``, ``fti demo``,
  ``fti run``, ``fti plot``);
- a name too long for the file system is refused up front, naming the flag.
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
    while not os.path.exists(p) and p != p.parent:  # os.path.exists: False for a name too long, no OSError
        p = p.parent
    return p


#: bytes a temporary file's name adds to the name of the file it becomes (written beside it, then
#: moved into place): "." + name + "." + 8 random characters + ".tmp"
_TMP_NAME_ROOM = 14


def _name_fits(flag: str, path: Path, room: int = _TMP_NAME_ROOM, what: str = "file") -> None:
    """Every component of ``path`` and the whole path fit the file system's limits (``NAME_MAX``,
    ``PATH_MAX``), with ``room`` bytes to spare for the temporary file it is first written as:
    otherwise the write would fail with "File name too long" after the work, naming no flag.
    ``what`` names the last component in the message (a file or a folder)."""
    folder = _nearest_existing(path.parent)
    try:
        name_max = os.pathconf(folder, "PC_NAME_MAX")
        path_max = os.pathconf(folder, "PC_PATH_MAX")
    except (OSError, ValueError):  # no such limits reported: the Linux values
        name_max, path_max = 255, 4096
    for part in path.absolute().parts[1:-1]:
        if len(os.fsencode(part)) > name_max:
            raise ConfigError(f"{flag}: {str(path)!r}: the folder name {part!r} is {len(os.fsencode(part))} "
                              f"bytes long; a name may have at most {name_max} here")
    size = len(os.fsencode(path.name))
    if size + room > name_max:
        why = f" (the file system's {name_max}, less {room} for the temporary file it is written as first)"
        raise ConfigError(f"{flag}: {str(path)!r}: the {what} name {path.name!r} is {size} bytes long; at most "
                          f"{name_max - room} allowed here{why if room else ''}")
    size = len(os.fsencode(str(path.absolute())))
    if size + room >= path_max:
        raise ConfigError(f"{flag}: {str(path)!r} is {size} bytes long as an absolute path; at most "
                          f"{path_max - room - 1} allowed here")


def _shipped_roots() -> list[Path]:
    """The folders that ship with the package, resolved: its configs (``config_path``; in a checkout
    ``configs/`` at the top) and the installed package folders ``fti``, ``fti_env``, ``agents`` and
    ``baselines`` (in a checkout, the checkout's; in a wheel, site-packages')."""
    from importlib.util import find_spec

    from fti_env.config_files import CONFIG_ROOT

    roots = [Path(os.path.realpath(CONFIG_ROOT))]
    for package in ("fti", "fti_env", "agents", "baselines"):
        spec = find_spec(package)  # finds the folder without running the package
        roots += [Path(os.path.realpath(p)) for p in (spec.submodule_search_locations or [])] if spec else []
    return roots


def shipped_root(path: str | Path) -> Path | None:
    """The shipped folder (see :func:`_shipped_roots`) that ``path`` lies in once every symlink is
    resolved, or ``None``."""
    real = Path(os.path.realpath(path))
    for root in _shipped_roots():
        if real == root or root in real.parents:
            return root
    return None


def _not_shipped(flag: str, path: Path, force: bool | None) -> None:
    """``path`` is not in the shipped data, unless ``force`` (``None``: the command has no ``--force``)."""
    root = shipped_root(path)
    if root is None or force:
        return
    how = "" if force is None else "; to replace shipped files on purpose, give the path explicitly with --force"
    raise ConfigError(f"{flag}: {str(path)!r} lies in the shipped data {str(root)!r} (the package's configs "
                      f"and code); write elsewhere, e.g. under runs/{how}")


def _same_file(a: Path, b: Path) -> bool:
    """``a`` and ``b`` name one file: the same path once symlinks are resolved, or (hard links) the
    same inode."""
    if os.path.realpath(a) == os.path.realpath(b):
        return True
    try:
        return os.path.samefile(a, b)
    except OSError:  # one of them does not exist (or cannot be named): not one file
        return False


def _not_an_input(flag: str, path: Path, reads: Sequence[str | Path]) -> None:
    """``path`` is none of the files the command reads."""
    for source in reads:
        if _same_file(path, Path(source)):
            raise ConfigError(f"{flag}: {str(path)!r} is the input {str(source)!r} (the same file); the command "
                              "never writes over what it reads: choose another path")


def output_file(flag: str, value: str | Path, *, suffix: str | None = None,
                companions: Sequence[Path] = (), reads: Sequence[str | Path] = (),
                force: bool | None = None) -> Path:
    """A file the command will write: not a folder, with ``suffix`` if given, with a name the
    file system takes, in a place we can write (its missing parent folders are created when it
    is written); ``companions`` are files written beside it (a results file's traces and table),
    checked the same way. Neither it nor a companion may be one of ``reads`` (the files the
    command reads) or lie in the shipped data; ``force`` is the command's ``--force`` (given with
    an explicit path) and allows the latter, ``None`` where the command has none."""
    path = Path(value)
    if suffix is not None and path.suffix != suffix:
        raise ConfigError(f"{flag}: {str(path)!r} must end in {suffix!r}")
    for p in (path, *companions):
        # a companion's temporary file is named after ``path`` (the results file), not after itself
        _name_fits(flag, p, room=_TMP_NAME_ROOM if p is path else 0)
        if p.is_dir():
            raise ConfigError(f"{flag}: {str(p)!r} is a folder; give a file path")
        _not_an_input(flag, p, reads)
        _not_shipped(flag, p, force)
    _probe(_nearest_existing(path.parent), flag, path)
    return path


def output_folder(flag: str, value: str | Path, *, force: bool | None = None) -> Path:
    """A folder the command will write into (created if missing), with names the file system
    takes and not in the shipped data (``force`` as for :func:`output_file`)."""
    path = Path(value)
    _name_fits(flag, path, room=0, what="folder")  # the files put in it are checked as they are named
    if path.exists() and not path.is_dir():
        raise ConfigError(f"{flag}: {str(path)!r} exists and is not a folder")
    _not_shipped(flag, path, force)
    _probe(_nearest_existing(path), flag, path)
    return path


def replaceable(flag: str, paths: Sequence[Path], force: bool) -> None:
    """Outputs that exist already are replaced only with ``--force``: a second run never replaces
    the first run's results unasked."""
    existing = [str(p) for p in paths if os.path.lexists(p)]
    if existing and not force:
        raise ConfigError(f"{flag}: {existing[0]!r} exists; pass --force to replace it"
                          + (f" (and {existing[1:]})" if len(existing) > 1 else ""))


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
    reader sees the old file or the new one, never a half-written one, and no temporary file is left."""
    from fti.stopping import deferred

    path.parent.mkdir(parents=True, exist_ok=True)
    with deferred():  # a stop (SIGINT, SIGTERM) waits for this short write: never between mkstemp and cleanup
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
