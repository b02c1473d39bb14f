"""MuJoCo's small C helpers, batched over a leading axis in numpy, bit for bit.

The batched plant (:mod:`fti_env.batched_plant`) runs the single env's inner loop
(:class:`fti_env.arm.InnerLoop`, written with MuJoCo's C helpers for one arm) on N
arms at once. Each function here reproduces one helper's arithmetic in the same
order (MuJoCo 4.0's ``engine_util_*.c`` and ``engine_support.c``), so a sub-env
of the vector env computes the same bits as the single env;
``tests/test_vector_env.py`` checks every one against the C function on random
inputs, so a MuJoCo release that changes an operation order shows up there.

All arrays are float64; ``n`` is the batch axis.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

MINVAL = mujoco.mjMINVAL


def mat2quat(mat: np.ndarray) -> np.ndarray:
    """``mju_mat2Quat``: (n, 9) row-major rotation matrices to (n, 4) unit quaternions."""
    m = mat
    q = np.empty((m.shape[0], 4))
    c0 = (m[:, 0] + m[:, 4] + m[:, 8]) > 0
    c1 = ~c0 & (m[:, 0] > m[:, 4]) & (m[:, 0] > m[:, 8])
    c2 = ~c0 & ~c1 & (m[:, 4] > m[:, 8])
    c3 = ~(c0 | c1 | c2)
    if c0.all():  # the tool near its desired pose: the common case, without the masks' copies
        w = 0.5 * np.sqrt(1 + m[:, 0] + m[:, 4] + m[:, 8])
        q[:, 0] = w
        q[:, 1] = 0.25 * (m[:, 7] - m[:, 5]) / w
        q[:, 2] = 0.25 * (m[:, 2] - m[:, 6]) / w
        q[:, 3] = 0.25 * (m[:, 3] - m[:, 1]) / w
    else:
        if c0.any():
            r = m[c0]
            w = 0.5 * np.sqrt(1 + r[:, 0] + r[:, 4] + r[:, 8])
            q[c0] = np.stack([w, 0.25 * (r[:, 7] - r[:, 5]) / w, 0.25 * (r[:, 2] - r[:, 6]) / w,
                              0.25 * (r[:, 3] - r[:, 1]) / w], axis=1)
        if c1.any():
            r = m[c1]
            x = 0.5 * np.sqrt(1 + r[:, 0] - r[:, 4] - r[:, 8])
            q[c1] = np.stack([0.25 * (r[:, 7] - r[:, 5]) / x, x, 0.25 * (r[:, 1] + r[:, 3]) / x,
                              0.25 * (r[:, 2] + r[:, 6]) / x], axis=1)
        if c2.any():
            r = m[c2]
            y = 0.5 * np.sqrt(1 - r[:, 0] + r[:, 4] - r[:, 8])
            q[c2] = np.stack([0.25 * (r[:, 2] - r[:, 6]) / y, 0.25 * (r[:, 1] + r[:, 3]) / y, y,
                              0.25 * (r[:, 5] + r[:, 7]) / y], axis=1)
        if c3.any():
            r = m[c3]
            z = 0.5 * np.sqrt(1 - r[:, 0] - r[:, 4] + r[:, 8])
            q[c3] = np.stack([0.25 * (r[:, 3] - r[:, 1]) / z, 0.25 * (r[:, 2] + r[:, 6]) / z,
                              0.25 * (r[:, 5] + r[:, 7]) / z, z], axis=1)
    norm = np.sqrt(q[:, 0] * q[:, 0] + q[:, 1] * q[:, 1] + q[:, 2] * q[:, 2] + q[:, 3] * q[:, 3])
    fix = np.abs(norm - 1) > MINVAL
    if fix.any():
        q[fix] *= (1 / norm[fix])[:, None]
    small = norm < MINVAL
    if small.any():
        q[small] = (1.0, 0.0, 0.0, 0.0)
    return q


def sub_quat(qa: np.ndarray, qb: np.ndarray) -> np.ndarray:
    """``mju_subQuat``: the 3-D rotation ``res`` with ``qb * quat(res) = qa``; qa (4,) or (n, 4), qb (n, 4)."""
    qa = np.broadcast_to(qa, qb.shape)
    # qdif = neg(qb) * qa (mju_negQuat, mju_mulQuat)
    a0, a1, a2, a3 = qb[:, 0], -qb[:, 1], -qb[:, 2], -qb[:, 3]
    b0, b1, b2, b3 = qa[:, 0], qa[:, 1], qa[:, 2], qa[:, 3]
    d0 = a0 * b0 - a1 * b1 - a2 * b2 - a3 * b3
    d1 = a0 * b1 + a1 * b0 + a2 * b3 - a3 * b2
    d2 = a0 * b2 - a1 * b3 + a2 * b0 + a3 * b1
    d3 = a0 * b3 + a1 * b2 - a2 * b1 + a3 * b0
    # mju_quat2Vel(res, qdif, 1): axis = normalize3(qdif[1:]), speed = 2 atan2(|axis|, qdif[0])
    norm = np.sqrt(d1 * d1 + d2 * d2 + d3 * d3)
    small = norm < MINVAL
    inv = 1 / np.where(small, 1.0, norm)
    axis = np.stack([np.where(small, 1.0, d1 * inv), np.where(small, 0.0, d2 * inv),
                     np.where(small, 0.0, d3 * inv)], axis=1)
    # libm's atan2 (as MuJoCo's mju_atan2): numpy's arctan2 differs from it in the last bit for ~7% of inputs
    speed = 2 * np.fromiter(map(math.atan2, norm.tolist(), d0.tolist()), float, len(norm))
    speed = np.where(speed > mujoco.mjPI, speed - 2 * mujoco.mjPI, speed)
    speed = speed / 1
    return axis * speed[:, None]


def rot_vec_quat(vec: np.ndarray, quat: np.ndarray) -> np.ndarray:
    """``mju_rotVecQuat``: rotate (n, 3) vectors by (n, 4) quaternions."""
    v0, v1, v2 = vec[:, 0], vec[:, 1], vec[:, 2]
    q0, q1, q2, q3 = quat[:, 0], quat[:, 1], quat[:, 2], quat[:, 3]
    t0 = q0 * v0 + q2 * v2 - q3 * v1
    t1 = q0 * v1 + q3 * v0 - q1 * v2
    t2 = q0 * v2 + q1 * v1 - q2 * v0
    res = np.stack([v0 + 2 * (q2 * t2 - q3 * t1), v1 + 2 * (q3 * t0 - q1 * t2), v2 + 2 * (q1 * t1 - q2 * t0)], axis=1)
    zero = (v0 == 0) & (v1 == 0) & (v2 == 0)
    ident = (q0 == 1) & (q1 == 0) & (q2 == 0) & (q3 == 0)
    if zero.any() or ident.any():
        res[ident] = vec[ident]
        res[zero] = 0.0
    return res


def dot(a: np.ndarray, b: np.ndarray, n: int) -> np.ndarray:
    """``mju_dot`` over the first n entries of the last axis (its order: lanes of 4, then the rest)."""
    i = 0
    if n >= 4:
        s = [a[..., k] * b[..., k] for k in range(4)]
        i = 4
        while i <= n - 4:
            for k in range(4):
                s[k] = s[k] + a[..., i + k] * b[..., i + k]
            i += 4
        res = (s[0] + s[2]) + (s[1] + s[3])
    else:
        res = np.zeros(np.broadcast_shapes(a.shape[:-1], b.shape[:-1]))
    r = n - i
    if r == 3:
        res = res + (a[..., i] * b[..., i] + a[..., i + 1] * b[..., i + 1] + a[..., i + 2] * b[..., i + 2])
    elif r == 2:
        res = res + (a[..., i] * b[..., i] + a[..., i + 1] * b[..., i + 1])
    elif r == 1:
        res = res + a[..., i] * b[..., i]
    return res


def _dot_rows(xs: list, ys: list) -> np.ndarray:
    """:func:`dot` over lists of (n,) vectors (the k-th entries of every pair), in mju_dot's order."""
    n = len(xs)
    i = 0
    if n >= 4:
        s = [xs[k] * ys[k] for k in range(4)]
        i = 4
        while i <= n - 4:
            for k in range(4):
                s[k] = s[k] + xs[i + k] * ys[i + k]
            i += 4
        res = (s[0] + s[2]) + (s[1] + s[3])
    else:
        res = 0.0
    r = n - i
    if r == 3:
        res = res + (xs[i] * ys[i] + xs[i + 1] * ys[i + 1] + xs[i + 2] * ys[i + 2])
    elif r == 2:
        res = res + (xs[i] * ys[i] + xs[i + 1] * ys[i + 1])
    elif r == 1:
        res = res + xs[i] * ys[i]
    return res


