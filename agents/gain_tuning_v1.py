"""``FTI/GainTuning-v1``: gain scheduling of the Lee & Buss law with what v0 lacks.

The sampled-loop analysis (``docs/sampled_stability.md``) says the loop's speed is set by
(1 + k0 k_f) k_e / b alone, and the rule ``rho = (1 + k0 k_f) k_e T / (2 b) < 1`` (T: control
period) keeps the ideal sampled loop stable: a safe bound, since the exact ZOH limit on rho is
R(bT/m) = 1 .. 2.05 (``docs/sampled_stability.md``); on the arm the inner loop can set a lower one. The tuned preset runs
at rho = 0.054 on a 1e4 N/m wall and 0.0054 on a 1e3 N/m one: there is 20-200x of speed
left, which v0's per-gain log axes reach only by a coordinated move of k_f and b.
v1 therefore (a) estimates k_e online, (b) shows the policy the loop speed against its
limit on the estimated wall, and (c) lets the action set that speed directly (as rho at
the prior stiffness, rho_0; the loop's actual rho is rho_0 k_e / 1e4, which the policy
infers from the estimate). A first version computed b from the estimate itself; its
centre then scored 80 against the tuned law's 89 on 4 dev walls (the estimate's noise
entered b), so the estimate is an observation, not a multiplier.

## Action Space

``Box(-1, 1, (3,))``, each axis piecewise linear in log10 with the centre at a = 0:

| idx | quantity | a = -1 | a = 0 | a = +1 |
|-----|----------|--------|-------|--------|
| 0 | 1 + k0 k_f (steady error f_d / (1 + k0 k_f)) | 1e1 | 5069 (tuned) | 1e6 |
| 1 | rho_0, the loop speed over its sampled limit on a 1e4 N/m wall | 1e-3 | 0.054 (tuned) | 1 |
| 2 | k_v (s) | 1e-8 | 1.16e-3 (tuned) | 1e-2 |

then k_f = ((1 + k0 k_f) - 1) / k0 and ``b = (1 + k0 k_f) 1e4 T / (2 rho_0)``. With k0 =
1e3 N/m the centre is the tuned preset (to the 4 digits the table gives).

## Observation Space

``Box(low, high, (20,))``: v0's 14 window features (:mod:`agents.gain_schedule`, with their bounds), the
previous action (3, in [-1, 1]), then

| idx | feature | bounds |
|-----|---------|--------|
| 17 | log10(k_e_hat / 1e4) | [-2, 2]: the estimate is clipped to [1e2, 1e6] N/m |
| 18 | the estimate's confidence log10(1 + var(x) / VAR_PRIOR_M2) | [0, 7.87]: var(x) <= 0.86^2 m^2, x within the arm's reach of the shoulder |
| 19 | log10 rho of the gains in force on the estimated wall | [-5, 2]: rho = rho_0 k_e_hat / 1e4, rho_0 in [1e-3, 1] |

(rho is rho_0 k_e_hat / 1e4 for every gain set the action map makes, the first one included, to
rounding; the env clips to the bounds as a guard.)

## Online k_e estimate

:class:`StiffnessEstimate`: exponentially forgotten least squares of f on x over the
control steps in contact (f > 0), pulled towards the prior 1e4 N/m by VAR_PRIOR_M2 of
pseudo-variance, clipped to [1e2, 1e6] N/m.

Rewards, episode end, ``randomize``, the action and state checks and pickling: :mod:`agents.decision_env`.
``gymnasium.make("FTI/GainTuning-v1", scenario="random/train", control_steps_per_decision=10, randomize=None)``

## Version History

- v1, metadata, not a new version (no number the env produces changed): finite observation bounds,
  ``render_fps`` the decision rate from construction on, ``human`` and ``depth_array`` rendering.
- v1: k_e estimate and loop-speed features; the action sets the loop speed against its limit.
"""

from __future__ import annotations

import math

import numpy as np

from agents.decision_env import DecisionEnv
from agents.gain_schedule import GainScheduler
from baselines.lee_buss import PAPER_GAINS, LeeBussGains
from fti_env.observation import IDX, REACH_M

K0_N_PER_M = PAPER_GAINS.k0_n_per_m  # 1e3 N/m, as v0
K_E_PRIOR_N_PER_M = 1.0e4
K_E_RANGE_N_PER_M = (1.0e2, 1.0e6)
VAR_PRIOR_M2 = 1.0e-8  # (0.1 mm)^2 of pseudo-variance at the prior
FORGETTING = 0.995  # per control step: a memory of about 200 steps
# (a = -1, a = 0, a = +1) in log10, frozen with v1 (the centres rounded from v0's frozen centre)
AXES = {"loop_gain": (1.0, math.log10(5069.0), 6.0), "rho": (-3.0, math.log10(0.054), 0.0),
        "k_v_s": (-8.0, math.log10(1.16e-3), -2.0)}
N_ACTIONS = len(AXES)
N_FEATURES = 14 + N_ACTIONS + 3
# the bounds of the last three features (the Observation Space table): a weighted variance of positions
# within REACH_M of the shoulder's x is at most REACH_M^2; rho = rho_0 k_e / 1e4 with both clipped
ESTIMATE_FEATURE_BOUNDS = (
    (math.log10(K_E_RANGE_N_PER_M[0] / K_E_PRIOR_N_PER_M), math.log10(K_E_RANGE_N_PER_M[1] / K_E_PRIOR_N_PER_M)),
    (0.0, math.log10(1.0 + REACH_M**2 / VAR_PRIOR_M2)),
    (AXES["rho"][0] + math.log10(K_E_RANGE_N_PER_M[0] / K_E_PRIOR_N_PER_M),
     AXES["rho"][2] + math.log10(K_E_RANGE_N_PER_M[1] / K_E_PRIOR_N_PER_M)),
)


