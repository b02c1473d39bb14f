"""Layout of the ``FTI/ForceTracking-v0`` observation vector (float32).

Controllers index it by name through :data:`IDX` so the layout lives in one place.

| idx | name            | meaning                                                        | unit | bounds          |
|-----|-----------------|----------------------------------------------------------------|------|-----------------|
| 0   | f_n             | measured normal contact force f (after the sensor model)       | N    | +-1e4, clipped  |
| 1   | f_d_n           | desired force f_d(t)                                           | N    | [0, 1e4]        |
| 2   | e_f_n           | force error e_f = f_d - f                                      | N    | [-1e4, 2e4], clipped |
| 3   | de_f_dt_n_per_s | de_f/dt, finite difference low-passed at ``de_f_cutoff_hz``    | N/s  | +-3e9, clipped  |
| 4   | x_m             | tool-tip position along the wall normal (world x)              | m    | [-1.01, 0.71]   |
| 5   | xdot_m_per_s    | tool-tip velocity along the wall normal                        | m/s  | +-80            |
| 6   | s_m             | tool-tip distance along the wall from the motion's start       | m    | +-1.11          |
| 7   | sdot_m_per_s    | tool-tip velocity along the wall                               | m/s  | +-80            |
| 8   | x_d_m           | desired trajectory along the normal, x_d                       | m    | [0.3, 0.6]      |
| 9   | x_dc_m          | compliant offset x_dc = x_d - x_c applied in the last step     | m    | +-``x_dc_scale_m`` |
| 10  | phase           | t / duration, in [0, 1]                                        | -    | [0, 1]          |

What bounds each field (:data:`BOUNDS`; the Box is :func:`bounds`, the same for every scenario, since
``reset(options=...)`` and scenario families change the scenario under a fixed space):

- forces: f_d is positive and at most what the arm's motors can press at rest, about 277 N
  (:mod:`fti_env.feasibility` refuses more). The true force is at most ``safety_force_n`` (300 N by
  default) on every sample but the one that ends the episode (``safety_limit``), which an impact can push
  higher, and sensor noise is unbounded: f and e_f are clipped to 1e4 N, 30 times the default safety limit
  (a scenario whose ``safety_force_n`` exceeds it sees f clipped before the episode ends);
- de_f/dt is a low-pass (a convex combination) of finite differences ``(e_k - e_{k-1}) / T``: with e_f in
  its bounds (a span of 3e4 N) and T at least 1e-5 s (``physics_hz`` at most 1e5 and a multiple of
  ``control_hz``), at most 3e4 N / 1e-5 s = 3e9 N/s; the envs filter the unclipped e_f (the clip is the
  observation's only), so de_f/dt is clipped at that bound too;
- positions: the tool tip is at most the arm's reach, 0.86 m, from the shoulder at (x, z) = (-0.15, 0.5) m
  (``assets/arm7.xml``), so x is in [-1.01, 0.71] m, and s = z - z_start with ``motion.z_start_m`` in
  [0.25, 0.75] m is within +-1.11 m;
- velocities: a sample with a joint speed |qdot| of 50 rad/s or more ends the episode as ``diverged``
  (and the last finite observation is repeated); the tip speed is at most ``sum_i |qdot_i| r_i <= |qdot|
  sqrt(sum_i r_i^2)``, r_i the tip's distance from joint i (0.86 m for joints 1-3, then 0.46, 0.26, 0.07,
  0.07 m), so below 50 x 1.584 = 79.2 m/s: +-80 m/s;
- x_d is validated to [0.3, 0.6] m (:mod:`fti_env.scenario`); x_dc is the action, clipped to [-1, 1],
  times ``x_dc_scale_m``; the phase is ``min(1, t / duration)``.

The envs clip f, e_f and de_f/dt (:data:`CLIPPED`), which the physics does not bound, to their bounds:
only values beyond what any scenario of the shipped suites produces. The other fields lie inside their
bounds by what bounds them, to rounding (the float32 rounding of a value at a bound is the bound).
``tests/test_gym_conventions.py`` checks the geometry against the model and runs every env id on
passing and failing scenarios inside its Box.

The wall's location x_e and stiffness k_e are never observed; ``info`` has them.
"""

from __future__ import annotations

import numpy as np

FIELDS = ("f_n", "f_d_n", "e_f_n", "de_f_dt_n_per_s", "x_m", "xdot_m_per_s", "s_m", "sdot_m_per_s",
          "x_d_m", "x_dc_m", "phase")
IDX = {name: i for i, name in enumerate(FIELDS)}
SIZE = len(FIELDS)