def chol_solve(a: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """``mju_cholFactor(a, 0)`` then ``mju_cholSolve``: solve (n, k, k) SPD systems for (n, k) right-hand sides.

    Each matrix entry is one contiguous (n,) vector (structure of arrays), so every step of the
    factorisation is one short numpy operation across the batch."""
    k = a.shape[-1]
    el = a.transpose(1, 2, 0).copy()  # el[i, j] = a[:, i, j]
    L = [[None] * k for _ in range(k)]
    for j in range(k):
        t = el[j, j] - _dot_rows(L[j][:j], L[j][:j]) if j else el[j, j]
        bad = t < 0.0
        deficient = bad.any()
        if deficient:  # MuJoCo clamps to mindiag (0) and clears the column
            t = np.where(bad, 0.0, t)
        L[j][j] = np.sqrt(t)
        inv = 1 / L[j][j]
        for i in range(j + 1, k):
            col = (el[i, j] - _dot_rows(L[i][:j], L[j][:j])) * inv
            L[i][j] = np.where(bad, 0.0, col) if deficient else col
    y = list(rhs.T.copy())
    for i in range(k):  # forward: L y = rhs
        if i:
            y[i] = y[i] - _dot_rows(L[i][:i], y[:i])
        y[i] = y[i] / L[i][i]
    for i in range(k - 1, -1, -1):  # backward: L' x = y, column by column
        y[i] = y[i] / L[i][i]
        for j in range(i):
            y[j] = y[j] - L[i][j] * y[i]
    return np.stack(y, axis=1)


class MassMatrix:
    """``mj_mulM`` on the CSR inertia matrix ``d.M`` of many datas of one model (a serial chain or tree)."""

    def __init__(self, model: mujoco.MjModel):
        self.nv = model.nv
        # per dof i: its diagonal address and, nearest parent first, (address, parent dof)
        self.rows = []
        for i in range(model.nv):
            adr, nnz = int(model.M_rowadr[i]), int(model.M_rownnz[i])
            off = [(adr + k, int(model.M_colind[adr + k])) for k in range(nnz - 2, -1, -1)]
            self.rows.append((adr + nnz - 1, off))

    def mul(self, M: np.ndarray, vec: np.ndarray) -> np.ndarray:
        """(n, nM) matrices times (n, nv) vectors, in mj_mulM's order."""
        m, v = M.T.copy(), vec.T.copy()  # one contiguous (n,) vector per entry
        res = [m[diag] * v[i] for i, (diag, _) in enumerate(self.rows)]
        for i, (_, off) in enumerate(self.rows):
            for adr, j in off:
                res[i] = res[i] + m[adr] * v[j]
                res[j] = res[j] + m[adr] * v[i]
        return np.stack(res, axis=1)


class SiteJacobian:
    """``mj_jacSite`` of one site for many datas of one model, from their ``cdof`` and ``subtree_com``."""

    def __init__(self, model: mujoco.MjModel, site: int):
        body = int(model.site_bodyid[site])
        self.root = int(model.body_rootid[body])
        while body and not model.body_dofnum[body]:
            body = int(model.body_parentid[body])
        chain = []
        i = int(model.body_dofadr[body] + model.body_dofnum[body] - 1) if body else -1
        while i >= 0:
            chain.append(i)
            i = int(model.dof_parentid[i])
        self.chain = np.array(sorted(chain), dtype=int)
        self.nv = model.nv

    def __call__(self, cdof: np.ndarray, subtree_com: np.ndarray, point: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(n, 3, nv) translational and rotational Jacobians at ``point`` (n, 3); ``cdof`` (n, nv, 6)."""
        n = point.shape[0]
        offset = point - subtree_com[:, self.root]
        c = cdof[:, self.chain]  # (n, k, 6)
        o = offset[:, None, :]
        # mju_cross(tmp, cdof_rot, offset), then cdof_lin + tmp
        tmp = np.stack([c[:, :, 1] * o[:, :, 2] - c[:, :, 2] * o[:, :, 1],
                        c[:, :, 2] * o[:, :, 0] - c[:, :, 0] * o[:, :, 2],
                        c[:, :, 0] * o[:, :, 1] - c[:, :, 1] * o[:, :, 0]], axis=1)  # (n, 3, k)
        jacp = np.zeros((n, 3, self.nv))
        jacr = np.zeros((n, 3, self.nv))
        jacp[:, :, self.chain] = c[:, :, 3:].transpose(0, 2, 1) + tmp
        jacr[:, :, self.chain] = c[:, :, :3].transpose(0, 2, 1)
        return jacp, jacr


def object_velocity(cvel: np.ndarray, point: np.ndarray, com: np.ndarray) -> np.ndarray:
    """``mj_objectVelocity(..., flg_local=0)`` of a point on a body: (n, 6) [rot, lin] in the world frame,
    from the body's com-based velocity ``cvel`` (n, 6) and its tree's ``subtree_com`` (n, 3)."""
    dif = point - com
    w = cvel[:, :3]
    cros = np.stack([dif[:, 1] * w[:, 2] - dif[:, 2] * w[:, 1], dif[:, 2] * w[:, 0] - dif[:, 0] * w[:, 2],
                     dif[:, 0] * w[:, 1] - dif[:, 1] * w[:, 0]], axis=1)
    return np.concatenate([w, cvel[:, 3:] - cros], axis=1)
