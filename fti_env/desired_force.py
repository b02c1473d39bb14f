"""Desired force profile f_d(t), N (always > 0: the tool presses on the wall).

| kind     | keys                                   | f_d(t)                                    |
|----------|----------------------------------------|-------------------------------------------|
| constant | f_d_n                                  | f_d_n                                     |
| step     | f_d_n: [a, b, ...], switch_times_s     | a before the first switch, then b, ...    |
| ramp     | from_n, to_n, start_s, end_s           | linear from from_n to to_n over [start, end] |
| sine     | mean_n, amplitude_n, frequency_hz      | mean + amplitude sin(2 pi f t), amplitude < mean |

Every key is required (a desired force has no defaults). A step's switches lie strictly
inside the episode and at least one control period apart; the scenario checks that, as it
knows both (:mod:`fti_env.feasibility`, rule 5). Each kind is one class
below, registered under its ``kind`` name with :func:`register_force`: it owns
its parameters (dataclass fields), their checks, f_d(t), its maximum and its
random draw for a scenario family (:meth:`DesiredForce.draw`). A draw is made
around a level f_d drawn by the family, with the kind's draw parameters (the
ranges live in the family YAML, ``force_kinds:`` of ``configs/scenarios/random/*.yaml``):

| kind     | draw parameters (bounds)                                   | the drawn force                      |
|----------|------------------------------------------------------------|--------------------------------------|
| constant | -                                                          | f_d                                  |
| step     | ratio (> 0), switch_time_fraction ((0, 1))                 | f_d, then f_d ratio from fraction x duration (rounded to 1 ms) |
| ramp     | ratio (> 0), start_fraction, end_fraction ([0, 1], start < end) | f_d to f_d ratio over [start, end] x duration |
| sine     | amplitude_ratio ([0, 1)), frequency_hz (> 0)               | mean f_d, amplitude f_d amplitude_ratio |

Adding a kind is one class here plus its draw ranges in the family YAML files.
"""

from __future__ import annotations

import bisect
import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from fti_env.validation import (ConfigError, as_float, check_keys, choice, exact, float_list, increasing,
                                non_negative, positive)

_FORCES: dict[str, type["DesiredForce"]] = {}

_FRACTION = {"low": 0.0, "high": 1.0}
#: a switch lies strictly inside the episode (:mod:`fti_env.feasibility`, rule 5)
_OPEN_FRACTION = {"low": 0.0, "high": 1.0, "low_inclusive": False, "high_inclusive": False}
_POSITIVE = {"low": 0.0, "low_inclusive": False}


def register_force(cls: type["DesiredForce"]) -> type["DesiredForce"]:
    """Class decorator: make ``cls`` the desired force of kind ``cls.kind``."""
    if cls.kind in _FORCES:
        raise ValueError(f"desired force kind {cls.kind!r} is registered twice")
    _FORCES[cls.kind] = cls
    return cls


def force_kinds() -> tuple[str, ...]:
    """The registered desired-force kinds, in registration order."""
    return tuple(_FORCES)


def force_class(kind: Any, field_name: str = "force.kind") -> type["DesiredForce"]:
    """The class of a kind; an unknown kind is a ConfigError naming the registered ones."""
    return _FORCES[choice(field_name, kind, list(_FORCES))]


def _draw_value(r: tuple[float, float] | float, rng: np.random.Generator) -> float:
    return float(rng.uniform(*r)) if isinstance(r, tuple) else r


