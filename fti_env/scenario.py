"""A scenario is data: the wall, the desired force, the motion, the start, the
rates and the sensor. Loaded from YAML under ``configs/scenarios/`` by name
(``paper/fig6``), from a file path, or from a dict.

A YAML file holds either one scenario (top-level keys below) or a randomized
family (a ``family:`` key, see :mod:`fti_env.scenario_family`).

Scenario keys (SI units; defaults in brackets):

- ``name`` [the file's name]: a non-empty string on one line, ``description`` [""]: a string
- ``wall``: ``x_e_m`` (wall location at s = 0), ``profile`` (:mod:`fti_env.wall_profile`) [flat],
  ``stiffness`` (:mod:`fti_env.wall_stiffness`), ``contact``: ``spring`` | ``mujoco`` [spring]
- ``force``: desired force f_d(t) (:mod:`fti_env.desired_force`)
- ``x_d_m``: desired trajectory along the wall normal (constant)
- ``motion``: the move along the wall (:mod:`fti_env.motion`) [0.4 m up over 0.5..9.5 s]
- ``initial``: ``{kind: just_contact}`` (the paper: tool touching the wall, f = 0)
  or ``{kind: approach, gap_m: 0.01}`` (start gap_m in front of the wall) [just_contact]
- ``duration_s`` [10.0] (at most 60), ``control_hz`` [500], ``physics_hz`` [2000]: physics_hz
  must be a multiple of control_hz, >= 2000 and <= 100000
- ``sensor``: ``ideal`` or a sensor model (:mod:`fti_env.force_sensor`) [ideal]
- ``safety_force_n`` [300]: a force above it ends the episode (``safety_limit``)
- ``contact_loss_limit_s`` [1.0]: after first contact, losing contact for longer ends it (``contact_lost``)

Beyond each key's own bounds, a scenario must be physically feasible
(:func:`fti_env.feasibility.check_feasible`: k_e against the physics rate, f_d against
the safety limit and the arm's strength, the surface inside the workspace and slow
enough to follow, ...); :meth:`Scenario.from_config` checks it.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from fti_env.contact import CONTACT_MODELS
from fti_env.desired_force import DesiredForce
from fti_env.feasibility import MAX_DURATION_S, MAX_PHYSICS_HZ, check_feasible
from fti_env.force_sensor import SensorModel
from fti_env.motion import Motion
from fti_env.validation import (ConfigError, as_float, as_int, as_name, as_text, check_keys, choice, exact, from_source,
                                positive)
from fti_env.wall_profile import Flat, WallProfile
from fti_env.wall_stiffness import StiffnessSchedule

INITIAL_KINDS = ("just_contact", "approach")
_KEYS = ["name", "description", "wall", "force", "x_d_m", "motion", "initial", "duration_s", "control_hz",
         "physics_hz", "sensor", "safety_force_n", "contact_loss_limit_s"]


@dataclass(frozen=True)
class Wall:
    x_e_m: float
    stiffness: StiffnessSchedule
    profile: WallProfile = field(default_factory=Flat)
    contact: str = "spring"  # a name in fti_env.contact.CONTACT_MODELS

    def surface_m(self, s_m: float) -> float:
        """x_e(s): the surface's position along +x at distance s along the wall (m)."""
        return self.x_e_m + self.profile.offset(s_m)


class ControlGrid:
    """The control grid of an episode from its ``duration_s``, ``control_hz`` and ``physics_hz`` (fields of the
    dataclass that takes this in: :class:`Scenario` and :class:`~fti_env.surface_scenario.SurfaceScenario`)."""

    @property
    def substeps(self) -> int:
        return self.physics_hz // self.control_hz

    @property
    def control_period_s(self) -> float:
        return 1.0 / self.control_hz

    @property
    def n_control_steps(self) -> int:
        return int(round(self.duration_s * self.control_hz))


