"""Boundary checks for user input (kwargs, YAML, CLI flags).

Every error names the field and the allowed values. These helpers raise
:class:`ConfigError`, a ``ValueError``, so callers may catch either.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from typing import Any


class ConfigError(ValueError):
    """Invalid user input; the message names the field and what is allowed."""


def check_keys(field: str, mapping: Any, allowed: Iterable[str], required: Iterable[str] = ()) -> dict:
    """Return ``mapping`` as a dict after rejecting unknown and missing keys."""
    if not isinstance(mapping, Mapping):
        raise ConfigError(f"{field}: expected a mapping, got {type(mapping).__name__}")
    allowed = list(allowed)
    unknown = sorted(set(mapping) - set(allowed))
    if unknown:
        raise ConfigError(f"{field}: unknown key(s) {unknown}; allowed keys are {sorted(allowed)}")
    missing = [k for k in required if k not in mapping]
    if missing:
        raise ConfigError(f"{field}: missing required key(s) {missing}")
    return dict(mapping)


def as_float(field: str, value: Any, *, low: float | None = None, high: float | None = None,
             low_inclusive: bool = True, high_inclusive: bool = True) -> float:
    """Convert to a finite float inside the given bounds or raise ConfigError.

    Numeric strings are accepted because PyYAML (YAML 1.1) reads ``1e4`` as a string.
    """
    if isinstance(value, str):
        try:
            value = float(value)
        except ValueError:
            raise ConfigError(f"{field}: expected a number, got {value!r}") from None
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ConfigError(f"{field}: expected a number, got {value!r}")
    try:
        value = float(value)
    except OverflowError:  # an int beyond the float range
        raise ConfigError(f"{field}: must be finite, got an integer of {len(str(abs(value)))} digits") from None
    if not math.isfinite(value):
        raise ConfigError(f"{field}: must be finite, got {value}")
    if low is not None and (value < low or (value == low and not low_inclusive)):
        op = ">=" if low_inclusive else ">"
        raise ConfigError(f"{field}: must be {op} {low:g}, got {value:g}")
    if high is not None and (value > high or (value == high and not high_inclusive)):
        op = "<=" if high_inclusive else "<"
        raise ConfigError(f"{field}: must be {op} {high:g}, got {value:g}")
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
        raise ConfigError(f"{field}: must be >= {low}, got {value}")
    if high is not None and value > high:
        raise ConfigError(f"{field}: must be <= {high}, got {value}")
    return value


def choice(field: str, value: Any, allowed: Iterable[str]) -> str:
    """One of the allowed strings."""
    allowed = list(allowed)
    if value not in allowed:
        raise ConfigError(f"{field}: {value!r} is not one of {allowed}")
    return value


def float_list(field: str, value: Any, *, length: int | None = None, positive_values: bool = False) -> tuple[float, ...]:
    """A list of finite numbers, optionally of fixed length and all > 0."""
    if not isinstance(value, (list, tuple)):
        raise ConfigError(f"{field}: expected a list of numbers, got {value!r}")
    if length is not None and len(value) != length:
        raise ConfigError(f"{field}: expected {length} numbers, got {len(value)}")
    conv = positive if positive_values else as_float
    return tuple(conv(f"{field}[{i}]", v) for i, v in enumerate(value))


def increasing(field: str, values: tuple[float, ...]) -> tuple[float, ...]:
    """Reject a sequence that is not strictly increasing."""
    if any(b <= a for a, b in zip(values, values[1:])):
        raise ConfigError(f"{field}: must be strictly increasing, got {list(values)}")
    return values