@dataclass(frozen=True)
class DesiredForce:
    """A desired force f_d(t); subclasses are frozen dataclasses whose fields are the kind's keys.

    ``DRAW_LIMITS`` maps each draw parameter of the kind to the bounds that
    :func:`fti_env.validation.as_float` checks on both ends of its family range.
    """

    kind: ClassVar[str] = ""
    DRAW_LIMITS: ClassVar[Mapping[str, Mapping[str, Any]]] = {}

    # ------------------------------------------------------------------ config
    @classmethod
    def from_config(cls, cfg: Any, field_name: str = "force") -> "DesiredForce":
        if not isinstance(cfg, Mapping) or "kind" not in cfg:
            raise ConfigError(f"{field_name}: expected a mapping with 'kind' (one of {list(force_kinds())})")
        kind_cls = force_class(cfg["kind"], f"{field_name}.kind")
        names = kind_cls.param_names()
        c = check_keys(field_name, cfg, ["kind", *names], required=names)
        return kind_cls._parse(c, field_name)

    @classmethod
    def _parse(cls, c: dict, f: str) -> "DesiredForce":
        raise NotImplementedError

    @classmethod
    def param_names(cls) -> tuple[str, ...]:
        """The kind's keys, in declaration order."""
        return tuple(fld.name for fld in dataclasses.fields(cls))

    @property
    def params(self) -> dict:
        """The kind's keys and values (lists where the config has lists)."""
        return {name: list(v) if isinstance(v, tuple) else v
                for name, v in ((n, getattr(self, n)) for n in self.param_names())}

    def to_config(self) -> dict:
        return {"kind": self.kind, **self.params}

    # ------------------------------------------------------------------ f_d(t)
    def __call__(self, t_s: float) -> float:
        raise NotImplementedError

    def max_n(self) -> float:
        """max over t of f_d(t) (N)."""
        raise NotImplementedError

    # ------------------------------------------------------------------ random draw
    @classmethod
    def parse_ranges(cls, cfg: Any, field_name: str) -> dict[str, tuple[float, float] | float]:
        """Draw ranges from a family file: every draw parameter as ``[low, high]`` (uniform) or a value (fixed),
        both ends inside the parameter's bounds."""
        names = list(cls.DRAW_LIMITS)
        cfg = check_keys(field_name, {} if cfg is None else cfg, names, required=names)
        out: dict[str, tuple[float, float] | float] = {}
        for key, value in cfg.items():
            name, limits = f"{field_name}.{key}", cls.DRAW_LIMITS[key]
            if isinstance(value, (list, tuple)):
                pair = float_list(name, value, length=2)
                lo, hi = (as_float(f"{name}[{i}]", v, **limits) for i, v in enumerate(pair))
                if hi < lo:
                    raise ConfigError(f"{name}: expected [low, high] with low <= high, got {[lo, hi]}")
                out[key] = (lo, hi)
            else:
                out[key] = as_float(name, value, **limits)
        cls._check_ranges(out, field_name)
        return out

    @classmethod
    def _check_ranges(cls, ranges: dict, field_name: str) -> None:
        """Checks across draw parameters (none by default)."""

    @classmethod
    def draw(cls, ranges: Mapping[str, tuple[float, float] | float], f_d_n: float, duration_s: float,
             rng: np.random.Generator) -> dict:
        """A force config of this kind around the level ``f_d_n`` (N) for an episode of ``duration_s``,
        from ``ranges`` (as :meth:`parse_ranges` returns; each ranged parameter uniform, in field order)."""
        raise NotImplementedError


@register_force
@dataclass(frozen=True)
class Constant(DesiredForce):
    f_d_n: float

    kind: ClassVar[str] = "constant"

    @classmethod
    def _parse(cls, c, f):
        return cls(positive(f"{f}.f_d_n", c["f_d_n"]))

    def __call__(self, t_s):
        return self.f_d_n

    def max_n(self):
        return self.f_d_n

    @classmethod
    def draw(cls, ranges, f_d_n, duration_s, rng):
        return {"kind": cls.kind, "f_d_n": f_d_n}


@register_force
@dataclass(frozen=True)
class Step(DesiredForce):
    f_d_n: tuple[float, ...]
    switch_times_s: tuple[float, ...]

    kind: ClassVar[str] = "step"
    DRAW_LIMITS: ClassVar = {"ratio": _POSITIVE, "switch_time_fraction": _OPEN_FRACTION}

    @classmethod
    def _parse(cls, c, f):
        values = float_list(f"{f}.f_d_n", c["f_d_n"], positive_values=True)
        times = increasing(f"{f}.switch_times_s", float_list(f"{f}.switch_times_s", c["switch_times_s"]))
        if len(values) != len(times) + 1:
            raise ConfigError(f"{f}: needs one more f_d_n value than switch_times_s "
                              f"(got {len(values)} values, {len(times)} switches)")
        return cls(tuple(values), tuple(times))

    def __call__(self, t_s):
        return self.f_d_n[bisect.bisect_right(self.switch_times_s, t_s)]

    def max_n(self):
        return max(self.f_d_n)

    @classmethod
    def draw(cls, ranges, f_d_n, duration_s, rng):
        ratio = _draw_value(ranges["ratio"], rng)
        t_sw = round(_draw_value(ranges["switch_time_fraction"], rng) * duration_s, 3)
        return {"kind": cls.kind, "f_d_n": [f_d_n, f_d_n * ratio], "switch_times_s": [t_sw]}


