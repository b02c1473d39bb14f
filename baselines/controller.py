"""The controller interface: what every force-tracking law (and every learned
policy) implements to be run on ``FTI/ForceTracking-v0`` and evaluated.

A controller is stateful: :meth:`Controller.reset` starts an episode with the
env's control period and action scale, :meth:`Controller.act` maps one
observation (layout in :mod:`fti_env.observation`) to one action in [-1, 1]
(``x_dc = action * x_dc_scale_m``). Gains are a frozen, validated dataclass;
named presets live in ``PRESETS``, and ``tuned`` in ``configs/tuned/`` (:mod:`baselines.tuned_gains`).
"""

from __future__ import annotations

import dataclasses
import math
from abc import ABC, abstractmethod
from typing import ClassVar

import numpy as np

from fti_env.observation import IDX
from fti_env.validation import ConfigError, check_keys


@dataclasses.dataclass(frozen=True)
class Gains:
    """Base for a controller's gains; subclasses validate in ``__post_init__``."""

    @classmethod
    def from_dict(cls, values: dict, field: str = "gains"):
        names = [f.name for f in dataclasses.fields(cls)]
        check_keys(field, values, names)
        return cls(**values)

    def replace(self, **changes):
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)


class Controller(ABC):
    """Maps observations to actions at the control rate."""

    name: ClassVar[str]
    GAINS: ClassVar[type[Gains]]
    PRESETS: ClassVar[dict[str, Gains]]

    def __init__(self, gains: Gains):
        if not isinstance(gains, self.GAINS):
            raise ConfigError(f"gains: expected {self.GAINS.__name__}, got {type(gains).__name__}")
        self.gains = gains
        self.dt_s = math.nan  # the control period, set by reset() from the env
        self.x_dc_scale_m = 0.2
        self.x_dc = 0.0

    @classmethod
    def presets(cls) -> dict[str, Gains]:
        """The named presets: ``PRESETS`` plus ``tuned`` once ``fti tune`` has written it."""
        from baselines.tuned_gains import load_tuned_gains

        out = dict(cls.PRESETS)
        tuned = load_tuned_gains(cls.name, cls.GAINS)
        if tuned is not None:
            out["tuned"] = tuned
        return out

    @classmethod
    def from_preset(cls, preset: str) -> "Controller":
        presets = cls.presets()
        if preset not in presets:
            raise ConfigError(f"preset: {cls.name} has no preset {preset!r}; available: {sorted(presets)}")
        return cls(presets[preset])

    def reset(self, dt_s: float, x_dc_scale_m: float) -> None:
        """Start an episode: control period (s) and the env's action scale (m)."""
        self.dt_s = float(dt_s)
        self.x_dc_scale_m = float(x_dc_scale_m)
        self.x_dc = 0.0
        self._started = False
        self._reset_state()

    def _reset_state(self) -> None:
        """Clear per-episode state (override)."""

    def _start_filter_at_tool(self, obs: np.ndarray) -> bool:
        """On an episode's first step, put ``self.filter`` at rest at x_dc = x_d - x: the compliant
        trajectory starts at the tool (bumpless), as x = x_c in the paper's ideal loop. True on that step."""
        if self._started:
            return False
        self.filter.reset(obs_value(obs, "x_d_m") - obs_value(obs, "x_m"), 0.0)
        self._started = True
        return True

    @abstractmethod
    def compute_x_dc(self, obs: np.ndarray) -> float:
        """The compliant offset x_dc = x_d - x_c (m) to apply for the next control period."""

    def act(self, obs: np.ndarray) -> np.ndarray:
        """One action in [-1, 1] from one observation."""
        self.x_dc = float(self.compute_x_dc(obs))
        a = self.x_dc / self.x_dc_scale_m
        return np.array([min(1.0, max(-1.0, a))], dtype=np.float32)

    def trace(self) -> dict[str, float]:
        """Internal signals for plots (e.g. the target stiffness k(t)); override."""
        return {"x_dc_m": self.x_dc}


def obs_value(obs: np.ndarray, name: str) -> float:
    """One named entry of an observation."""
    return float(obs[IDX[name]])
