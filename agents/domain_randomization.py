"""Domain randomisation a user switches on: ``randomize={...}`` of the agents' v1 envs
(``FTI/GainTuning-v1``, ``FTI/Residual-v0``), drawn afresh at every reset.

Each key is a ``[low, high]`` range, drawn uniformly (``*_scale`` keys log-uniformly):

| key | what it changes | unit |
|-----|-----------------|------|
| ``payload_kg`` | mass added to the tool body (``model.body_mass``) | kg |
| ``joint_damping_scale`` | factor on the arm's joint damping (``model.dof_damping``) | - |
| ``inner_gain_scale`` | factor on the inner loop's gains k_x and k_v (``env.set_inner_loop_gains``) | - |
| ``sensor_noise_std_n`` | the scenario's sensor noise std | N |
| ``sensor_bias_n`` | the scenario's sensor bias | N |

The plant is put back to the model's own values before each draw, so a draw never
accumulates. Sensor delay is not randomised: the sensor model has no delay yet. Only
training envs randomise; evaluation runs the suites' scenarios as they are.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from fti_env.validation import ConfigError, check_keys

KEYS = ("payload_kg", "joint_damping_scale", "inner_gain_scale", "sensor_noise_std_n", "sensor_bias_n")
LOG_UNIFORM = ("joint_damping_scale", "inner_gain_scale")
N_JOINTS = 7


@dataclasses.dataclass(frozen=True)
class DomainRandomization:
    ranges: dict

    @classmethod
    def from_config(cls, cfg: dict | None) -> "DomainRandomization | None":
        if cfg is None or cfg is False or cfg == {}:
            return None
        if not isinstance(cfg, dict):
            raise ConfigError(f"randomize: expected a mapping of {list(KEYS)} to [low, high], got {cfg!r}")
        check_keys("randomize", cfg, list(KEYS))
        ranges = {}
        for key, value in cfg.items():
            if (not isinstance(value, (list, tuple)) or len(value) != 2
                    or not all(isinstance(v, (int, float)) and math.isfinite(v) for v in value) or value[0] > value[1]):
                raise ConfigError(f"randomize.{key}: expected [low, high] with low <= high, got {value!r}")
            low, high = float(value[0]), float(value[1])
            if key in LOG_UNIFORM and low <= 0:
                raise ConfigError(f"randomize.{key}: a scale must be > 0, got {value!r}")
            if key in ("payload_kg", "sensor_noise_std_n") and low < 0:
                raise ConfigError(f"randomize.{key}: must be >= 0, got {value!r}")
            ranges[key] = (low, high)
        return cls(ranges)

    def draw(self, rng: np.random.Generator) -> dict[str, float]:
        out = {}
        for key in KEYS:
            if key in self.ranges:
                low, high = self.ranges[key]
                out[key] = float(np.exp(rng.uniform(np.log(low), np.log(high)))) if key in LOG_UNIFORM else \
                    float(rng.uniform(low, high))
        return out

    @staticmethod
    def scenario_config(scenario_cfg: dict, draw: dict) -> dict:
        """The scenario with the draw's sensor values."""
        sensor = dict(scenario_cfg.get("sensor") or {})
        if "sensor_noise_std_n" in draw:
            sensor["noise_std_n"] = draw["sensor_noise_std_n"]
        if "sensor_bias_n" in draw:
            sensor["bias_n"] = draw["sensor_bias_n"]
        return {**scenario_cfg, "sensor": sensor} if sensor else scenario_cfg


class PlantRandomizer:
    """Sets the draw's plant values on a ForceTracking env (before its reset), from the model's own values."""

    def __init__(self, env):
        self.env = env
        m = env.model
        self.tool_body = m.site_bodyid[m.site("tool_tip").id]
        self.mass0 = float(m.body_mass[self.tool_body])
        self.damping0 = m.dof_damping[:N_JOINTS].copy()
        self.gains0 = env.inner.gains.to_config()  # fti_env.arm.InnerLoopGains
        self.k_x0, self.k_v0 = self.gains0["k_x_per_s"], self.gains0["k_v_per_s"]

    def apply(self, draw: dict) -> None:
        m = self.env.model
        m.body_mass[self.tool_body] = self.mass0 + draw.get("payload_kg", 0.0)
        m.dof_damping[:N_JOINTS] = self.damping0 * draw.get("joint_damping_scale", 1.0)
        g = draw.get("inner_gain_scale", 1.0)
        self.env.set_inner_loop_gains({**self.gains0, "k_x_per_s": self.k_x0 * g, "k_v_per_s": self.k_v0 * g})