FORCE_BOUND_N = 1.0e4  # |f|, f_d and |e_f| bounds (f and e_f clipped), see the module docstring
# the arm (assets/arm7.xml): the shoulder, where joints 1-3 meet, and the tool tip's largest distance from it
SHOULDER_X_M, SHOULDER_Z_M, REACH_M = -0.15, 0.5, 0.86
Z_START_RANGE_M = (0.25, 0.75)  # motion.z_start_m's validated range
SPEED_BOUND_M_PER_S = 80.0  # above 50 rad/s x 1.584 m, the joint speed limit times the levers' 2-norm
MIN_CONTROL_PERIOD_S = 1.0e-5  # 1 / the largest physics_hz, which control_hz divides
# (low, high) of each field; x_dc's is +-x_dc_scale_m (None here)
BOUNDS = {
    "f_n": (-FORCE_BOUND_N, FORCE_BOUND_N),
    "f_d_n": (0.0, FORCE_BOUND_N),
    "e_f_n": (-FORCE_BOUND_N, 2.0 * FORCE_BOUND_N),
    "de_f_dt_n_per_s": (-3.0 * FORCE_BOUND_N / MIN_CONTROL_PERIOD_S, 3.0 * FORCE_BOUND_N / MIN_CONTROL_PERIOD_S),
    "x_m": (SHOULDER_X_M - REACH_M, SHOULDER_X_M + REACH_M),
    "xdot_m_per_s": (-SPEED_BOUND_M_PER_S, SPEED_BOUND_M_PER_S),
    "s_m": (SHOULDER_Z_M - REACH_M - Z_START_RANGE_M[1], SHOULDER_Z_M + REACH_M - Z_START_RANGE_M[0]),
    "sdot_m_per_s": (-SPEED_BOUND_M_PER_S, SPEED_BOUND_M_PER_S),
    "x_d_m": (0.3, 0.6),
    "x_dc_m": None,
    "phase": (0.0, 1.0),
}


CLIPPED = ("f_n", "e_f_n", "de_f_dt_n_per_s")  # the fields the physics does not bound: the envs clip them


def clipped_bounds() -> tuple[float, ...]:
    """(low, high) of each :data:`CLIPPED` field, flat, as floats that float32 represents exactly (so clipping
    before or after the rounding to float32 gives the same observation)."""
    return tuple(float(np.float32(v)) for f in CLIPPED for v in BOUNDS[f])


def bounds(x_dc_scale_m: float = 0.2) -> tuple[np.ndarray, np.ndarray]:
    """(low, high) of the observation Box, float32, field by field (:data:`BOUNDS`)."""
    pairs = [BOUNDS[f] or (-x_dc_scale_m, x_dc_scale_m) for f in FIELDS]
    return np.array([lo for lo, _ in pairs], np.float32), np.array([hi for _, hi in pairs], np.float32)


# (offset, scale) of each field for the normalised observation of FTI/ForceTracking-v1: the magnitudes the
# suites produce (forces up to about 100 N, de_f/dt with a std near 200 N/s, positions within a centimetre
# or two of the nominal wall at 0.4 m, the 0.4 m motion at up to about 0.2 m/s). x_dc's scale is the
# env's x_dc_scale_m (so the normalised x_dc is the last action).
NORMALIZATION = {
    "f_n": (0.0, 100.0), "f_d_n": (0.0, 100.0), "e_f_n": (0.0, 100.0), "de_f_dt_n_per_s": (0.0, 1000.0),
    "x_m": (0.4, 0.01), "xdot_m_per_s": (0.0, 0.1), "s_m": (0.0, 0.4), "sdot_m_per_s": (0.0, 0.2),
    "x_d_m": (0.4, 0.01), "x_dc_m": (0.0, None), "phase": (0.0, 1.0),
}


def normalize(obs: np.ndarray, x_dc_scale_m: float = 0.2) -> np.ndarray:
    """``(obs - offset) / scale`` field by field (:data:`NORMALIZATION`), float32; works on a v0
    observation or a batch of them (last axis the fields)."""
    offset = np.array([NORMALIZATION[f][0] for f in FIELDS])
    scale = np.array([NORMALIZATION[f][1] or x_dc_scale_m for f in FIELDS])
    return ((np.asarray(obs, dtype=np.float64) - offset) / scale).astype(np.float32)


def write(out: np.ndarray, values: dict[str, float]) -> np.ndarray:
    """Write every field of the layout into ``out`` by name; a missing or unknown name is a KeyError."""
    if values.keys() != IDX.keys():
        raise KeyError(f"observation fields: expected {list(FIELDS)}, got {list(values)}")
    for name, value in values.items():
        out[IDX[name]] = value
    return out


def as_dict(obs: np.ndarray) -> dict[str, float]:
    """The observation as ``{name: value}`` (for logging and tests)."""
    return {name: float(obs[i]) for i, name in enumerate(FIELDS)}
