"""Pure (fixed-stiffness) impedance control, the paper's Fig. 5 and the floor of the score.

    m x_dc'' + b x_dc' + k x_dc = f        (eq. 2 with x_dc = x_d - x_c)

Sign convention: a positive contact force f pushes x_dc positive, i.e. the
compliant trajectory x_c = x_d - x_dc backs away from the wall. With an ideal
inner loop and a spring wall the steady force is ``k k_e / (k + k_e) (x_d - x_e)``
(eq. 5): 18.18 N for the paper's Fig. 5, whatever f_d is; the law cannot track
force. Sampled exactly (zero-order hold of f, :mod:`baselines.impedance_filter`);
the filter starts at rest at x_dc = x_d - x, the tool's position, like
:mod:`baselines.lee_buss`.

Preset ``paper``: (m, b, k) = (1, 1e2, 1e3).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from baselines.controller import Controller, Gains, column
from baselines.impedance_filter import ImpedanceFilter
from fti_env.validation import positive


@dataclasses.dataclass(frozen=True)
class PureImpedanceGains(Gains):
    m_kg: float = 1.0
    b_n_s_per_m: float = 100.0
    k_n_per_m: float = 1.0e3

    def __post_init__(self):
        positive("gains.m_kg", self.m_kg)
        positive("gains.b_n_s_per_m", self.b_n_s_per_m)
        positive("gains.k_n_per_m", self.k_n_per_m)


class PureImpedance(Controller):
    name = "pure_impedance"
    GAINS = PureImpedanceGains
    PRESETS = {"paper": PureImpedanceGains()}

    def __init__(self, gains: PureImpedanceGains, num_envs: int = 1):
        super().__init__(gains, num_envs)
        self.filter = ImpedanceFilter(self.num_envs)

    def _reset_rows(self, ids: np.ndarray) -> None:
        g = self.gains
        self.filter.reset(ids, 0.0, 0.0)
        self.filter.set_params(ids, g.m_kg, g.b_n_s_per_m, g.k_n_per_m, self.dt_s)

    def compute_x_dc(self, ids: np.ndarray, obs: np.ndarray, first: np.ndarray | None) -> np.ndarray:
        self._start_filter_at_tool(ids, obs, first)
        return self.filter.step(ids, column(obs, "f_n"))
