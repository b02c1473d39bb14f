"""Wall stiffness schedule k_e(t), N/m.

``constant``: ``{kind: constant, k_e_n_per_m: 1.0e4}``.
``piecewise``: ``{kind: piecewise, k_e_n_per_m: [2.0e4, 1.0e4], switch_times_s: [5.0]}``:
abrupt switches; the value ``k_e_n_per_m[i]`` holds from ``switch_times_s[i-1]``
(inclusive) to ``switch_times_s[i]``. The switches lie strictly inside the episode and at
least one control period apart (checked with the scenario, :mod:`fti_env.feasibility` rule 5).
"""

from __future__ import annotations

import bisect
from dataclasses import dataclass

from fti_env.validation import ConfigError, check_keys, choice, float_list, increasing, positive

STIFFNESS_KINDS = ("constant", "piecewise")


@dataclass(frozen=True)
class StiffnessSchedule:
    """k_e(t): values_n_per_m[i] between switch_times_s[i-1] and switch_times_s[i]."""

    values_n_per_m: tuple[float, ...]
    switch_times_s: tuple[float, ...] = ()

    @classmethod
    def from_config(cls, cfg: dict, field_name: str = "wall.stiffness") -> "StiffnessSchedule":
        if not isinstance(cfg, dict) or "kind" not in cfg:
            raise ConfigError(f"{field_name}: expected a mapping with 'kind' (one of {list(STIFFNESS_KINDS)})")
        kind = choice(f"{field_name}.kind", cfg["kind"], STIFFNESS_KINDS)
        if kind == "constant":
            cfg = check_keys(field_name, cfg, ["kind", "k_e_n_per_m"], required=["k_e_n_per_m"])
            return cls((positive(f"{field_name}.k_e_n_per_m", cfg["k_e_n_per_m"]),))
        cfg = check_keys(field_name, cfg, ["kind", "k_e_n_per_m", "switch_times_s"],
                         required=["k_e_n_per_m", "switch_times_s"])
        values = float_list(f"{field_name}.k_e_n_per_m", cfg["k_e_n_per_m"], positive_values=True)
        times = increasing(f"{field_name}.switch_times_s",
                           float_list(f"{field_name}.switch_times_s", cfg["switch_times_s"], positive_values=True))
        if len(values) != len(times) + 1:
            raise ConfigError(f"{field_name}: needs one more k_e_n_per_m value than switch_times_s "
                              f"(got {len(values)} values, {len(times)} switches)")
        return cls(values, times)

    def __call__(self, t_s: float) -> float:
        """k_e at time t_s (N/m)."""
        return self.values_n_per_m[bisect.bisect_right(self.switch_times_s, t_s)]

    def to_config(self) -> dict:
        if not self.switch_times_s:
            return {"kind": "constant", "k_e_n_per_m": self.values_n_per_m[0]}
        return {"kind": "piecewise", "k_e_n_per_m": list(self.values_n_per_m),
                "switch_times_s": list(self.switch_times_s)}
