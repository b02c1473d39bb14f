"""The gain schedule of the Lee & Buss law: what a gain-scheduling agent sees, what its action
means, and the one loop that applies it (:class:`GainScheduler`), shared by the
``FTI/GainTuning-v0`` env (training) and :mod:`agents.policy_controller`
(evaluation), so a policy acts on exactly what it was trained on by construction.

Action: ``Box(-1, 1, (3,))``, each gain on a log scale with the centre at a = 0
(the ``tuned`` preset as frozen for v0) and the ends at a = -1 and a = +1:
``g = g_centre * (g_end / g_centre) ** |a|`` (linear in log10). k0 = 1e3 N/m and
m = 1 kg are fixed. The ``paper`` preset lies at the corner (+1, +1, -1).

| idx | gain | a = -1 | a = 0 | a = +1 |
|-----|------|--------|-------|--------|
| 0 | k_f (-) | 1e-2 | 5.07 | 1e3 (paper) |
| 1 | k_v (s) | 1e-8 | 1.16e-3 | 26 (paper) |
| 2 | b (N s/m) | 1e2 (paper) | 9.42e5 | 1e9 |

Features (``Box(low, high, (17,))``), from the measured observations only,
scaled to order one:

| idx | feature | unit | bounds |
|-----|---------|------|--------|
| 0 | f / f_d | - | +-1e6 |
| 1 | e_f / f_d | - | +-1e6 |
| 2 | (de_f/dt) / (100 f_d) | 1/(100 s) | +-1e6 |
| 3 | (x - x_d) * 100 | cm | +-1e6 |
| 4 | xdot * 10 | dm/s | +-1e6 |
| 5 | x_dc * 100 | cm | +-1e6 |
| 6 | phase t / duration | - | [0, 1] |
| 7 | mean of e_f / f_d over the last decision window | - | +-1e6 |
| 8 | std of f / f_d over the last window (oscillation) | - | [0, 1e6] |
| 9 | max abs(f_k - f_{k-1}) / f_d over the last window | - | [0, 1e6] |
| 10-13 | window means of e_f / f_d of the 4 windows before | - | +-1e6 |
| 14-16 | the previous action | - | [-1, 1] |

Bounds (:func:`window_feature_bounds`): f_d has no positive lower bound, so the ratios to it have no
bound from the physics; every feature is clipped to +-:data:`FEATURE_BOUND` (a non-finite one set to
0 or the bound). The phase is the env's, in [0, 1]; the previous action is clipped to [-1, 1]; a
standard deviation and a largest absolute step are not negative.
"""

from __future__ import annotations

import math
from collections import deque

import numpy as np

from baselines.lee_buss import PAPER_GAINS, LeeBuss, LeeBussGains
from fti_env.observation import IDX
from fti_env.validation import as_int

CENTRE = {"k_f": 5.07, "k_v_s": 1.16e-3, "b_n_s_per_m": 9.42e5}  # the tuned preset as frozen for v0
LOW = {"k_f": 1.0e-2, "k_v_s": 1.0e-8, "b_n_s_per_m": PAPER_GAINS.b_n_s_per_m}
HIGH = {"k_f": PAPER_GAINS.k_f, "k_v_s": PAPER_GAINS.k_v_s, "b_n_s_per_m": 1.0e9}
GAIN_ORDER = ("k_f", "k_v_s", "b_n_s_per_m")
N_ACTIONS = len(GAIN_ORDER)
HISTORY = 4
N_FEATURES = 14 + N_ACTIONS
FEATURE_BOUND = 1.0e6  # GainScheduleFeatures.features clips every feature to +-FEATURE_BOUND


def window_feature_bounds(n_actions: int) -> tuple[np.ndarray, np.ndarray]:
    """(low, high) of the 14 window features and the previous action (the table in the module docstring)."""
    high = np.full(14 + n_actions, FEATURE_BOUND, np.float32)
    low = -high
    low[6], high[6] = 0.0, 1.0  # the phase
    low[8] = low[9] = 0.0  # a standard deviation, a largest absolute step
    low[14:], high[14:] = -1.0, 1.0  # the previous action
    return low, high


def action_to_gains(action) -> LeeBussGains:
    """The documented log-scale map from an action in [-1, 1]^3 to Lee & Buss gains."""
    a = np.clip(np.asarray(action, dtype=np.float64).reshape(-1), -1.0, 1.0)
    values = {}
    for name, u in zip(GAIN_ORDER, a):
        end = HIGH[name] if u >= 0 else LOW[name]
        values[name] = CENTRE[name] * (end / CENTRE[name]) ** abs(u)
    return LeeBussGains(m_kg=PAPER_GAINS.m_kg, k0_n_per_m=PAPER_GAINS.k0_n_per_m, **values)


def gains_to_action(gains: LeeBussGains) -> np.ndarray:
    """Inverse of :func:`action_to_gains`, clipped to [-1, 1]."""
    out = []
    for name in GAIN_ORDER:
        g = getattr(gains, name)
        if g >= CENTRE[name]:
            out.append(math.log(g / CENTRE[name]) / math.log(HIGH[name] / CENTRE[name]))
        else:
            out.append(-math.log(g / CENTRE[name]) / math.log(LOW[name] / CENTRE[name]))
    return np.clip(np.array(out, dtype=np.float32), -1.0, 1.0)