def _axis(u: float, ends: tuple[float, float, float]) -> float:
    low, centre, high = ends
    return 10.0 ** (centre + u * ((high - centre) if u >= 0 else (centre - low)))


def gain_values(actions: np.ndarray, dt_s: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """v1's action map, row by row: (k_f, k_v_s, b_n_s_per_m) of each action (rows of 3, clipped to [-1, 1]) at
    control period ``dt_s``; k0 and m are :data:`K0_N_PER_M` and the paper's."""
    a = np.clip(actions, -1.0, 1.0)
    loop = np.array([_axis(u, AXES["loop_gain"]) for u in a[:, 0]])
    rho = np.array([_axis(u, AXES["rho"]) for u in a[:, 1]])
    k_v_s = np.array([_axis(u, AXES["k_v_s"]) for u in a[:, 2]])
    b = loop * K_E_PRIOR_N_PER_M * dt_s / (2.0 * rho)
    return (loop - 1.0) / K0_N_PER_M, k_v_s, b


class StiffnessEstimate:
    """Online k_e (N/m): forgotten least squares of f on x in contact, regularised to the prior."""

    def __init__(self):
        self.reset()

    def reset(self) -> None:
        self.w = self.sx = self.sf = self.sxx = self.sxf = 0.0

    def add(self, x_m: float, f_n: float) -> None:
        lam = FORGETTING
        self.w, self.sx, self.sf = lam * self.w, lam * self.sx, lam * self.sf
        self.sxx, self.sxf = lam * self.sxx, lam * self.sxf
        if f_n > 0:
            self.w += 1.0
            self.sx += x_m
            self.sf += f_n
            self.sxx += x_m * x_m
            self.sxf += x_m * f_n

    @property
    def var_x_m2(self) -> float:
        if self.w < 2:
            return 0.0
        mx = self.sx / self.w
        return max(self.sxx / self.w - mx * mx, 0.0)

    @property
    def k_e_n_per_m(self) -> float:
        if self.w < 2:
            return K_E_PRIOR_N_PER_M
        mx, mf = self.sx / self.w, self.sf / self.w
        cov = self.sxf / self.w - mx * mf
        k = (cov + VAR_PRIOR_M2 * K_E_PRIOR_N_PER_M) / (self.var_x_m2 + VAR_PRIOR_M2)
        return float(min(max(k, K_E_RANGE_N_PER_M[0]), K_E_RANGE_N_PER_M[1]))


class GainSchedulerV1(GainScheduler):
    """The v0 loop (:class:`agents.gain_schedule.GainScheduler`) with v1's action map, k_e estimate and features."""

    observation_shape = (N_FEATURES,)
    action_shape = (N_ACTIONS,)

    def __init__(self, control_steps_per_decision: int):
        super().__init__(control_steps_per_decision)
        self.k_e = StiffnessEstimate()

    def gains_for(self, action) -> LeeBussGains:
        k_f, k_v_s, b = gain_values(np.asarray(action, dtype=np.float64).reshape(1, -1), self.dt_s)
        return LeeBussGains(m_kg=PAPER_GAINS.m_kg, k0_n_per_m=K0_N_PER_M, k_f=k_f[0], k_v_s=k_v_s[0],
                            b_n_s_per_m=b[0])

    def observation_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """(low, high) of the features: v0's window features, the previous action, the estimate's three."""
        low, high = super().observation_bounds()
        extra = np.array(ESTIMATE_FEATURE_BOUNDS, np.float32)
        return np.concatenate([low, extra[:, 0]]), np.concatenate([high, extra[:, 1]])

    def rho(self) -> float:
        """The loop speed of the gains in force over the rule's limit, on the estimated wall."""
        g = self.law.gains
        return (1.0 + g.k0_n_per_m * g.k_f) * self.k_e.k_e_n_per_m * self.dt_s / (2.0 * g.b_n_s_per_m)

    def reset(self, obs: np.ndarray, dt_s: float, x_dc_scale_m: float) -> np.ndarray:
        self.k_e.reset()
        return super().reset(obs, dt_s, x_dc_scale_m)

    def observe(self, obs: np.ndarray) -> None:
        super().observe(obs)
        self.k_e.add(float(obs[IDX["x_m"]]), float(obs[IDX["f_n"]]))

    def features(self) -> np.ndarray:
        o = np.empty(N_FEATURES, dtype=np.float32)
        o[:14 + N_ACTIONS] = super().features()
        o[-3] = math.log10(self.k_e.k_e_n_per_m / K_E_PRIOR_N_PER_M)
        o[-2] = math.log10(1.0 + self.k_e.var_x_m2 / VAR_PRIOR_M2)
        o[-1] = math.log10(max(self.rho(), 1e-12))
        return o

    def trace(self) -> dict[str, float]:
        return {**super().trace(), "k_e_hat_n_per_m": self.k_e.k_e_n_per_m, "rho": self.rho()}


def schedule_from_kwargs(env_kwargs: dict) -> GainSchedulerV1:
    return GainSchedulerV1(env_kwargs.get("control_steps_per_decision", 10))


class GainTuningV1Env(DecisionEnv):
    def __init__(self, scenario="random/train", control_steps_per_decision: int = 10, randomize: dict | None = None,
                 render_mode: str | None = None):
        super().__init__(GainSchedulerV1(control_steps_per_decision), scenario, randomize, render_mode,
                         ezpickle_args=(scenario, control_steps_per_decision, randomize, render_mode))
