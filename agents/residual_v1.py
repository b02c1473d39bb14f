"""``FTI/Residual-v1``: the best classical law (Seraji & Colbaugh, ``seraji_colbaugh:tuned``) with a
policy-set *approach boost* during the first contact; the rest of the episode is the law alone.

Why (analysis13, issue 13): on test v2 almost all of the tuned law's avoidable error is the rise after
first contact, where the torque-limited arm must travel f_d / k_e (up to ~8 cm on soft walls) before the
force reaches f_d; the law approaches more slowly than the arm can. The boost pushes harder while the
force is still low:

    while the boost is on:  x_c = x0 + B f_d / k_e_hat          (x_dc = x_d - x_c)
    it ends (for good) at the first control step where  f >= phi f_d,  or when t >= ``max_boost_s``,

with x0 the tool's first position and k_e_hat the law's own on-line (RLS) stiffness estimate; f is the
*measured* force. The stop test runs at the control rate, every control step (on stiff walls the force
rises from 0 to f_d in 2-3 control steps). The law runs underneath at every step, boost or not (its
estimator and impedance filter see every observation; only its output is overridden), so at the
hand-over its state is exactly the state the law would have on that trajectory and from then on the
command is the law's own x_dc: the hand-over to the law is the law continuing, not a restart.

## Action Space

``Box(-1, 1, (2,))``, each axis linear, clipped to [-1, 1]:

| idx | quantity | a = -1 | a = 0 | a = +1 |
|-----|----------|--------|-------|--------|
| 0 | push factor B (x_c = x0 + B f_d / k_e_hat) | 1 | 3 | 5 |
| 1 | stop fraction phi (the boost ends at f >= phi f_d) | 0.3 | 0.6 | 0.9 |

``B = 3 + 2 a0``, ``phi = 0.6 + 0.3 a1``. a = 0 is B = 3, phi = 0.6 (a fixed rule 0.03 points below the
dev-chosen (3, 0.5) on test in analysis13); (B, phi) = (3, 0.5) is a = (0, -1/3).

## Observation Space

``Box(low, high, (9,))``, each O(1) by a fixed, documented scale (no running statistics needed):

| idx | feature | scale | bounds |
|-----|---------|-------|--------|
| 0 | f_d | / 100 N | [0, 100]: f_d's observation bound, 1e4 N |
| 1 | log10(k_e_hat / 1e4 N/m) (the law's estimate; its prior before contact) | - | +-1e6, clipped |
| 2 | f_d / k_e_hat, the estimated travel to f_d | / 0.05 m | [0, 1e6], clipped |
| 3 | f / f_d (measured force) | - | +-1e6, clipped |
| 4 | x - x0, the depth travelled | / 0.05 m | +-34.4: two positions within the arm's 0.86 m reach |
| 5 | xdot, the tool's speed into the wall | / 1 m/s | +-80: the observation's bound |
| 6 | t / ``max_boost_s``, the phase of the boost window | - | [0, 1e6], clipped |
| 7, 8 | the previous action (0 at reset) | - | [-1, 1] |

The estimate has no upper bound, f_d no positive lower bound and ``max_boost_s`` none either, so
features 1, 2, 3 and 6 are clipped to the gain schedule's feature bound, 1e6
(:data:`agents.gain_schedule.FEATURE_BOUND`); the others are bounded by the observation's bounds
(:mod:`fti_env.observation`) and the action's clip.

## Decisions and episode end

One decision per control step while the boost is on (``control_steps_per_decision`` = 1); after the
boost has ended (at most ``max_boost_s`` = 0.1 s, i.e. 50 decisions at 500 Hz; 2-3 on stiff walls), the
env runs the law alone to the end of the episode (or to ``horizon_s``) inside that final ``step`` and
returns the rest's reward with it: an RL episode is a handful of decisions, ``terminated`` = True at its
end (nothing follows it; a ``step`` after it raises ``RuntimeError`` until ``reset``). ``boost=False`` is
the law alone (the first step plays the whole episode). The action and state checks and pickling are
:mod:`agents.decision_env`'s.

## Reward

The score's own error, per control step: ``-(f_d - f_true)^2 / RMS(f_d)^2`` with RMS(f_d) over the
whole episode on the control grid (the score's normaliser, computed here from ``Scenario.force``: agents
may not import ``fti``), the t = 0 sample's term added to the first decision's reward. The return of an
episode played to its end is therefore ``-(N + 1) nRMSE^2`` (N control steps): monotone in the episode's
score ``100 (1 - nRMSE)``. A terminated episode (safety limit, divergence) ends with
``reward_terminal`` that brings the return down to the score floor's equivalent, ``-(N_h + 1) 2^2``
(score -100 is nRMSE = 2; N_h the control steps to the horizon), never above 0. With ``horizon_s`` the
reward stops there (training: the tail after the first contact is the law alone, hardly changed by the
boost, and only adds variance; RMS(f_d) stays the whole episode's). Failure by losing contact for most
of the run (:mod:`fti.metrics`) is not signalled by the env and is not in the reward.

``gymnasium.make("FTI/Residual-v1", scenario="random/train", base="seraji_colbaugh:tuned", boost=True,
max_boost_s=0.1, horizon_s=None, randomize=None)``

## Version History

- v1, metadata and a vector env, not a new version (no number the env produces changed for valid input):
  finite observation bounds (features 1, 2, 3 and 6 clipped at 1e6, beyond any value the suites produce),
  ``render_fps`` the control rate from construction on, ``human`` and ``depth_array`` rendering, and a
  ``vector_entry_point`` (:class:`agents.decision_vector_env.ResidualV1VectorEnv`, each sub-env the single
  env with seed s + i).
- v1: first release (the approach boost; v0 is a bounded per-step correction of x_dc).
"""

