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

import re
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
#: the most values (scalars, lists and mappings) a file may hold: the shipped dev suite has 2610, and
#: building this many takes about a second (a 4 MiB list of zeros would hold two million)
MAX_YAML_NODES = 200_000
#: the deepest nesting of lists and mappings: the shipped configs nest 6 levels
MAX_YAML_DEPTH = 32


class _TooLarge(yaml.MarkedYAMLError):
    """A file over MAX_YAML_NODES or MAX_YAML_DEPTH, where the reading stopped."""


class _CoreResolver(yaml.resolver.BaseResolver):
    """YAML 1.2's core schema for plain (unquoted) scalars: ``true``/``false``, ``null``/``~``/empty,
    decimal, ``0o`` and ``0x`` integers, and floats with or without a dot (``1e4``, ``.5``, ``.inf``);
    anything else, and every quoted scalar, is a string. PyYAML's YAML 1.1 default reads ``1e4`` as a
    string, ``yes``/``on`` as true, ``010`` as 8 and ``1:30`` as 90; no shipped config relies on those."""


class _SafeDumper(yaml.SafeDumper):
    """``yaml.SafeDumper`` that also quotes the strings YAML 1.2 would read as something else (``1e4``,
    ``0o17``): what :func:`dump_yaml` writes, :func:`read_yaml` reads back equal."""


for _tag, _pattern, _first in (
        ("bool", r"true|True|TRUE|false|False|FALSE", "tTfF"),
        ("null", r"~|null|Null|NULL|", ["~", "n", "N", ""]),
        ("int", r"[-+]?[0-9]+|0o[0-7]+|0x[0-9a-fA-F]+", "-+0123456789"),
        ("float", r"[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?"
                  r"|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN)", "-+0123456789.")):
    for _cls in (_CoreResolver, _SafeDumper):
        _cls.add_implicit_resolver(f"tag:yaml.org,2002:{_tag}", re.compile(rf"^(?:{_pattern})$"), list(_first))


def dump_yaml(data: Any, stream=None, **options) -> str | None:
    """``yaml.safe_dump`` for the files :func:`read_yaml` reads: a string that YAML 1.2 would read as a
    number, a bool or null is quoted (``safe_dump`` writes ``1e4`` plain, as YAML 1.1 reads it as text)."""
    return yaml.dump(data, stream, Dumper=_SafeDumper, **options)


class _CoreConstructor(yaml.constructor.SafeConstructor):
    """PyYAML's safe constructor with YAML 1.2 integers: ``010`` is ten, ``0o10`` eight."""

    def construct_yaml_int(self, node):
        value = self.construct_scalar(node)
        try:
            return int(value, 0) if value.startswith(("0o", "0x")) else int(value, 10)
        except ValueError:  # Python refuses to read an integer of more than about 4300 digits
            raise yaml.constructor.ConstructorError(
                None, None, f"an integer of {len(value)} digits is too long", node.start_mark) from None


_CoreConstructor.add_constructor("tag:yaml.org,2002:int", _CoreConstructor.construct_yaml_int)


class _StrictComposer(yaml.composer.Composer):
    """PyYAML's composer that refuses anchors and aliases (an alias bomb expands to gigabytes from a
    few hundred bytes; our configs never need them), more than MAX_YAML_NODES values and nesting
    deeper than MAX_YAML_DEPTH (both stop the reading where they are reached)."""

    def __init__(self):
        super().__init__()
        self._n_nodes = 0  # values composed so far
        self._depth = 0  # lists and mappings open around the value being composed

    def compose_node(self, parent, index):
        event = self.peek_event()
        if isinstance(event, yaml.AliasEvent) or getattr(event, "anchor", None) is not None:
            kind = "alias" if isinstance(event, yaml.AliasEvent) else "anchor"
            raise yaml.constructor.ConstructorError(
                None, None, f"YAML {kind} '{event.anchor}' refused (write the value out in full)", event.start_mark)
        self._n_nodes += 1
        if self._n_nodes > MAX_YAML_NODES:
            raise _TooLarge(None, None, f"more than {MAX_YAML_NODES} values (lists, mappings and scalars)",
                            event.start_mark)
        depth = self._depth
        if depth >= MAX_YAML_DEPTH and isinstance(event, (yaml.SequenceStartEvent, yaml.MappingStartEvent)):
            raise _TooLarge(None, None, f"nested too deeply (more than {MAX_YAML_DEPTH} levels of lists and "
                                        f"mappings)", event.start_mark)
        self._depth = depth + 1
        try:
            return super().compose_node(parent, index)
        finally:
            self._depth = depth


class _StrictConstructor(_CoreConstructor):
    """Refuses duplicated mapping keys (YAML says keys are unique; PyYAML would silently keep the last)."""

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


class _PyStrictLoader(yaml.reader.Reader, yaml.scanner.Scanner, yaml.parser.Parser, _StrictComposer,
                      _StrictConstructor, _CoreResolver):
    """The strict loader on PyYAML's own (pure Python) parser."""

    def __init__(self, stream):
        yaml.reader.Reader.__init__(self, stream)
        yaml.scanner.Scanner.__init__(self)
        yaml.parser.Parser.__init__(self)
        _StrictComposer.__init__(self)
        _StrictConstructor.__init__(self)
        _CoreResolver.__init__(self)


_StrictLoader = _PyStrictLoader
if getattr(yaml, "__with_libyaml__", False):
    from yaml.cyaml import CParser

    class _CStrictLoader(_StrictComposer, CParser, _StrictConstructor, _CoreResolver):
        """The strict loader on libyaml's parser: seven times faster, the same values and errors."""

        def __init__(self, stream):
            CParser.__init__(self, stream)
            _StrictComposer.__init__(self)
            _StrictConstructor.__init__(self)
            _CoreResolver.__init__(self)

    _StrictLoader = _CStrictLoader


def _one_line(exc: yaml.YAMLError) -> str:
    """A YAML error as one line: where, then what."""
    mark = getattr(exc, "problem_mark", None)
    problem = getattr(exc, "problem", None) or str(exc)
    context = getattr(exc, "context", None)
    where = f"line {mark.line + 1}, column {mark.column + 1}: " if mark is not None else ""
    return " ".join(f"{where}{context + ': ' if context else ''}{problem}".split())


def read_yaml(path: Path) -> Any:
    """Parse a YAML file strictly; every failure is a :class:`ConfigError` naming the file.

    Read with YAML 1.2's core schema (:class:`_CoreResolver`). Refused: a file over
    :data:`MAX_YAML_BYTES`, bytes that are not UTF-8, anchors and aliases, duplicated keys,
    malformed YAML (with its line), more than :data:`MAX_YAML_NODES` values, nesting deeper
    than :data:`MAX_YAML_DEPTH`, and a path that cannot be read.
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
        return yaml.load(text, Loader=_StrictLoader)  # noqa: S506 - a SafeConstructor subclass
    except _TooLarge as exc:
        raise ConfigError(f"{path}: {_one_line(exc)}") from None
    except yaml.YAMLError as exc:
        raise ConfigError(f"{path}: malformed YAML: {_one_line(exc)}") from None
    except RecursionError:
        raise ConfigError(f"{path}: malformed YAML: nested too deeply") from None
