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


#: the largest YAML file read (bytes): a shipped suite is about 27 kB, so 4 MiB leaves room for
#: suites a hundred times larger while a runaway or hostile file fails at once
MAX_YAML_BYTES = 4 * 1024 * 1024


class _StrictLoader(yaml.SafeLoader):
    """``yaml.SafeLoader`` that refuses anchors and aliases (an alias bomb expands to gigabytes
    from a few hundred bytes; our configs never need them) and duplicated mapping keys
    (YAML says keys are unique; PyYAML would silently keep the last)."""

    def compose_node(self, parent, index):
        event = self.peek_event()
        if isinstance(event, yaml.AliasEvent) or getattr(event, "anchor", None) is not None:
            kind = "alias" if isinstance(event, yaml.AliasEvent) else "anchor"
            raise yaml.constructor.ConstructorError(
                None, None, f"YAML {kind} '{event.anchor}' refused (write the value out in full)", event.start_mark)
        return super().compose_node(parent, index)

    def construct_mapping(self, node, deep=False):
        seen: dict = {}
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=True)
            try:
                first = seen.setdefault(key, key_node.start_mark)
            except TypeError:  # an unhashable key: PyYAML's own message follows
                break
            if first is not key_node.start_mark:
                raise yaml.constructor.ConstructorError(
                    "while constructing a mapping", node.start_mark,
                    f"duplicated key {key!r} (first at line {first.line + 1})", key_node.start_mark)
        return super().construct_mapping(node, deep)


def _one_line(exc: yaml.YAMLError) -> str:
    """A YAML error as one line: where, then what."""
    mark = getattr(exc, "problem_mark", None)
    problem = getattr(exc, "problem", None) or str(exc)
    context = getattr(exc, "context", None)
    where = f"line {mark.line + 1}, column {mark.column + 1}: " if mark is not None else ""
    return " ".join(f"{where}{context + ': ' if context else ''}{problem}".split())


def read_yaml(path: Path) -> Any:
    """Parse a YAML file strictly; every failure is a :class:`ConfigError` naming the file.

    Refused: a file over :data:`MAX_YAML_BYTES`, bytes that are not UTF-8, anchors and
    aliases, duplicated keys, malformed YAML (with its line), nesting deeper than Python's
    recursion limit, and a path that cannot be read.
    """
    try:
        with open(path, "rb") as fh:
            raw = fh.read(MAX_YAML_BYTES + 1)
    except OSError as exc:
        raise ConfigError(f"{path}: cannot read: {exc.strerror or exc}") from None
    if len(raw) > MAX_YAML_BYTES:
        raise ConfigError(f"{path}: larger than the {MAX_YAML_BYTES} bytes a config may have")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ConfigError(f"{path}: not UTF-8 text (byte {exc.start}: {raw[exc.start:exc.start + 1]!r})") from None
    try:
        return yaml.load(text, Loader=_StrictLoader)  # noqa: S506 - a SafeLoader subclass
    except yaml.YAMLError as exc:
        raise ConfigError(f"{path}: malformed YAML: {_one_line(exc)}") from None
    except RecursionError:
        raise ConfigError(f"{path}: malformed YAML: nested too deeply") from None
