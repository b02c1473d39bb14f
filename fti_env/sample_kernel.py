"""What the single env reads from MuJoCo at each sample, as one compiled call.

After the physics of a control step, :class:`fti_env.force_tracking_v0.ForceTrackingEnv` needs
the joint speed (the divergence check), the tool tip's position (x along the wall normal, z for
s along the wall) and its linear velocity along x and z (the observation). Read through the
bindings that was ``qvel.tolist()``, a Python sum of seven squares, ``site_xpos.tolist()``, a
``mj_objectVelocity`` call and ``tolist()`` of its result, each a Python-C crossing. The kernel
reads the MjData arrays in place and writes the five numbers into one float64 array (one call,
given one argument: a table of addresses, as :mod:`fti_env.inner_loop_kernel`'s single-arm call).

Same bits as what it replaces (``tests/test_sample_kernel.py`` checks them against MuJoCo's C
function and Python's own sum on random states):

- the sum of squares in Python's left-to-right order (no FMA: numba without ``fastmath`` contracts
  nothing), so the env's speed check decides as before (its fallback to ``np.dot`` near the limit
  is unchanged, see :func:`fti_env.force_tracking_v0._speed2_below_limit`);
- the velocity as MuJoCo's ``mj_objectVelocity(..., mjOBJ_SITE, site, flg_local=0)``: the body's
  com-based velocity ``cvel`` moved to the site, ``lin = cvel[3:] - (p - c) x cvel[:3]`` with ``p``
  the site's position and ``c`` the tree's ``subtree_com`` (``mju_transformSpatial``'s operations
  in its order; the numpy port of the same function for N arms is :mod:`fti_env.mj_batched`).
"""

from __future__ import annotations

import mujoco
import numpy as np
from numba import carray, njit

from fti_env.inner_loop_kernel import NV, _f64_at

# the output array's layout
S_SPEED2, S_X, S_Z, S_XDOT, S_ZDOT = range(5)
N_OUT = 5
# the table: addresses of qvel (nv,), the site's xpos (3,), its body's cvel (6,), the tree's subtree_com (3,), out
T_QVEL, T_XPOS, T_CVEL, T_COM, T_OUT = range(5)
N_TABLE = 5


def make_table(model: mujoco.MjModel, d: mujoco.MjData, site: int, out: np.ndarray) -> np.ndarray:
    """The kernel's table for site ``site`` of ``d`` and the output ``out`` (float64, N_OUT). The caller keeps
    ``d`` and ``out`` alive while it uses the table (their memory is fixed for their life)."""
    if model.nv != NV or d.qvel.shape != (NV,):
        raise ValueError(f"model: the sample kernel reads {NV} joint speeds, got nv = {model.nv}")
    if not (out.dtype == np.float64 and out.shape == (N_OUT,) and out.flags.c_contiguous):
        raise ValueError(f"out: expected a contiguous float64 array of {N_OUT}, got {out!r}")
    body = int(model.site_bodyid[site])
    root = int(model.body_rootid[body])
    t = np.zeros(N_TABLE, np.int64)
    t[T_QVEL], t[T_XPOS], t[T_CVEL], t[T_COM], t[T_OUT] = (
        d.qvel.ctypes.data, d.site_xpos[site].ctypes.data, d.cvel[body].ctypes.data,
        d.subtree_com[root].ctypes.data, out.ctypes.data)
    return t


@njit(nogil=True, cache=True, error_model="numpy")
def sample(t):
    """Joint speed squared, the tool's x and z, and its linear velocity along x and z, into ``out``."""
    qv = carray(_f64_at(t[T_QVEL]), (NV,))
    p = carray(_f64_at(t[T_XPOS]), (3,))
    cv = carray(_f64_at(t[T_CVEL]), (6,))
    c = carray(_f64_at(t[T_COM]), (3,))
    out = carray(_f64_at(t[T_OUT]), (N_OUT,))
    q0, q1, q2, q3, q4, q5, q6 = qv[0], qv[1], qv[2], qv[3], qv[4], qv[5], qv[6]
    out[S_SPEED2] = q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3 + q4 * q4 + q5 * q5 + q6 * q6
    out[S_X] = p[0]
    out[S_Z] = p[2]
    d0, d1, d2 = p[0] - c[0], p[1] - c[1], p[2] - c[2]  # mju_sub3(dif, pos, com)
    # mju_cross(cros, dif, cvel) then mju_sub3(lin, cvel + 3, cros): x and z components
    out[S_XDOT] = cv[3] - (d1 * cv[2] - d2 * cv[1])
    out[S_ZDOT] = cv[5] - (d0 * cv[1] - d1 * cv[0])
