"""Accepted submissions: ``submissions/<name>/``, a method's results files and its ``submission.yaml``.

The metadata (:data:`METADATA`, strict YAML, every key checked; docs/submitting.md explains each):

- ``name``: the folder's name; ``authors``: a non-empty list of names; ``method``: what the method is;
- ``controller``: the name its results carry (the leaderboard row): a controller spec
  (``seraji_colbaugh:default``), ``policy:<path>``, or the label of a method of several training runs;
- ``code``: where the method's code is (a path in this repository or a URL); ``model``: its trained model
  (a path or URL), ``null`` for a law without one;
- ``config``: its gains, preset or training config (a mapping, or a text naming a file);
- ``training_budget``: what training cost (a mapping such as ``{timesteps: ..., runs: ...}``, or a text;
  ``none`` for a law that is not trained);
- ``results``: the results files in the folder, one per suite, each made by ``fti eval`` on a published
  suite (one shipped in ``configs/suites/``: ``paper``, ``dev``, ``test``) at its current version;
- optional: ``command`` (the ``fti eval`` command that made them), ``contact``, ``notes``.

:func:`read_submission` reads it at the boundary: the metadata, then every results file through
:func:`fti.results_check.read_results`, each of the submission's controller and a published suite; a
``.json`` in the folder that ``results`` does not list is refused (nothing is ranked unannounced).
``fti validate`` and ``fti leaderboard`` take a submission folder where they take a results file.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from fti_env.validation import ConfigError, as_name, as_text, check_keys

#: the metadata file of a submission folder
METADATA = "submission.yaml"
REQUIRED = ("name", "authors", "method", "controller", "code", "config", "training_budget", "results")
OPTIONAL = ("model", "command", "contact", "notes")


@dataclass(frozen=True)
class Submission:
    name: str
    folder: Path
    metadata: dict
    results: tuple[Path, ...]


def is_submission(path: str | Path) -> bool:
    """A folder holding :data:`METADATA`."""
    return (Path(path) / METADATA).is_file()


def _non_empty_text(field: str, value) -> str:
    if not isinstance(value, str) or not value.strip():
        raise ConfigError(f"{field}: expected a non-empty text, got {value!r}")
    return value


def _text_or_mapping(field: str, value):
    """A non-empty text or a non-empty mapping (gains, a training budget)."""
    if isinstance(value, dict):
        if not value:
            raise ConfigError(f"{field}: expected a non-empty mapping or text, got {{}}")
        return value
    return _non_empty_text(field, value)


def read_submission(folder: str | Path) -> Submission:
    """A submission folder, its metadata and its results files verified (the module docstring)."""
    from fti import results_check
    from fti.suites import available_suites, load_suite
    from fti_env.config_files import read_yaml

    folder = Path(folder)
    meta_path = folder / METADATA
    if not meta_path.is_file():
        raise ConfigError(f"{folder}: not a submission folder (no {METADATA}; see docs/submitting.md)")
    where = str(meta_path)
    cfg = check_keys(where, read_yaml(meta_path), [*REQUIRED, *OPTIONAL], REQUIRED)
    name = as_name(f"{where}: name", cfg["name"])
    if name != folder.resolve().name:
        raise ConfigError(f"{where}: name: {name!r}, but the folder is {folder.resolve().name!r}; a submission is "
                          "named by its folder")
    authors = cfg["authors"]
    if not isinstance(authors, list) or not authors:
        raise ConfigError(f"{where}: authors: expected a non-empty list of names, got {authors!r}")
    for i, a in enumerate(authors):
        as_name(f"{where}: authors[{i}]", a)
    _non_empty_text(f"{where}: method", cfg["method"])
    controller = as_name(f"{where}: controller", cfg["controller"])
    as_name(f"{where}: code", cfg["code"])
    if cfg.get("model") is not None:
        as_name(f"{where}: model", cfg["model"])
    _text_or_mapping(f"{where}: config", cfg["config"])
    _text_or_mapping(f"{where}: training_budget", cfg["training_budget"])
    for key in ("command", "contact", "notes"):
        if key in cfg:
            as_text(f"{where}: {key}", cfg[key])
    listed = cfg["results"]
    if not isinstance(listed, list) or not listed:
        raise ConfigError(f"{where}: results: expected a non-empty list of results file names, got {listed!r}")
    paths = []
    for i, entry in enumerate(listed):
        entry = as_name(f"{where}: results[{i}]", entry)
        if Path(entry).name != entry or not entry.endswith(".json") or entry.startswith("."):
            raise ConfigError(f"{where}: results[{i}]: {entry!r}: expected the name of a .json file in the folder")
        if entry in listed[:i]:
            raise ConfigError(f"{where}: results[{i}]: {entry!r} is listed twice")
        if not (folder / entry).is_file():
            raise ConfigError(f"{where}: results[{i}]: {str(folder / entry)!r} does not exist")
        paths.append(folder / entry)
    unlisted = sorted(p.name for p in folder.glob("*.json") if p.name not in listed)
    if unlisted:
        raise ConfigError(f"{where}: results: {unlisted} in the folder are not listed; list every results file")
    suites: dict[str, Path] = {}
    for i, path in enumerate(paths):
        data = results_check.read_results(path)
        if data["controller"] != controller:
            raise ConfigError(f"{path}: controller: {data['controller']!r}, but {where} names the submission's "
                              f"controller {controller!r}")
        suite = data["suite"]
        published = available_suites()
        if suite not in published or data["suite_version"] != load_suite(suite).version:
            current = {s: load_suite(s).version for s in published}
            raise ConfigError(f"{path}: suite: {suite!r} v{data['suite_version']}, but a submission is scored on "
                              f"a published suite at its current version: {current}")
        if suite in suites:
            raise ConfigError(f"{where}: results[{i}]: {path.name!r} is a second results file of suite {suite!r} "
                              f"(the first: {suites[suite].name!r}); one per suite")
        suites[suite] = path
    return Submission(name=name, folder=folder, metadata=cfg, results=tuple(paths))


def results_in(path: str | Path) -> list[Path]:
    """The results files a path names: a submission folder's (verified), a folder's ``*.json``, or the file."""
    path = Path(path)
    if is_submission(path):
        return list(read_submission(path).results)
    return sorted(path.glob("*.json")) if path.is_dir() else [path]