from __future__ import annotations

import math

import numpy as np

from agents.decision_env import DecisionEnv
from agents.gain_schedule import FEATURE_BOUND
from fti_env import observation as obs_layout
from fti_env.observation import IDX
from fti_env.validation import ConfigError, positive

N_ACTIONS = 2
N_FEATURES = 7 + N_ACTIONS
DEFAULT_BASE = "seraji_colbaugh:tuned"
B_CENTRE, B_HALF_RANGE = 3.0, 2.0  # B in [1, 5]
PHI_CENTRE, PHI_HALF_RANGE = 0.6, 0.3  # phi in [0.3, 0.9]
F_SCALE_N = 100.0
K_REF_N_PER_M = 1.0e4
DEPTH_SCALE_M = 0.05
SPEED_SCALE_M_PER_S = 1.0
FLOOR_NRMSE = 2.0  # the score's floor, -100 = 100 (1 - 2)
_DEPTH_BOUND = 2.0 * obs_layout.REACH_M / DEPTH_SCALE_M  # x and x0 both within the reach of the shoulder
# (low, high) of each feature (the Observation Space table)
FEATURE_BOUNDS = np.array([
    (0.0, obs_layout.FORCE_BOUND_N / F_SCALE_N), (-FEATURE_BOUND, FEATURE_BOUND), (0.0, FEATURE_BOUND),
    (-FEATURE_BOUND, FEATURE_BOUND), (-_DEPTH_BOUND, _DEPTH_BOUND),
    (-obs_layout.SPEED_BOUND_M_PER_S / SPEED_SCALE_M_PER_S, obs_layout.SPEED_BOUND_M_PER_S / SPEED_SCALE_M_PER_S),
    (0.0, FEATURE_BOUND), (-1.0, 1.0), (-1.0, 1.0)], np.float32)


def boost_parameters(action) -> tuple[float, float]:
    """(B, phi) of an action in [-1, 1]^2 (clipped): B = 3 + 2 a0, phi = 0.6 + 0.3 a1."""
    a = np.clip(np.asarray(action, dtype=np.float64).reshape(-1), -1.0, 1.0)
    if a.shape != (N_ACTIONS,):
        raise ValueError(f"action: expected {N_ACTIONS} numbers, got {action!r}")
    return B_CENTRE + B_HALF_RANGE * float(a[0]), PHI_CENTRE + PHI_HALF_RANGE * float(a[1])