@dataclass(frozen=True)
class Scenario(ControlGrid):
    name: str
    wall: Wall
    force: DesiredForce
    x_d_m: float
    motion: Motion = field(default_factory=Motion)
    initial: str = "just_contact"
    gap_m: float = 0.0
    duration_s: float = 10.0
    control_hz: int = 500
    physics_hz: int = 2000
    sensor: SensorModel = field(default_factory=SensorModel)
    safety_force_n: float = 300.0
    contact_loss_limit_s: float = 1.0
    description: str = ""

    def f_d_rms_n(self) -> float:
        """RMS(f_d) (N) over the whole episode on the control grid t_k = k / control_hz, k = 0 .. n_control_steps:
        the score's fixed normaliser (:func:`fti.score.reference_rms_n`)."""
        return _f_d_rms_n(self)

    @classmethod
    def from_config(cls, cfg: Any, source: str = "scenario") -> "Scenario":
        """Validate a scenario mapping; errors name ``source`` and the field."""
        try:
            return cls._from_config(cfg, source)
        except ConfigError as exc:
            raise from_source(exc, source) from None

    @classmethod
    def _from_config(cls, cfg: Any, source: str) -> "Scenario":
        cfg = check_keys("scenario", cfg, _KEYS, required=["wall", "force", "x_d_m"])
        w = check_keys("wall", cfg["wall"], ["x_e_m", "profile", "stiffness", "contact"],
                       required=["x_e_m", "stiffness"])
        wall = Wall(
            x_e_m=as_float("wall.x_e_m", w["x_e_m"], low=0.3, high=0.5),
            stiffness=StiffnessSchedule.from_config(w["stiffness"]),
            profile=WallProfile.from_config(w.get("profile")),
            contact=choice("wall.contact", w.get("contact", "spring"), list(CONTACT_MODELS)),
        )
        if not CONTACT_MODELS[wall.contact].supports_profiles and wall.profile.kind != "flat":
            raise ConfigError(f"wall.profile.kind: the {wall.contact!r} contact model supports only 'flat', "
                              f"got {wall.profile.kind!r} (use contact: spring)")
        init = cfg.get("initial", {"kind": "just_contact"})
        if not isinstance(init, dict) or "kind" not in init:
            raise ConfigError(f"initial: expected a mapping with 'kind' (one of {list(INITIAL_KINDS)})")
        kind = choice("initial.kind", init["kind"], INITIAL_KINDS)
        gap = 0.0
        if kind == "approach":
            init = check_keys("initial", init, ["kind", "gap_m"], required=["gap_m"])
            gap = as_float("initial.gap_m", init["gap_m"], low=0.0, high=0.05, low_inclusive=False)
        else:
            check_keys("initial", init, ["kind"])
        control_hz = as_int("control_hz", cfg.get("control_hz", cls.control_hz), low=1)
        physics_hz = as_int("physics_hz", cfg.get("physics_hz", cls.physics_hz), low=2000, high=MAX_PHYSICS_HZ)
        if physics_hz % control_hz:
            raise ConfigError(f"physics_hz: must be a multiple of control_hz ({control_hz}), got {physics_hz}")
        duration = as_float("duration_s", cfg.get("duration_s", cls.duration_s), low=0.0, low_inclusive=False,
                            high=MAX_DURATION_S)
        if abs(duration * control_hz - round(duration * control_hz)) > 1e-9:
            raise ConfigError(f"duration_s: must be a whole number of control periods (1/{control_hz} s), "
                              f"got {exact(duration)}")
        motion = Motion.from_config(cfg.get("motion"))
        scenario = cls(
            name=as_name("name", cfg.get("name", source)),
            description=as_text("description", cfg.get("description", "")),
            wall=wall,
            force=DesiredForce.from_config(cfg["force"]),
            x_d_m=as_float("x_d_m", cfg["x_d_m"], low=0.3, high=0.6),
            motion=motion,
            initial=kind,
            gap_m=gap,
            duration_s=duration,
            control_hz=control_hz,
            physics_hz=physics_hz,
            sensor=SensorModel.from_config(cfg.get("sensor")),
            safety_force_n=positive("safety_force_n", cfg.get("safety_force_n", 300.0)),
            contact_loss_limit_s=positive("contact_loss_limit_s", cfg.get("contact_loss_limit_s", 1.0)),
        )
        check_feasible(scenario)
        return scenario

    def to_config(self) -> dict:
        """The scenario as a plain dict that :meth:`from_config` reads back to an equal scenario."""
        init = {"kind": self.initial} if self.initial == "just_contact" else {"kind": "approach", "gap_m": self.gap_m}
        return {
            "name": self.name, "description": self.description,
            "wall": {"x_e_m": self.wall.x_e_m, "profile": self.wall.profile.to_config(),
                     "stiffness": self.wall.stiffness.to_config(), "contact": self.wall.contact},
            "force": self.force.to_config(), "x_d_m": self.x_d_m, "motion": self.motion.to_config(),
            "initial": init, "duration_s": self.duration_s, "control_hz": self.control_hz,
            "physics_hz": self.physics_hz, "sensor": self.sensor.to_config(),
            "safety_force_n": self.safety_force_n, "contact_loss_limit_s": self.contact_loss_limit_s,
        }


def once_per_scenario(fn):
    """``fn(scenario)`` computed once per scenario (a suite's scenario is played and scored once per controller
    and seed), by an LRU cache; computed each time for a scenario with an unhashable part (a kind with a list
    field, say)."""
    cached = functools.lru_cache(maxsize=1024)(fn)

    @functools.wraps(fn)
    def call(scenario):
        try:
            return cached(scenario)
        except TypeError:
            return fn(scenario)

    return call


@once_per_scenario
def _f_d_rms_n(sc: Scenario) -> float:
    """:meth:`Scenario.f_d_rms_n`."""
    t = np.arange(sc.n_control_steps + 1) / sc.control_hz
    f_d = np.array([sc.force(float(tk)) for tk in t])
    return float(np.sqrt(np.mean(f_d**2)))
