"""MuJoCo's ``mj_objectVelocity`` batched over a leading axis in numpy, bit for bit.

The vector env (:mod:`fti_env.vector_env`) reads the tool's velocity of N arms at once with
:func:`object_velocity`, the same arithmetic in the same order as MuJoCo's C function (MuJoCo 4's
``engine_support.c``), so a sub-env observes the same bits as the single env;
``tests/test_mj_batched.py`` checks it against the C function on random states. (The inner loop's
helpers are compiled instead: :mod:`fti_env.inner_loop_kernel`.)

All arrays are float64; ``n`` is the batch axis.
"""

from __future__ import annotations

import numpy as np


def object_velocity(cvel: np.ndarray, point: np.ndarray, com: np.ndarray) -> np.ndarray:
    """``mj_objectVelocity(..., flg_local=0)`` of a point on a body: (n, 6) [rot, lin] in the world frame,
    from the body's com-based velocity ``cvel`` (n, 6) and its tree's ``subtree_com`` (n, 3)."""
    dif = point - com
    w = cvel[:, :3]
    cros = np.stack([dif[:, 1] * w[:, 2] - dif[:, 2] * w[:, 1], dif[:, 2] * w[:, 0] - dif[:, 0] * w[:, 2],
                     dif[:, 0] * w[:, 1] - dif[:, 1] * w[:, 0]], axis=1)
    return np.concatenate([w, cvel[:, 3:] - cros], axis=1)
