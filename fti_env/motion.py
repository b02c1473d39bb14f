"""Motion along the wall (world +z, upward), the paper's 0.4 m move.

A minimum-jerk (quintic) profile from height ``z_start_m`` to
``z_start_m + length_m`` between ``start_s`` and ``end_s``; at rest before and
after. ``s(t)`` is the distance travelled, the argument of the wall profile.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

from fti_env.validation import ConfigError, as_float, check_keys, exact, non_negative


@dataclass(frozen=True)
class Motion:
    length_m: float = 0.4
    start_s: float = 0.5
    end_s: float = 9.5
    z_start_m: float = 0.3

    @classmethod
    def from_config(cls, cfg: dict | None, field_name: str = "motion") -> "Motion":
        cfg = check_keys(field_name, cfg or {}, ["length_m", "start_s", "end_s", "z_start_m"])
        out = cls(
            length_m=as_float(f"{field_name}.length_m", cfg.get("length_m", cls.length_m), low=0.0, high=0.4),
            start_s=non_negative(f"{field_name}.start_s", cfg.get("start_s", cls.start_s)),
            end_s=non_negative(f"{field_name}.end_s", cfg.get("end_s", cls.end_s)),
            z_start_m=as_float(f"{field_name}.z_start_m", cfg.get("z_start_m", cls.z_start_m), low=0.25, high=0.75),
        )
        if out.end_s <= out.start_s:
            raise ConfigError(f"{field_name}.end_s: must be > start_s ({out.start_s}), got {out.end_s}")
        if out.z_start_m + out.length_m > 0.75:
            raise ConfigError(f"{field_name}: z_start_m + length_m must be <= 0.75 m (the arm's workspace), "
                              f"got {exact(out.z_start_m + out.length_m)}")
        return out

    def __call__(self, t_s: float) -> tuple[float, float, float]:
        """(s, ds/dt, d2s/dt2) at time t_s: distance along the wall (m), speed (m/s), acceleration (m/s^2)."""
        dur = self.end_s - self.start_s
        u = (t_s - self.start_s) / dur
        if u <= 0.0:
            return 0.0, 0.0, 0.0
        if u >= 1.0:
            return self.length_m, 0.0, 0.0
        L = self.length_m
        s = L * (10 * u**3 - 15 * u**4 + 6 * u**5)
        v = L * (30 * u**2 - 60 * u**3 + 30 * u**4) / dur
        a = L * (60 * u - 180 * u**2 + 120 * u**3) / dur**2
        return s, v, a

    def peak_speed_m_s(self) -> float:
        """max ds/dt (m/s): the minimum-jerk profile peaks at mid-move at 15/8 length / duration."""
        return 1.875 * self.length_m / (self.end_s - self.start_s)

    def peak_acceleration_m_s2(self) -> float:
        """max |d2s/dt2| (m/s^2): 10 / sqrt(3) length / duration^2, at u = 1/2 -+ sqrt(3)/6."""
        dur = self.end_s - self.start_s
        return 10.0 / math.sqrt(3.0) * self.length_m / dur / dur

    def to_config(self) -> dict:
        return {"length_m": self.length_m, "start_s": self.start_s, "end_s": self.end_s, "z_start_m": self.z_start_m}


@functools.lru_cache(maxsize=256)
def on_grid(motion: Motion, period_s: float, n_steps: int) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """s(t_k) and ds/dt(t_k) at t_k = k period_s, k = 0 .. n_steps (``motion(k * period_s)``, computed once per
    motion and grid): what the env reads at every control step and the metrics compare with."""
    sv = [motion(k * period_s)[:2] for k in range(n_steps + 1)]
    return tuple(s for s, _ in sv), tuple(v for _, v in sv)