class BoostSchedule:
    """The law with the approach boost; the schedule both the env and the policy controller run."""

    observation_shape = (N_FEATURES,)
    action_shape = (N_ACTIONS,)
    n = 1  # one decision per control step while the boost is on

    def __init__(self, base: str = DEFAULT_BASE, boost: bool = True, max_boost_s: float = 0.1):
        from baselines.registry import make_controller
        from baselines.seraji_colbaugh import SerajiColbaugh

        self.base_spec = str(base)
        law = make_controller(self.base_spec)  # a bad name is a ConfigError here, before any work
        if not isinstance(law, SerajiColbaugh):
            raise ConfigError(f"base: {base!r} is a {type(law).__name__}; the boost needs the Seraji & Colbaugh "
                              "law's stiffness estimate (allowed: seraji_colbaugh[:preset])")
        if not isinstance(boost, bool):
            raise ConfigError(f"boost: expected true or false, got {boost!r}")
        self.boost_enabled = boost
        self.max_boost_s = positive("max_boost_s", max_boost_s)
        self._law = self.base = law

    def reset(self, obs: np.ndarray, dt_s: float, x_dc_scale_m: float) -> np.ndarray:
        self.base = type(self._law)(self._law.gains)  # a fresh law of the same gains (no YAML read per episode)
        self.base.reset(dt_s, x_dc_scale_m)
        self.dt_s, self.x_dc_scale_m = float(dt_s), float(x_dc_scale_m)
        self.k = 0  # control steps acted
        self.boost_on = self.deciding = self.boost_enabled
        self.B, self.phi = boost_parameters(np.zeros(N_ACTIONS))
        self._action = np.zeros(N_ACTIONS)
        self.x_dc = 0.0
        self._obs = obs
        return self.features()

    def observation_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """(low, high) of the features (:data:`FEATURE_BOUNDS`)."""
        return FEATURE_BOUNDS[:, 0].copy(), FEATURE_BOUNDS[:, 1].copy()

    def decide(self, action) -> None:
        if self.deciding:
            self._action = np.clip(np.asarray(action, dtype=np.float64).reshape(-1), -1.0, 1.0)
            self.B, self.phi = boost_parameters(self._action)

    def act(self, obs: np.ndarray) -> np.ndarray:
        out = self.base.act(obs)  # the law's state advances at every step, its output used once the boost ends
        self.x_dc = float(self.base.x_dc[0])
        t_s = self.k * self.dt_s
        self.k += 1
        if self.boost_on:
            f, f_d = float(obs[IDX["f_n"]]), float(obs[IDX["f_d_n"]])
            if f >= self.phi * f_d or t_s >= self.max_boost_s:
                self.boost_on = self.deciding = False
            else:
                x_c = float(self.base.x0[0]) + self.B * f_d / float(self.base.k_e_hat[0])
                self.x_dc = float(obs[IDX["x_d_m"]]) - x_c
                out = np.array([min(1.0, max(-1.0, self.x_dc / self.x_dc_scale_m))], dtype=np.float32)
        return out

    def observe(self, obs: np.ndarray) -> None:
        self._obs = obs

    def features(self) -> np.ndarray:
        obs, law = self._obs, self.base
        f_d = float(obs[IDX["f_d_n"]])
        x0 = float(obs[IDX["x_m"]]) if math.isnan(law.x0[0]) else float(law.x0[0])
        k_e = float(law.k_e_hat[0])
        out = np.array([f_d / F_SCALE_N, math.log10(k_e / K_REF_N_PER_M), f_d / k_e / DEPTH_SCALE_M,
                        float(obs[IDX["f_n"]]) / f_d if f_d > 0 else 0.0,
                        (float(obs[IDX["x_m"]]) - x0) / DEPTH_SCALE_M,
                        float(obs[IDX["xdot_m_per_s"]]) / SPEED_SCALE_M_PER_S,
                        self.k * self.dt_s / self.max_boost_s, *self._action], dtype=np.float32)
        return np.clip(out, FEATURE_BOUNDS[:, 0], FEATURE_BOUNDS[:, 1], out=out)

    def trace(self) -> dict[str, float]:
        return {**self.base.trace(), "x_dc_m": self.x_dc, "x_dc_base_m": float(self.base.x_dc[0]),
                "boost_on": float(self.boost_on), "push_factor": self.B, "stop_fraction": self.phi}


def schedule_from_kwargs(env_kwargs: dict) -> BoostSchedule:
    return BoostSchedule(env_kwargs.get("base", DEFAULT_BASE), env_kwargs.get("boost", True),
                         env_kwargs.get("max_boost_s", 0.1))


class ResidualV1Env(DecisionEnv):
    def __init__(self, scenario="random/train", base: str = DEFAULT_BASE, boost: bool = True,
                 max_boost_s: float = 0.1, horizon_s: float | None = None, randomize: dict | None = None,
                 render_mode: str | None = None):
        self.horizon_s = None if horizon_s is None else positive("horizon_s", horizon_s)
        super().__init__(BoostSchedule(base, boost, max_boost_s), scenario, randomize, render_mode,
                         ezpickle_args=(scenario, base, boost, max_boost_s, horizon_s, randomize, render_mode))

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        feats, info = super().reset(seed=seed, options=options)
        sc = self.scenario
        self._inv_ms = 1.0 / sc.f_d_rms_n() ** 2
        n = sc.n_control_steps
        self._n_h = n if self.horizon_s is None else min(n, math.ceil(self.horizon_s * sc.control_hz - 1e-9))
        self._k = 0
        self._return = 0.0
        self._first = -(info["f_d_n"] - info["f_true_n"]) ** 2 * self._inv_ms  # the t = 0 sample
        return feats, info

    def step(self, action):
        a = self._check_action(action)
        self.schedule.decide(a)
        track, self._first = self._first, 0.0
        obs, info = self._obs, {}
        terminated = truncated = False
        while True:
            obs, _, terminated, truncated, info = self.inner.step(self.schedule.act(obs))
            self.schedule.observe(obs)
            self._k += 1
            track -= (info["f_d_n"] - info["f_true_n"]) ** 2 * self._inv_ms
            if terminated or truncated or self._k >= self._n_h or self.schedule.deciding:
                break
        self._obs = obs
        self._return += track
        failed = terminated
        terminal = min(0.0, -(self._n_h + 1) * FLOOR_NRMSE**2 - self._return) if failed else 0.0
        self._return += terminal
        end = terminated or truncated or self._k >= self._n_h
        if end:
            self._end_episode(terminated, truncated, info)
            if self._episode_end is None:  # the reward's horizon reached before the plant's end
                self._episode_end = f"reached horizon_s = {self.horizon_s!r} s"
        info = {**info, "reward_tracking": track, "reward_terminal": terminal, **self._step_info()}
        return self.schedule.features(), track + terminal, end, False, info
