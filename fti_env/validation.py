"""Boundary checks for user input (kwargs, YAML, CLI flags).

Every error names the field and the allowed values. These helpers raise
:class:`ConfigError`, a ``ValueError``, so callers may catch either.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Iterable, Mapping
from typing import Any


class ConfigError(ValueError):
    """Invalid user input; the message names the field and what is allowed."""


def from_source(exc: ConfigError, source: str) -> ConfigError:
    """``exc`` naming the config it came from: ``source: `` put in front of its message unless it starts so
    already (raise it ``from None``)."""
    msg = str(exc)
    return ConfigError(msg if msg.startswith(source) else f"{source}: {msg}")


#: the most entries a list of numbers may have (a schedule's switches, a profile's points): far more than
#: any benchmark case needs, few enough that checking them stays instant
MAX_LIST_LENGTH = 1000


def exact(value: Any) -> str:
    """A number as error messages show it: ``%g`` where that is the exact value (``50``, ``1e+09``), else the
    shortest text that reads back to the same float (``0.5000001``, not ``%g``'s ``0.5``)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        try:
            value = float(value)  # a numpy scalar
        except (TypeError, ValueError):
            return repr(value)
    if isinstance(value, int):
        return _int_text(value)
    short = f"{value:g}"
    return short if float(short) == value else repr(float(value))


def _int_text(value: int) -> str:
    """An int's digits; Python refuses to write out more than about 4300 of them."""
    try:
        return str(value)
    except ValueError:
        return f"an integer of more than {sys.get_int_max_str_digits()} digits"


def check_keys(field: str, mapping: Any, allowed: Iterable[str], required: Iterable[str] = ()) -> dict:
    """Return ``mapping`` as a dict after rejecting unknown and missing keys."""
    if not isinstance(mapping, Mapping):
        raise ConfigError(f"{field}: expected a mapping, got {type(mapping).__name__}")
    allowed = list(allowed)
    unknown = sorted(set(mapping) - set(allowed), key=repr)  # keys of any type (YAML has int keys)
    if unknown:
        raise ConfigError(f"{field}: unknown key(s) {unknown}; allowed keys are {sorted(allowed)}")
    missing = [k for k in required if k not in mapping]
    if missing:
        raise ConfigError(f"{field}: missing required key(s) {missing}")
    return dict(mapping)


def as_float(field: str, value: Any, *, low: float | None = None, high: float | None = None,
             low_inclusive: bool = True, high_inclusive: bool = True) -> float:
    """Convert a number (an int or a float, never a bool or a string) to a finite float inside the
    given bounds or raise ConfigError.

    A string is refused even when it spells a number (``"40"``, ``"4_0"``): a quoted value in a YAML
    file is text, and :func:`fti_env.config_files.read_yaml` reads an unquoted ``1e4`` as a number.
    """
    if isinstance(value, str):
        raise ConfigError(f"{field}: expected a number, got the string {value!r} (write numbers unquoted)")
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ConfigError(f"{field}: expected a number, got {value!r}")
    try:
        value = float(value)
    except OverflowError:  # an int beyond the float range
        digits = _int_text(abs(value))
        digits = digits if digits.startswith("an integer") else f"an integer of {len(digits)} digits"
        raise ConfigError(f"{field}: must be finite, got {digits}") from None
    if not math.isfinite(value):
        raise ConfigError(f"{field}: must be finite, got {value}")
    if low is not None and (value < low or (value == low and not low_inclusive)):
        op = ">=" if low_inclusive else ">"
        raise ConfigError(f"{field}: must be {op} {exact(low)}, got {exact(value)}")
    if high is not None and (value > high or (value == high and not high_inclusive)):
        op = "<=" if high_inclusive else "<"
        raise ConfigError(f"{field}: must be {op} {exact(high)}, got {exact(value)}")
    return value


def positive(field: str, value: Any) -> float:
    """A finite number > 0."""
    return as_float(field, value, low=0.0, low_inclusive=False)


def non_negative(field: str, value: Any) -> float:
    """A finite number >= 0."""
    return as_float(field, value, low=0.0)


def as_int(field: str, value: Any, *, low: int | None = None, high: int | None = None) -> int:
    """An integer (bools rejected) in [low, high]."""
    if isinstance(value, bool) or not isinstance(value, int):
        raise ConfigError(f"{field}: expected an integer, got {value!r}")
    if low is not None and value < low:
        raise ConfigError(f"{field}: must be >= {low}, got {_int_text(value)}")
    if high is not None and value > high:
        raise ConfigError(f"{field}: must be <= {high}, got {_int_text(value)}")
    return value


def as_name(field: str, value: Any) -> str:
    """A name: a non-empty string on one line (names appear in tables, messages and file names)."""
    if not isinstance(value, str):
        raise ConfigError(f"{field}: expected a non-empty string, got {value!r}")
    if not value.strip():
        raise ConfigError(f"{field}: expected a non-empty string, got {value!r}")
    if not value.isprintable():
        raise ConfigError(f"{field}: expected a string of printable characters on one line, got {value!r}")
    return value


def as_text(field: str, value: Any) -> str:
    """A free text (a description): a string, possibly empty."""
    if not isinstance(value, str):
        raise ConfigError(f"{field}: expected a string, got {value!r}")
    return value


def choice(field: str, value: Any, allowed: Iterable[str]) -> str:
    """One of the allowed strings."""
    allowed = list(allowed)
    if value not in allowed:
        raise ConfigError(f"{field}: {value!r} is not one of {allowed}")
    return value


def float_list(field: str, value: Any, *, length: int | None = None, positive_values: bool = False) -> tuple[float, ...]:
    """A list of finite numbers, optionally of fixed length and all > 0; at most MAX_LIST_LENGTH of them."""
    if not isinstance(value, (list, tuple)):
        raise ConfigError(f"{field}: expected a list of numbers, got {value!r}")
    if length is not None and len(value) != length:
        raise ConfigError(f"{field}: expected {length} numbers, got {len(value)}")
    if len(value) > MAX_LIST_LENGTH:
        raise ConfigError(f"{field}: expected at most {MAX_LIST_LENGTH} numbers, got {len(value)}")
    conv = positive if positive_values else as_float
    return tuple(conv(f"{field}[{i}]", v) for i, v in enumerate(value))


def increasing(field: str, values: tuple[float, ...]) -> tuple[float, ...]:
    """Reject a sequence that is not strictly increasing."""
    for i, (a, b) in enumerate(zip(values, values[1:])):
        if b <= a:
            raise ConfigError(f"{field}: must be strictly increasing, got {field}[{i}] = {exact(a)} "
                              f"then {field}[{i + 1}] = {exact(b)}")
    return values
