"""The inner loop's arithmetic (:class:`fti_env.arm.InnerLoop`, see :mod:`fti_env.arm`) as one
compiled kernel per arm, and the same kernel over the rows of a batch of arms.

Why compiled. Written with MuJoCo's C helpers from Python, one control step of the inner loop was
about 21 binding calls and three ``np.dot`` (about a third of the single env's step); the batched
plant's numpy version cost about 25 numpy calls per helper per batch step. The kernel does the
same operations in one call (numba ``njit``): ``InnerLoop.torques`` about 6 times faster
(best of 5, three interleaved rounds, old tree vs this one on the same loaded 2-core machine:
45-59 us vs 7.0-8.7 us per call) with ``python -m timeit -s "import gymnasium as gym, fti_env;
e = gym.make('FTI/ForceTracking-v0').unwrapped; e.reset(seed=0); i = e.inner"
"i.torques(e.data, e._p_c, e._v_ff, e._ctrl)"``. No
``fastmath``: no reassociation, and no product and sum contracted into an FMA unless written so;
``error_model="numpy"``: a division by zero gives inf or nan as in C; ``cache=True``: a process
compiles the kernel once (seconds) and later processes load it from ``__pycache__``.

Same bits. Every operation is the one, in the order, of the function it replaces
(``tests/test_inner_loop_kernel.py`` checks the whole kernel against those functions, bit for
bit, signed zeros included, on random states, singular arms and clamped Cholesky pivots):

- MuJoCo 4.1's ``mj_jacSite``, ``mju_mat2Quat``, ``mju_subQuat`` (libm's ``atan2``, as MuJoCo's),
  ``mju_rotVecQuat``, ``mju_cholFactor`` / ``mju_cholSolve`` (their ``mju_dot`` sums in four lanes;
  4.1's solve multiplies by the diagonal's reciprocal), ``mj_mulM`` (the CSR ``d.M``) and the
  elementwise ``mju_sub``, ``mju_scl``, ``mju_add``;
- the three matrix products the inner loop took from ``np.dot``: ``J qd_p`` (``dgemv``,
  transposed), ``J J'`` (``dsyrk``) and ``J' y`` (``dgemv``), in the order of numpy's OpenBLAS
  0.3 kernels for its Haswell core (AVX2 with FMA), written out with explicit fused multiply-adds
  (``llvm.fma``, exact on every machine). So the trajectories are those computed before the
  kernel on a machine whose numpy runs those kernels (this project's: ``openblas_get_corename``
  says Haswell), and the inner loop's bits no longer depend on the CPU's BLAS kernel nor on the
  installed MuJoCo's helpers (the solve's order changed between MuJoCo 4.0 and 4.1). Where
  numpy's OpenBLAS picks another core (SkylakeX, Zen, arm64, ...), ``np.dot`` itself gives other
  last bits: there the test compares the kernel with the np.dot reference within the rounding
  (a tolerance), and the single and the vector env still agree bit for bit (both run this kernel).

The kernel is written for the 7-DoF arm of :mod:`fti_env.arm` (the three products are spelled out
for 7 joints and a 6-D task); :func:`model_constants` checks the model.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np
from llvmlite import ir
from numba import carray, njit, types
from numba.core import cgutils
from numba.extending import intrinsic

NV = 7  # the arm's joints (the products below are written out for 7)
MINVAL = mujoco.mjMINVAL
PI = mujoco.mjPI

# par: the gains and the desired tool orientation, one float64 array
P_KX, P_KV, P_KNULL, P_LAM2, P_QTOOL = 0, 1, 2, 3, 4
N_PAR = 8
# work: the kernel's scratch, one float64 array
W_JAC, W_A, W_Y, W_ERR, W_QDP, W_QDD = 0, 42, 78, 84, 90, 97
N_WORK = 104
# table (the single arm's one argument, see arm_table): the addresses of its float64 arrays, the
# length of d.M, then the model constants of model_constants
(T_CDOF, T_COM, T_XPOS, T_XMAT, T_QPOS, T_QVEL, T_M, T_BIAS, T_PC, T_VFF, T_POSTURE, T_PAR, T_WORK,
 T_OUT, T_NM) = range(15)
T_IDX = 15


@intrinsic
def _fma(typingctx, a, b, c):
    """``a * b + c`` rounded once (``llvm.fma.f64``: the hardware instruction, or libm's ``fma``)."""
    sig = types.float64(types.float64, types.float64, types.float64)

    def codegen(context, builder, signature, args):
        d = ir.DoubleType()
        fn = cgutils.get_or_insert_function(builder.module, ir.FunctionType(d, [d, d, d]), "llvm.fma.f64")
        return builder.call(fn, args)

    return sig, codegen


@intrinsic
def _f64_at(typingctx, addr):
    """The float64 pointer at the address ``addr`` (an int64 from ``ndarray.ctypes.data``)."""
    sig = types.CPointer(types.float64)(types.int64)

    def codegen(context, builder, signature, args):
        return builder.inttoptr(args[0], ir.PointerType(ir.DoubleType()))

    return sig, codegen


def model_constants(model: mujoco.MjModel, site: int) -> tuple[np.ndarray, int, int]:
    """What the kernel needs from the model: one int array ``idx`` = [the dofs of the site's
    ancestor chain (mj_jac's), padded with -1 to nv; M_rownnz; M_rowadr; M_colind], the site's
    body's tree root (for ``subtree_com``) and the site."""
    if model.nv != NV or model.nq < NV:
        raise ValueError(f"model: the inner-loop kernel is written for the {NV}-DoF arm, got nv = {model.nv}")
    body = int(model.site_bodyid[site])
    root = int(model.body_rootid[body])
    while body and not model.body_dofnum[body]:
        body = int(model.body_parentid[body])
    chain = []
    i = int(model.body_dofadr[body] + model.body_dofnum[body] - 1) if body else -1
    while i >= 0:
        chain.append(i)
        i = int(model.dof_parentid[i])
    chain += [-1] * (NV - len(chain))
    idx = np.concatenate([chain, model.M_rownnz, model.M_rowadr, model.M_colind]).astype(np.int64)
    return idx, root, site


def make_par(k_x: float, k_v: float, k_null: float, lam2: float, q_tool: np.ndarray) -> np.ndarray:
    par = np.zeros(N_PAR)
    par[P_KX], par[P_KV], par[P_KNULL], par[P_LAM2] = k_x, k_v, k_null, lam2
    par[P_QTOOL:P_QTOOL + 4] = q_tool
    return par


@njit(nogil=True, cache=True, error_model="numpy")
def _mju_dot(a, ia, b, ib, n):
    """``mju_dot(a + ia, b + ib, n)``: four lanes while four entries are left, then the rest."""
    res = 0.0
    i = 0
    if n >= 4:
        s0 = a[ia] * b[ib]
        s1 = a[ia + 1] * b[ib + 1]
        s2 = a[ia + 2] * b[ib + 2]
        s3 = a[ia + 3] * b[ib + 3]
        i = 4
        while i <= n - 4:
            s0 = s0 + a[ia + i] * b[ib + i]
            s1 = s1 + a[ia + i + 1] * b[ib + i + 1]
            s2 = s2 + a[ia + i + 2] * b[ib + i + 2]
            s3 = s3 + a[ia + i + 3] * b[ib + i + 3]
            i += 4
        res = (s0 + s2) + (s1 + s3)
    r = n - i
    if r == 3:
        res = res + (a[ia + i] * b[ib + i] + a[ia + i + 1] * b[ib + i + 1] + a[ia + i + 2] * b[ib + i + 2])
    elif r == 2:
        res = res + (a[ia + i] * b[ib + i] + a[ia + i + 1] * b[ib + i + 1])
    elif r == 1:
        res = res + a[ia + i] * b[ib + i]
    return res


@njit(nogil=True, cache=True, error_model="numpy")
def _rotation_error(xmat, q_tool0, q_tool1, q_tool2, q_tool3, err):
    """err[3:6] = the world-frame rotation from the tool's orientation ``xmat`` (row-major 3x3) to
    the desired one: ``mju_mat2Quat``, ``mju_subQuat(Q_TOOL, quat)``, ``mju_rotVecQuat``."""
    m0, m1, m2, m3, m4, m5, m6, m7, m8 = (xmat[0], xmat[1], xmat[2], xmat[3], xmat[4], xmat[5], xmat[6],
                                          xmat[7], xmat[8])
    # mju_mat2Quat: the largest component first
    if m0 + m4 + m8 > 0:
        q0 = 0.5 * math.sqrt(1 + m0 + m4 + m8)
        q1 = 0.25 * (m7 - m5) / q0
        q2 = 0.25 * (m2 - m6) / q0
        q3 = 0.25 * (m3 - m1) / q0
    elif m0 > m4 and m0 > m8:
        q1 = 0.5 * math.sqrt(1 + m0 - m4 - m8)
        q0 = 0.25 * (m7 - m5) / q1
        q2 = 0.25 * (m1 + m3) / q1
        q3 = 0.25 * (m2 + m6) / q1
    elif m4 > m8:
        q2 = 0.5 * math.sqrt(1 - m0 + m4 - m8)
        q0 = 0.25 * (m2 - m6) / q2
        q1 = 0.25 * (m1 + m3) / q2
        q3 = 0.25 * (m5 + m7) / q2
    else:
        q3 = 0.5 * math.sqrt(1 - m0 - m4 + m8)
        q0 = 0.25 * (m3 - m1) / q3
        q1 = 0.25 * (m2 + m6) / q3
        q2 = 0.25 * (m5 + m7) / q3
    norm = math.sqrt(q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3)  # mju_normalize4
    if norm < MINVAL:
        q0, q1, q2, q3 = 1.0, 0.0, 0.0, 0.0
    elif abs(norm - 1) > MINVAL:
        inv = 1 / norm
        q0, q1, q2, q3 = q0 * inv, q1 * inv, q2 * inv, q3 * inv
    # mju_subQuat(res, Q_TOOL, quat): qdif = neg(quat) * Q_TOOL, then mju_quat2Vel(res, qdif, 1)
    a0, a1, a2, a3 = q0, -q1, -q2, -q3
    b0, b1, b2, b3 = q_tool0, q_tool1, q_tool2, q_tool3
    d0 = a0 * b0 - a1 * b1 - a2 * b2 - a3 * b3
    d1 = a0 * b1 + a1 * b0 + a2 * b3 - a3 * b2
    d2 = a0 * b2 - a1 * b3 + a2 * b0 + a3 * b1
    d3 = a0 * b3 + a1 * b2 - a2 * b1 + a3 * b0
    sin_half = math.sqrt(d1 * d1 + d2 * d2 + d3 * d3)  # mju_normalize3
    if sin_half < MINVAL:
        x0, x1, x2 = 1.0, 0.0, 0.0
    else:
        inv = 1 / sin_half
        x0, x1, x2 = d1 * inv, d2 * inv, d3 * inv
    speed = 2 * math.atan2(sin_half, d0)
    if speed > PI:
        speed -= 2 * PI
    speed /= 1.0
    v0, v1, v2 = x0 * speed, x1 * speed, x2 * speed
    # mju_rotVecQuat(err_r, v, quat)
    if v0 == 0 and v1 == 0 and v2 == 0:
        err[3], err[4], err[5] = 0.0, 0.0, 0.0
    elif q0 == 1 and q1 == 0 and q2 == 0 and q3 == 0:
        err[3], err[4], err[5] = v0, v1, v2
    else:
        t0 = q0 * v0 + q2 * v2 - q3 * v1
        t1 = q0 * v1 + q3 * v0 - q1 * v2
        t2 = q0 * v2 + q1 * v1 - q2 * v0
        err[3] = v0 + 2 * (q2 * t2 - q3 * t1)
        err[4] = v1 + 2 * (q3 * t0 - q1 * t2)
        err[5] = v2 + 2 * (q1 * t1 - q2 * t0)


@njit(nogil=True, cache=True, error_model="numpy")
def _gemv_rows(jac, x, out):
    """out[r] = J[r] . x for the 6x7 J (row-major): OpenBLAS dgemv_t's order on a 7x6 column-major
    matrix: the first four entries in AVX2 lanes (an FMA each from 0, lanes summed (0+2)+(1+3)),
    the last three as the compiled tail ``y += a4 x4 + a5 x5 + a6 x6`` (two FMAs)."""
    for r in range(6):
        o = 7 * r
        s = ((_fma(jac[o], x[0], 0.0) + _fma(jac[o + 2], x[2], 0.0))
             + (_fma(jac[o + 1], x[1], 0.0) + _fma(jac[o + 3], x[3], 0.0)))
        y = 0.0 + s
        out[r] = y + _fma(jac[o + 6], x[6], _fma(jac[o + 4], x[4], jac[o + 5] * x[5]))


@njit(nogil=True, cache=True, error_model="numpy")
def _gemv_cols(jac, x, out):
    """out[c] = sum_r J[r, c] x[r] for the 6x7 J (row-major): OpenBLAS dgemv_n's order on the 7x6
    column-major J': rows 0-3 in the 4x4 AVX2 kernel over x[0:4] then the 4x2 kernel over x[4:6],
    rows 4-6 in the plain tail loop."""
    for c in range(4):
        y = 0.0 + (_fma(jac[14 + c], x[2], jac[c] * x[0]) + _fma(jac[21 + c], x[3], jac[7 + c] * x[1]))
        out[c] = y + (jac[28 + c] * x[4] + jac[35 + c] * x[5])
    for c in range(4, 7):
        t = 0.0
        for r in range(6):
            t += jac[7 * r + c] * x[r]
        out[c] = 0.0 + t


@njit(nogil=True, cache=True, error_model="numpy")
def _syrk(jac, a):
    """a = J J' for the 6x7 J (row-major): OpenBLAS dsyrk's order, one FMA chain over the 7
    columns from 0 for every entry (so the result is symmetric)."""
    for i in range(6):
        for j in range(i, 6):
            t = 0.0
            for k in range(7):
                t = _fma(jac[7 * i + k], jac[7 * j + k], t)
            a[6 * i + j] = t
            a[6 * j + i] = t


@njit(nogil=True, cache=True, error_model="numpy")
def _chol_solve6(a, y):
    """``mju_cholFactor(a, 6, 0)`` in place on the row-major 6x6 ``a``, then
    ``mju_cholSolve(y, a, y, 6)`` (MuJoCo 4.1's: the forward sums subtract a four-lane block
    first, then entry by entry; both passes multiply by the diagonal's reciprocal)."""
    n = 6
    for j in range(n):
        t = a[j * (n + 1)]
        if j:
            t -= _mju_dot(a, j * n, a, j * n, j)
        deficient = not t >= 0.0  # NaN counts as deficient
        if deficient:
            t = 0.0
        a[j * (n + 1)] = math.sqrt(t)
        if deficient:
            for i in range(j + 1, n):
                a[i * n + j] = 0.0
        else:
            inv = 1 / a[j * (n + 1)]
            for i in range(j + 1, n):
                a[i * n + j] = (a[i * n + j] - _mju_dot(a, i * n, a, j * n, j)) * inv
    for i in range(n):  # forward: L y = rhs
        t = y[i]
        k = 0
        if i >= 4:
            o = i * n
            s0, s1, s2, s3 = a[o] * y[0], a[o + 1] * y[1], a[o + 2] * y[2], a[o + 3] * y[3]
            k = 4
            while k <= i - 4:
                s0 = s0 + a[o + k] * y[k]
                s1 = s1 + a[o + k + 1] * y[k + 1]
                s2 = s2 + a[o + k + 2] * y[k + 2]
                s3 = s3 + a[o + k + 3] * y[k + 3]
                k += 4
            t = t - ((s0 + s2) + (s1 + s3))
        while k < i:
            t = t - a[i * n + k] * y[k]
            k += 1
        y[i] = t * (1 / a[i * (n + 1)])
    for i in range(n - 1, -1, -1):  # backward: L' x = y, column by column
        y[i] = y[i] * (1 / a[i * (n + 1)])
        if i and y[i] != 0.0:
            s = -y[i]
            for j in range(i):
                y[j] = y[j] + a[i * n + j] * s


@njit(nogil=True, cache=True, error_model="numpy")
def _arm(cdof, com, xpos, xmat, qpos, qvel, mass, qfrc_bias, p_c, v_ff, q_posture, par, idx, work, out):
    """One arm's joint torques into ``out`` (see :mod:`fti_env.arm`); arrays as in MjData."""
    nv = NV
    jac = work[W_JAC:W_JAC + 6 * nv]  # row-major 6 x nv: [jacp; jacr]
    a = work[W_A:W_A + 36]
    y = work[W_Y:W_Y + 6]
    err = work[W_ERR:W_ERR + 6]
    qd_p = work[W_QDP:W_QDP + nv]
    qdd = work[W_QDD:W_QDD + nv]
    # mj_jacSite: offset from the tree's com, cross(cdof_rot, offset) + cdof_lin along the chain
    jac[:] = 0.0
    o0, o1, o2 = xpos[0] - com[0], xpos[1] - com[1], xpos[2] - com[2]
    for k in range(nv):
        i = idx[k]
        if i < 0:
            break
        c0, c1, c2, c3, c4, c5 = cdof[i, 0], cdof[i, 1], cdof[i, 2], cdof[i, 3], cdof[i, 4], cdof[i, 5]
        jac[i] = c3 + (c1 * o2 - c2 * o1)
        jac[nv + i] = c4 + (c2 * o0 - c0 * o2)
        jac[2 * nv + i] = c5 + (c0 * o1 - c1 * o0)
        jac[3 * nv + i] = c0
        jac[4 * nv + i] = c1
        jac[5 * nv + i] = c2
    # task error, scaled, plus the feed-forward velocity
    err[0], err[1], err[2] = p_c[0] - xpos[0], p_c[1] - xpos[1], p_c[2] - xpos[2]
    _rotation_error(xmat, par[P_QTOOL], par[P_QTOOL + 1], par[P_QTOOL + 2], par[P_QTOOL + 3], err)
    k_x = par[P_KX]
    for r in range(6):
        err[r] = err[r] * k_x
    err[0] += v_ff[0]
    err[1] += v_ff[1]
    err[2] += v_ff[2]
    # null-space posture velocity and the right-hand side
    k_null = par[P_KNULL]
    for i in range(nv):
        qd_p[i] = (q_posture[i] - qpos[i]) * k_null
    _gemv_rows(jac, qd_p, y)
    for r in range(6):
        y[r] = err[r] - y[r]
    # (J J' + lambda^2 I) y = rhs
    _syrk(jac, a)
    lam2 = par[P_LAM2]
    for r in range(6):
        for c in range(6):
            a[6 * r + c] = a[6 * r + c] + (lam2 if r == c else 0.0)
    _chol_solve6(a, y)
    # qd_cmd = J' y + qd_p; qdd = K_v (qd_cmd - qd)
    _gemv_cols(jac, y, qdd)
    k_v = par[P_KV]
    for i in range(nv):
        qdd[i] = ((qdd[i] + qd_p[i]) - qvel[i]) * k_v
    # tau = M qdd (mj_mulM on the CSR d.M), plus the bias
    rownnz, rowadr, colind = idx[nv:2 * nv], idx[2 * nv:3 * nv], idx[3 * nv:]
    for i in range(nv):
        adr = rowadr[i]
        diag = rownnz[i] - 1
        out[i] = mass[adr + diag] * qdd[i]
        for k in range(diag - 1, -1, -1):
            j = colind[adr + k]
            val = mass[adr + k]
            out[i] += val * qdd[j]
            out[j] += val * qdd[i]
    for i in range(nv):
        out[i] = out[i] + qfrc_bias[i]


@njit(nogil=True, cache=True, error_model="numpy")
def arm_table(t):
    """One arm, every array given by its address in the int64 array ``t`` (layout ``T_*``): one
    argument, because the dispatcher's cost grows with each array argument (15 of them cost more
    than the kernel's arithmetic). The caller keeps the arrays alive and of the right size:
    :class:`fti_env.arm.InnerLoop` (``d.cdof`` (nv, 6), the tree root's ``subtree_com`` (3,), the
    site's ``xpos`` (3,) and ``xmat`` (9,), ``qpos``, ``qvel``, ``d.M``, ``qfrc_bias``, the command
    ``p_c``, ``v_ff`` (3,), ``q_posture`` (nv,), ``par``, ``work`` and the torques ``out`` (nv,))."""
    nv = NV
    _arm(carray(_f64_at(t[T_CDOF]), (nv, 6)), carray(_f64_at(t[T_COM]), (3,)), carray(_f64_at(t[T_XPOS]), (3,)),
         carray(_f64_at(t[T_XMAT]), (9,)), carray(_f64_at(t[T_QPOS]), (nv,)), carray(_f64_at(t[T_QVEL]), (nv,)),
         carray(_f64_at(t[T_M]), (t[T_NM],)), carray(_f64_at(t[T_BIAS]), (nv,)), carray(_f64_at(t[T_PC]), (3,)),
         carray(_f64_at(t[T_VFF]), (3,)), carray(_f64_at(t[T_POSTURE]), (nv,)), carray(_f64_at(t[T_PAR]), (N_PAR,)),
         t[T_IDX:], carray(_f64_at(t[T_WORK]), (N_WORK,)), carray(_f64_at(t[T_OUT]), (nv,)))


@njit(nogil=True, cache=True, error_model="numpy")
def rows_torques(rows, site, root, cdof, subtree_com, site_xpos, site_xmat, qpos, qvel, mass, qfrc_bias,
                 p_c, v_ff, q_posture, par, idx, out):
    """:func:`arm_table`'s arithmetic for the arms ``rows`` of a batch (arrays with the batch axis
    first, as ``mujoco.batch`` binds them); the command and ``out`` have one row per entry of
    ``rows``. Its scratch is its own, so calls on other rows may run in other threads."""
    work = np.empty(N_WORK)
    for k in range(rows.shape[0]):
        r = rows[k]
        _arm(cdof[r], subtree_com[r, root], site_xpos[r, site], site_xmat[r, site], qpos[r], qvel[r],
             mass[r], qfrc_bias[r], p_c[k], v_ff[k], q_posture[k], par, idx, work, out[k])
