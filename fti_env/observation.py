"""Layout of the ``FTI/ForceTracking-v0`` observation vector (float32).

Controllers index it by name through :data:`IDX` so the layout lives in one place.

| idx | name            | meaning                                                        | unit |
|-----|-----------------|----------------------------------------------------------------|------|
| 0   | f_n             | measured normal contact force f (after the sensor model)       | N    |
| 1   | f_d_n           | desired force f_d(t)                                           | N    |
| 2   | e_f_n           | force error e_f = f_d - f                                      | N    |
| 3   | de_f_dt_n_per_s | de_f/dt, finite difference low-passed at ``de_f_cutoff_hz``    | N/s  |
| 4   | x_m             | tool-tip position along the wall normal (world x)              | m    |
| 5   | xdot_m_per_s    | tool-tip velocity along the wall normal                        | m/s  |
| 6   | s_m             | tool-tip distance along the wall from the motion's start       | m    |
| 7   | sdot_m_per_s    | tool-tip velocity along the wall                               | m/s  |
| 8   | x_d_m           | desired trajectory along the normal, x_d                       | m    |
| 9   | x_dc_m          | compliant offset x_dc = x_d - x_c applied in the last step     | m    |
| 10  | phase           | t / duration, in [0, 1]                                        | -    |

The wall's location x_e and stiffness k_e are never observed; ``info`` has them.
"""

from __future__ import annotations

import numpy as np

FIELDS = ("f_n", "f_d_n", "e_f_n", "de_f_dt_n_per_s", "x_m", "xdot_m_per_s", "s_m", "sdot_m_per_s",
          "x_d_m", "x_dc_m", "phase")
IDX = {name: i for i, name in enumerate(FIELDS)}
SIZE = len(FIELDS)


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
