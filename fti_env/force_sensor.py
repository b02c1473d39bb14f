"""Force sensor model: what a controller sees of the normal contact force.

The true value is the contact force along the wall normal, ``f = k_e(t) * max(0,
x - x_e(s))`` for the "spring" wall (the paper's eq. 4) or MuJoCo's normal
contact force for the "mujoco" wall: the contact force acting on the tool tip,
not a wrist F/T reading (which would also carry the tool's weight and inertia).

Measured value, once per control step, in this order:

1. ``+ bias_n`` (constant offset, N);
2. ``+ N(0, noise_std_n^2)`` drawn from the env's ``np_random`` (N);
3. first-order low-pass with cut-off ``lowpass_hz`` (exact discretisation,
   ``y += (1 - exp(-2 pi f_c T)) (u - y)``; ``null`` = no filter);
4. quantisation to multiples of ``resolution_n`` (``0`` = none).

``ideal`` (all zero / null) returns the true force unchanged; it is the
default of the paper suite.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from fti_env.validation import as_float, check_keys, non_negative, positive


def lowpass_alpha(cutoff_hz: float, period_s: float) -> float:
    """Gain of a first-order low-pass sampled exactly at ``period_s``: ``y += alpha (u - y)``,
    ``alpha = 1 - exp(-2 pi f_c T)`` (the sensor's filter, and the de_f/dt filter of the envs)."""
    return 1.0 - math.exp(-2.0 * math.pi * cutoff_hz * period_s)


@dataclass(frozen=True)
class SensorModel:
    bias_n: float = 0.0
    noise_std_n: float = 0.0
    lowpass_hz: float | None = None
    resolution_n: float = 0.0

    @classmethod
    def from_config(cls, cfg: dict | str | None, field_name: str = "sensor") -> "SensorModel":
        if cfg is None or cfg == "ideal":
            return cls()
        cfg = check_keys(field_name, cfg, ["bias_n", "noise_std_n", "lowpass_hz", "resolution_n"])
        lp = cfg.get("lowpass_hz")
        return cls(
            bias_n=as_float(f"{field_name}.bias_n", cfg.get("bias_n", 0.0)),
            noise_std_n=non_negative(f"{field_name}.noise_std_n", cfg.get("noise_std_n", 0.0)),
            lowpass_hz=None if lp is None else positive(f"{field_name}.lowpass_hz", lp),
            resolution_n=non_negative(f"{field_name}.resolution_n", cfg.get("resolution_n", 0.0)),
        )

    @property
    def is_ideal(self) -> bool:
        return self.bias_n == 0 and self.noise_std_n == 0 and self.lowpass_hz is None and self.resolution_n == 0

    def to_config(self) -> dict:
        return {"bias_n": self.bias_n, "noise_std_n": self.noise_std_n, "lowpass_hz": self.lowpass_hz,
                "resolution_n": self.resolution_n}


class ForceSensor:
    """Stateful sampler of a :class:`SensorModel` at a fixed period."""

    def __init__(self, model: SensorModel, period_s: float):
        self.model = model
        self._alpha = 1.0 if model.lowpass_hz is None else lowpass_alpha(model.lowpass_hz, period_s)
        self._state: float | None = None
        self.ideal = model.is_ideal  # measure returns the true force unchanged

    def reset(self) -> None:
        self._state = None

    def measure(self, f_true_n: float, rng: np.random.Generator) -> float:
        m = self.model
        if self.ideal:
            return f_true_n
        u = f_true_n + m.bias_n
        if m.noise_std_n > 0:
            u += m.noise_std_n * rng.standard_normal()
        if self._state is None:
            self._state = u
        else:
            self._state += self._alpha * (u - self._state)
        y = self._state
        if m.resolution_n > 0:
            y = m.resolution_n * round(y / m.resolution_n)
        return y