class GainScheduleFeatures:
    """Accumulates one decision window of env observations and builds the feature vector."""

    def __init__(self, n_actions: int = N_ACTIONS):
        self.n_actions = int(n_actions)
        self.size = 14 + self.n_actions
        self.reset(None)

    def reset(self, obs) -> None:
        self._history: deque[float] = deque([0.0] * HISTORY, maxlen=HISTORY)
        self._prev_action = np.zeros(self.n_actions, dtype=np.float32)
        self._f: list[float] = []
        self._e: list[float] = []
        self._last = obs

    def add(self, obs) -> None:
        """Record one control step's observation."""
        f_d = max(float(obs[IDX["f_d_n"]]), 1e-6)
        self._f.append(float(obs[IDX["f_n"]]) / f_d)
        self._e.append(float(obs[IDX["e_f_n"]]) / f_d)
        self._last = obs

    def features(self, action=None) -> np.ndarray:
        """Close the window (after ``action`` was applied during it) and return the features."""
        obs = self._last
        f_d = max(float(obs[IDX["f_d_n"]]), 1e-6)
        f, e = np.asarray(self._f), np.asarray(self._e)
        o = np.empty(self.size, dtype=np.float32)
        o[0] = obs[IDX["f_n"]] / f_d
        o[1] = obs[IDX["e_f_n"]] / f_d
        o[2] = obs[IDX["de_f_dt_n_per_s"]] / (100.0 * f_d)
        o[3] = (obs[IDX["x_m"]] - obs[IDX["x_d_m"]]) * 100.0
        o[4] = obs[IDX["xdot_m_per_s"]] * 10.0
        o[5] = obs[IDX["x_dc_m"]] * 100.0
        o[6] = obs[IDX["phase"]]
        o[7] = e.mean() if e.size else o[1]
        o[8] = f.std() if f.size else 0.0
        o[9] = np.abs(np.diff(f)).max() if f.size > 1 else 0.0
        o[10:14] = np.asarray(self._history, dtype=np.float32)
        if action is not None:
            self._prev_action = np.clip(np.asarray(action, dtype=np.float32).reshape(-1), -1.0, 1.0)
        o[14:] = self._prev_action
        if e.size:
            self._history.append(float(e.mean()))
        self._f, self._e = [], []
        np.nan_to_num(o, copy=False, nan=0.0, posinf=FEATURE_BOUND, neginf=-FEATURE_BOUND)
        return np.clip(o, -FEATURE_BOUND, FEATURE_BOUND)


class GainScheduler:
    """The Lee & Buss law at the control rate with its gains set once per decision.

    One decision covers ``control_steps_per_decision`` control steps. Driven the same way
    by the env (training) and by the policy controller (evaluation):

    1. :meth:`reset` with the episode's first observation returns the first features;
    2. per decision, :meth:`decide` applies an action (gains via :meth:`gains_for`, here
       :func:`action_to_gains`; a subclass such as ``agents.gain_tuning_v1.GainSchedulerV1``
       overrides the map, the features and what it observes, and keeps this loop);
    3. per control step, :meth:`act` maps the current observation to the env's action and
       :meth:`observe` records the observation that step produced;
    4. :meth:`features` closes the decision window and returns the next features.
    """

    observation_shape = (N_FEATURES,)
    action_shape = (N_ACTIONS,)

    def __init__(self, control_steps_per_decision: int):
        self.n = as_int("control_steps_per_decision", control_steps_per_decision, low=1)
        self.window = GainScheduleFeatures(self.action_shape[0])
        self.dt_s = math.nan  # the control period, set by reset
        self._action = None

    def observation_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """(low, high) of the features (:func:`window_feature_bounds`)."""
        return window_feature_bounds(self.action_shape[0])

    def gains_for(self, action) -> LeeBussGains:
        """The gains an action means (v0: :func:`action_to_gains`)."""
        return action_to_gains(action)

    def reset(self, obs: np.ndarray, dt_s: float, x_dc_scale_m: float) -> np.ndarray:
        """Start an episode at the centre gains; the features of the first observation."""
        self.dt_s = float(dt_s)
        self.law = LeeBuss(self.gains_for(np.zeros(self.action_shape)))
        self.law.reset(dt_s, x_dc_scale_m)
        self._action = None
        self.window.reset(obs)
        self.observe(obs)
        return self.features()

    def decide(self, action) -> None:
        """Apply one decision: the action's gains hold until the next one."""
        self._action = action
        self.law.set_gains(self.gains_for(action))

    def act(self, obs: np.ndarray) -> np.ndarray:
        """The env's action (x_dc / x_dc_scale_m) for one control step."""
        return self.law.act(obs)

    def observe(self, obs: np.ndarray) -> None:
        """Record the observation a control step produced."""
        self.window.add(obs)

    def features(self) -> np.ndarray:
        """Close the decision window (with the action applied during it) and return the features."""
        return self.window.features(self._action)

    @property
    def gains(self) -> LeeBussGains:
        return self.law.gains

    def trace(self) -> dict[str, float]:
        """The law's internal signals and the gains it runs with (for plots)."""
        g = self.law.gains
        return {**self.law.trace(), "k_f": g.k_f, "k_v_s": g.k_v_s, "b_n_s_per_m": g.b_n_s_per_m}
