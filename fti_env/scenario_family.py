"""Randomized scenario families (``random/train`` and friends).

A family file has ``family:`` (the ranges) and ``base:`` (scenario keys shared
by every member, as in :mod:`fti_env.scenario`). Each ``reset`` of an env made
with a family draws one member from the env's ``np_random``:

| key | meaning | draw |
|---|---|---|
| ``k_e_n_per_m: [lo, hi]`` | wall stiffness | log-uniform |
| ``stiffness_switch_probability`` | chance of one abrupt k_e switch | Bernoulli |
| ``stiffness_switch_time_fraction: [lo, hi]`` | the switch time as a fraction of ``duration_s`` (rounded to 1 ms) | uniform |
| ``stiffness_switch_ratio: [lo, hi]`` | new k_e / old k_e at the switch (the paper's Fig. 8 halves it) | log-uniform |
| ``profiles: {kind: {param: [lo, hi]}}`` | surface profiles to pick from, each with its parameters' ranges | uniform choice of kind (in file order); each ranged parameter uniform, a number fixed, one left out at the kind's default (:meth:`fti_env.wall_profile.WallProfile.draw`) |
| ``f_d_n: [lo, hi]`` | desired force level | uniform |
| ``force_kinds: {kind: {param: [lo, hi]}}`` | f_d(t) shapes to pick from around the drawn f_d level, each with its draw parameters' ranges | uniform choice of kind (in file order); each ranged parameter uniform, a number fixed; every draw parameter given (:meth:`fti_env.desired_force.DesiredForce.draw`) |
| ``x_e_offset_m: [lo, hi]`` | true wall location minus the nominal 0.4 m | uniform |
| ``x_d_depth_m: [lo, hi]`` | x_d minus the nominal 0.4 m | uniform |
| ``noise_probability`` | chance that the sensor is noisy (else ideal) | Bernoulli |
| ``noise_std_n: [lo, hi]`` | noise level of a noisy sensor (with a 200 Hz low-pass) | uniform |
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import TypeVar

import numpy as np

from fti_env.desired_force import force_class
from fti_env.scenario import Scenario
from fti_env.validation import ConfigError, as_float, as_name, as_text, check_keys, exact, float_list, from_source
from fti_env.wall_profile import profile_class

X_E_NOMINAL_M = 0.4
MAX_DRAWS = 100
_FAMILY_KEYS = ["k_e_n_per_m", "stiffness_switch_probability", "stiffness_switch_time_fraction", "stiffness_switch_ratio",
                "profiles", "f_d_n", "force_kinds", "x_e_offset_m", "x_d_depth_m", "noise_probability", "noise_std_n"]


_T = TypeVar("_T")


def first_valid_draw(name: str, draw: Callable[[], _T]) -> _T:
    """``draw()`` again while the scenario checks refuse it (a :class:`ConfigError`), up to MAX_DRAWS tries; then a
    ConfigError naming the family ``name`` and the last refusal. The draw loop of every family (wall and surface)."""
    last = None
    for _ in range(MAX_DRAWS):
        try:
            return draw()
        except ConfigError as exc:
            last = exc
    raise ConfigError(f"{name}: no valid draw in {MAX_DRAWS} tries; the last: {last}")


def _range(field: str, value, positive_values: bool = False) -> tuple[float, float]:
    lo, hi = float_list(field, value, length=2, positive_values=positive_values)
    if hi < lo:
        raise ConfigError(f"{field}: expected [low, high] with low <= high, got [{exact(lo)}, {exact(hi)}]")
    return lo, hi


def _probability(field: str, value) -> float:
    return as_float(field, value, low=0.0, high=1.0)


def _open_fraction_range(field: str, value) -> tuple[float, float]:
    """A range inside (0, 1): a switch time as a fraction of the episode (a switch lies strictly inside it)."""
    lo, hi = _range(field, value)
    bounds = {"low": 0.0, "high": 1.0, "low_inclusive": False, "high_inclusive": False}
    return as_float(f"{field}[0]", lo, **bounds), as_float(f"{field}[1]", hi, **bounds)


@dataclass(frozen=True)
class ScenarioFamily:
    name: str
    base: dict
    k_e_n_per_m: tuple[float, float]
    stiffness_switch_probability: float
    stiffness_switch_time_fraction: tuple[float, float]
    stiffness_switch_ratio: tuple[float, float]
    profiles: tuple[str, ...]
    profile_ranges: dict
    f_d_n: tuple[float, float]
    force_kinds: tuple[str, ...]
    force_ranges: dict
    x_e_offset_m: tuple[float, float]
    x_d_depth_m: tuple[float, float]
    noise_probability: float
    noise_std_n: tuple[float, float]
    description: str = ""

    @classmethod
    def from_config(cls, cfg: dict, source: str = "family") -> "ScenarioFamily":
        try:
            cfg = check_keys(source, cfg, ["name", "description", "family", "base"], required=["family"])
            f = check_keys("family", cfg["family"], _FAMILY_KEYS, required=_FAMILY_KEYS)
            profile_ranges = _kind_ranges(f["profiles"], "profiles", profile_class)
            force_ranges = _kind_ranges(f["force_kinds"], "force_kinds", force_class)
            base = cfg.get("base") or {}
            if not isinstance(base, dict):
                raise ConfigError(f"base: expected a mapping of scenario keys, got {base!r}")
            base = dict(base)
            for key in ("wall", "force", "x_d_m", "sensor", "name"):
                if key in base:
                    raise ConfigError(f"base.{key}: drawn by the family, not allowed in base")
            fam = cls(
                name=as_name("name", cfg.get("name", source)), base=base,
                description=as_text("description", cfg.get("description", "")),
                k_e_n_per_m=_range("family.k_e_n_per_m", f["k_e_n_per_m"], positive_values=True),
                stiffness_switch_probability=_probability("family.stiffness_switch_probability",
                                                          f["stiffness_switch_probability"]),
                stiffness_switch_time_fraction=_open_fraction_range("family.stiffness_switch_time_fraction",
                                                                    f["stiffness_switch_time_fraction"]),
                stiffness_switch_ratio=_range("family.stiffness_switch_ratio", f["stiffness_switch_ratio"],
                                              positive_values=True),
                profiles=tuple(profile_ranges), profile_ranges=profile_ranges, f_d_n=_range("family.f_d_n", f["f_d_n"], positive_values=True),
                force_kinds=tuple(force_ranges), force_ranges=force_ranges,
                x_e_offset_m=_range("family.x_e_offset_m", f["x_e_offset_m"]),
                x_d_depth_m=_range("family.x_d_depth_m", f["x_d_depth_m"]),
                noise_probability=_probability("family.noise_probability", f["noise_probability"]),
                noise_std_n=_range("family.noise_std_n", f["noise_std_n"]),
            )
            fam.sample(np.random.default_rng(0))  # validates base against the scenario schema
            return fam
        except ConfigError as exc:
            raise from_source(exc, source) from None

    def sample(self, rng: np.random.Generator, name: str | None = None) -> Scenario:
        """Draw one concrete scenario from the family. A draw that the scenario checks refuse (the
        physical feasibility rules of :mod:`fti_env.feasibility`) is drawn again, up to MAX_DRAWS
        times: the family is its ranges conditioned on feasibility (of 4000 draws, random/train has
        none refused, random/test 4: a large f_d into a soft wall pushes the tool out of the workspace)."""
        return first_valid_draw(self.name, lambda: Scenario.from_config(self._draw(rng, name), source=self.name))

    def _draw(self, rng: np.random.Generator, name: str | None) -> dict:
        duration = as_float("base.duration_s", self.base.get("duration_s", Scenario.duration_s))
        lo, hi = self.k_e_n_per_m
        k_e = float(math.exp(rng.uniform(math.log(lo), math.log(hi))))
        if rng.uniform() < self.stiffness_switch_probability:
            r_lo, r_hi = self.stiffness_switch_ratio
            k_e2 = k_e * float(math.exp(rng.uniform(math.log(r_lo), math.log(r_hi))))
            t_sw = round(float(rng.uniform(*self.stiffness_switch_time_fraction)) * duration, 3)
            stiffness = {"kind": "piecewise", "k_e_n_per_m": [k_e, k_e2], "switch_times_s": [t_sw]}
        else:
            stiffness = {"kind": "constant", "k_e_n_per_m": k_e}
        kind = str(rng.choice(self.profiles))
        profile = profile_class(kind).draw(self.profile_ranges[kind], rng)
        f_d = float(rng.uniform(*self.f_d_n))
        force_kind = str(rng.choice(self.force_kinds))
        force = force_class(force_kind).draw(self.force_ranges[force_kind], f_d, duration, rng)
        sensor = "ideal"
        if rng.uniform() < self.noise_probability:
            sensor = {"noise_std_n": float(rng.uniform(*self.noise_std_n)), "lowpass_hz": 200.0}
        cfg = {
            **self.base,
            "name": name or self.name,
            "wall": {"x_e_m": X_E_NOMINAL_M + float(rng.uniform(*self.x_e_offset_m)), "profile": profile,
                     "stiffness": stiffness},
            "force": force,
            "x_d_m": X_E_NOMINAL_M + float(rng.uniform(*self.x_d_depth_m)),
            "sensor": sensor,
        }
        return cfg


def _kind_ranges(cfg, field: str, class_of) -> dict[str, dict]:
    """``{kind: {param: (lo, hi) | value}}`` from the family's ``field`` mapping (``profiles``,
    ``force_kinds``); ``class_of(kind, field)`` is the kind's registry lookup."""
    if not isinstance(cfg, dict) or not cfg:
        raise ConfigError(f"family.{field}: expected a non-empty mapping {{kind: {{param: [low, high], ...}}}}, "
                          f"got {cfg!r}")
    return {str(kind): class_of(kind, f"family.{field}").parse_ranges(ranges, f"family.{field}.{kind}")
            for kind, ranges in cfg.items()}
