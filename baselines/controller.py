"""The controller interface: what every force-tracking law (and every learned
policy) implements to be run on ``FTI/ForceTracking-v0`` and evaluated.

A controller is stateful and runs N episodes at once, one row each (``num_envs``,
default 1); its state is (N,) arrays. One episode is the N = 1 case:
:meth:`Controller.reset` starts it with the env's control period and action scale,
:meth:`Controller.act` maps one observation (layout in :mod:`fti_env.observation`)
to one action in [-1, 1] (``x_dc = action * x_dc_scale_m``), :meth:`Controller.trace`
gives its internal signals. The same on rows ``ids`` (an index array) of (N, obs)
observations: :meth:`Controller.reset_rows`, :meth:`Controller.act_rows`,
:meth:`Controller.trace_rows`. A law writes :meth:`Controller.compute_x_dc` (and
``_reset_rows``, ``trace_rows``) once, on rows; a row's numbers never depend on N
or on the other rows. A diverging law overflows to inf and NaN as IEEE arithmetic
does, without floating-point warnings. Gains are a frozen, validated dataclass, one set for every
row; named presets live in ``PRESETS``, and ``tuned`` in ``configs/tuned/``
(:mod:`baselines.tuned_gains`).
"""

from __future__ import annotations

import dataclasses
import math
from abc import ABC, abstractmethod
from typing import ClassVar

import numpy as np

from fti_env.observation import IDX
from fti_env.validation import ConfigError, as_int, check_keys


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
    """Maps observations to actions at the control rate, for ``num_envs`` episodes (rows) at once."""

    name: ClassVar[str]
    GAINS: ClassVar[type[Gains]]
    PRESETS: ClassVar[dict[str, Gains]]

    def __init__(self, gains: Gains, num_envs: int = 1):
        if not isinstance(gains, self.GAINS):
            raise ConfigError(f"gains: expected {self.GAINS.__name__}, got {type(gains).__name__}")
        self.gains = gains
        self.num_envs = as_int("num_envs", num_envs, low=1)
        self.dt_s = math.nan  # the control period, set by reset() from the env
        self.x_dc_scale_m = 0.2
        self.x_dc = np.zeros(self.num_envs)  # each row's last x_dc (m)
        self.started = np.zeros(self.num_envs, bool)  # each row's episode has had its first step
        self._starting = True  # some row has not had its first step yet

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

    # one episode: row 0

    def reset(self, dt_s: float, x_dc_scale_m: float) -> None:
        """Start an episode on every row: control period (s) and the env's action scale (m)."""
        self.reset_rows(np.arange(self.num_envs), dt_s, x_dc_scale_m)

    def act(self, obs: np.ndarray) -> np.ndarray:
        """One action in [-1, 1] (shape (1,), float32) from one observation."""
        return self.act_rows(ROW0, obs[None, :])

    def trace(self) -> dict[str, float]:
        """Internal signals for plots (e.g. the target stiffness k(t))."""
        return {key: float(v[0]) for key, v in self.trace_rows(ROW0).items()}

    # N rows

    def reset_rows(self, ids: np.ndarray, dt_s: float, x_dc_scale_m: float) -> None:
        """Start an episode on rows ``ids``; the period and scale are every row's."""
        self.dt_s = float(dt_s)
        self.x_dc_scale_m = float(x_dc_scale_m)
        self.x_dc[ids] = 0.0
        self.started[ids] = False
        self._starting = True
        self._reset_rows(ids)

    def _reset_rows(self, ids: np.ndarray) -> None:
        """Clear the per-episode state of rows ``ids`` (override)."""

    def act_rows(self, ids: np.ndarray, obs: np.ndarray) -> np.ndarray:
        """The actions in [-1, 1] (float32, one per row) of rows ``ids`` from their observations (one row each)."""
        first = None
        if self._starting:
            first = ~self.started[ids]
            self.started[ids] = True
            self._starting = np.count_nonzero(self.started) < self.num_envs
            if not np.count_nonzero(first):
                first = None
        obs = np.asarray(obs, np.float64)  # the float32 observations, exactly
        with np.errstate(all="ignore"):
            x_dc = self.compute_x_dc(ids, obs, first)
            self.x_dc[ids] = x_dc
            return unit_action(x_dc, self.x_dc_scale_m)

    @abstractmethod
    def compute_x_dc(self, ids: np.ndarray, obs: np.ndarray, first: np.ndarray | None) -> np.ndarray:
        """The compliant offsets x_dc = x_d - x_c (m) of rows ``ids`` for the next control period, from their
        observations ``obs`` (float64, one row each); ``first`` marks (over ``ids``) the rows at their episode's
        first step, None where there is none."""

    def trace_rows(self, ids: np.ndarray) -> dict[str, np.ndarray]:
        """Internal signals of rows ``ids``, one array per key (override)."""
        return {"x_dc_m": self.x_dc[ids]}

    def _start_filter_at_tool(self, ids: np.ndarray, obs: np.ndarray, first: np.ndarray | None) -> None:
        """On an episode's first step (rows ``first`` of ``ids``), put the row of ``self.filter`` at rest at
        x_dc = x_d - x: the compliant trajectory starts at the tool (bumpless), as x = x_c in the paper's ideal
        loop."""
        if first is not None:
            self.filter.reset(ids[first], column(obs[first], "x_d_m") - column(obs[first], "x_m"), 0.0)


ROW0 = np.zeros(1, np.int64)  # the one row of a single episode
ROW0.flags.writeable = False


def column(obs: np.ndarray, name: str) -> np.ndarray:
    """One named field of each observation row (float64 rows: a view)."""
    return obs[:, IDX[name]]


def unit_action(x_dc_m: np.ndarray, x_dc_scale_m: float) -> np.ndarray:
    """The env's actions x_dc / x_dc_scale_m clipped to [-1, 1], float32; NaN gives -1 (``fmax`` drops it)."""
    return np.fmax(np.minimum(x_dc_m / x_dc_scale_m, 1.0), -1.0, dtype=np.float32)