@register_force
@dataclass(frozen=True)
class Ramp(DesiredForce):
    from_n: float
    to_n: float
    start_s: float
    end_s: float

    kind: ClassVar[str] = "ramp"
    DRAW_LIMITS: ClassVar = {"ratio": _POSITIVE, "start_fraction": _FRACTION, "end_fraction": _FRACTION}

    @classmethod
    def _parse(cls, c, f):
        out = cls(positive(f"{f}.from_n", c["from_n"]), positive(f"{f}.to_n", c["to_n"]),
                  non_negative(f"{f}.start_s", c["start_s"]), non_negative(f"{f}.end_s", c["end_s"]))
        if out.end_s <= out.start_s:
            raise ConfigError(f"{f}.end_s: must be > start_s ({out.start_s}), got {out.end_s}")
        return out

    def __call__(self, t_s):
        u = min(1.0, max(0.0, (t_s - self.start_s) / (self.end_s - self.start_s)))
        return self.from_n + u * (self.to_n - self.from_n)

    def max_n(self):
        return max(self.from_n, self.to_n)

    @classmethod
    def _check_ranges(cls, ranges, field_name):
        latest_start = max(ranges["start_fraction"]) if isinstance(ranges["start_fraction"], tuple) \
            else ranges["start_fraction"]
        earliest_end = min(ranges["end_fraction"]) if isinstance(ranges["end_fraction"], tuple) \
            else ranges["end_fraction"]
        if earliest_end <= latest_start:
            raise ConfigError(f"{field_name}.end_fraction: every end must be after every start "
                              f"(start up to {exact(latest_start)}, end from {exact(earliest_end)})")

    @classmethod
    def draw(cls, ranges, f_d_n, duration_s, rng):
        ratio = _draw_value(ranges["ratio"], rng)
        start = _draw_value(ranges["start_fraction"], rng) * duration_s
        end = _draw_value(ranges["end_fraction"], rng) * duration_s
        return {"kind": cls.kind, "from_n": f_d_n, "to_n": f_d_n * ratio, "start_s": start, "end_s": end}


@register_force
@dataclass(frozen=True)
class Sine(DesiredForce):
    mean_n: float
    amplitude_n: float
    frequency_hz: float

    kind: ClassVar[str] = "sine"
    DRAW_LIMITS: ClassVar = {"amplitude_ratio": {"low": 0.0, "high": 1.0, "high_inclusive": False},
                             "frequency_hz": _POSITIVE}

    @classmethod
    def _parse(cls, c, f):
        out = cls(positive(f"{f}.mean_n", c["mean_n"]), non_negative(f"{f}.amplitude_n", c["amplitude_n"]),
                  positive(f"{f}.frequency_hz", c["frequency_hz"]))
        if out.amplitude_n >= out.mean_n:
            raise ConfigError(f"{f}.amplitude_n: must be < mean_n ({out.mean_n}) so f_d stays > 0")
        return out

    def __call__(self, t_s):
        return self.mean_n + self.amplitude_n * math.sin(2.0 * math.pi * self.frequency_hz * t_s)

    def max_n(self):
        return self.mean_n + self.amplitude_n

    @classmethod
    def draw(cls, ranges, f_d_n, duration_s, rng):
        amplitude = _draw_value(ranges["amplitude_ratio"], rng) * f_d_n
        return {"kind": cls.kind, "mean_n": f_d_n, "amplitude_n": amplitude,
                "frequency_hz": _draw_value(ranges["frequency_hz"], rng)}


FORCE_KINDS = force_kinds()  # every registered kind (the suites' coverage check reads it)
