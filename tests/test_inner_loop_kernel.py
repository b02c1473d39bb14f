"""The compiled inner loop (fti_env.inner_loop_kernel, used by fti_env.arm.InnerLoop and the batched
plant) against the inner loop written with MuJoCo's own C helpers and np.dot, bit for bit.

The reference, :func:`reference_torques`, is the inner loop as it was before the kernel (MuJoCo's
mj_jacSite, mju_* and mj_mulM called from Python, numpy's BLAS for the three products): an
independent computation of the same arithmetic. The states are random joint angles and speeds
(and random commands, gains, postures), plus rank-deficient Jacobians (Cholesky's clamp branch),
large and tiny damping, and the tool exactly at its desired orientation.

The products' operation order is that of numpy's OpenBLAS on its Haswell core (see the kernel's
docstring). The kernel's bits are the same on every machine; np.dot's follow the BLAS kernel numpy
picks for the CPU. So the comparison is exact where numpy's OpenBLAS runs its Haswell core (asked
of the library itself, ``openblas_get_corename``), and elsewhere (another core, another BLAS, or
the core unknown) a tolerance of 1e-13 times the condition number of J J' + lambda^2 I, relative
to the torques' size: the products then differ in their last bits, the 6x6 solve amplifies that
by at most its condition number. The Cholesky test involves no BLAS and is exact everywhere.
"""

import copy
import ctypes
import glob
import os
import pickle

import mujoco
import numpy as np
import pytest

from fti_env import inner_loop_kernel as ilk
from fti_env.arm import Q_TOOL, InnerLoop, InnerLoopGains, load_model
from fti_env.batched_plant import BatchedInnerLoop, CpuPhysics

RNG = np.random.default_rng(2026)


def _openblas_core() -> str | None:
    """The core numpy's bundled OpenBLAS dispatched to (e.g. 'Haswell'), or None if not found."""
    libs = glob.glob(os.path.join(os.path.dirname(np.__file__), os.pardir, "numpy.libs", "libscipy_openblas*"))
    for path in libs:
        lib = ctypes.CDLL(path)
        for name in ("scipy_openblas_get_corename64_", "scipy_openblas_get_corename"):
            fn = getattr(lib, name, None)
            if fn is not None:
                fn.restype = ctypes.c_char_p
                return fn().decode()
    return None


EXACT = _openblas_core() == "Haswell"  # np.dot computes in the kernel's order (see the module docstring)


def _assert_same(got, ref, cond):
    """Bit for bit (signed zeros included) where np.dot runs the kernel's order; else within the
    rounding of the products amplified by the solve's condition number ``cond``."""
    if EXACT:
        assert np.array_equal(got.view(np.int64), ref.view(np.int64)), (got, ref)
    else:
        np.testing.assert_allclose(got, ref, rtol=0, atol=1e-13 * cond * max(1.0, float(np.max(np.abs(ref)))))


def reference_torques(m, d, site, gains: InnerLoopGains, q_posture, p_c, v_ff):
    """The inner loop with MuJoCo's C helpers and np.dot (fti_env.arm before the kernel)."""
    nv = m.nv
    k_x, k_v, k_null, lam2 = gains.k_x_per_s, gains.k_v_per_s, gains.k_null_per_s, gains.damping**2
    jac, quat, rot_err, err = np.zeros((6, nv)), np.zeros(4), np.zeros(3), np.zeros(6)
    qd_p, jqd_p, rhs, a, y = np.zeros(nv), np.zeros(6), np.zeros(6), np.zeros((6, 6)), np.zeros(6)
    qd_cmd, qdd, tau, out = np.zeros(nv), np.zeros(nv), np.zeros(nv), np.zeros(nv)
    mujoco.mj_jacSite(m, d, jac[:3], jac[3:], site)
    mujoco.mju_sub3(err[:3], p_c, d.site_xpos[site])
    mujoco.mju_mat2Quat(quat, d.site_xmat[site])
    mujoco.mju_subQuat(rot_err, Q_TOOL, quat)
    mujoco.mju_rotVecQuat(err[3:], rot_err, quat)
    mujoco.mju_scl(err, err, k_x)
    mujoco.mju_addTo3(err[:3], v_ff)
    mujoco.mju_sub(qd_p, q_posture, d.qpos)
    mujoco.mju_scl(qd_p, qd_p, k_null)
    np.dot(jac, qd_p, out=jqd_p)
    mujoco.mju_sub(rhs, err, jqd_p)
    np.dot(jac, jac.T, out=a)
    mujoco.mju_addTo(a.reshape(-1), (lam2 * np.eye(6)).reshape(-1))
    mujoco.mju_cholFactor(a, 0.0)
    mujoco.mju_cholSolve(y, a, rhs)
    with np.errstate(invalid="ignore"):  # a clamped pivot gives inf and nan, as in the kernel
        np.dot(jac.T, y, out=qd_cmd)
    mujoco.mju_addTo(qd_cmd, qd_p)
    mujoco.mju_sub(qdd, qd_cmd, d.qvel)
    mujoco.mju_scl(qdd, qdd, k_v)
    mujoco.mj_mulM(m, d, tau, qdd)
    mujoco.mju_add(out, tau, d.qfrc_bias)
    return out


def _random_state(m, d, rng, kind="random"):
    """A random joint state (positions, speeds) with mj_forward, and a random command near the tool."""
    site = m.site("tool_tip").id
    if kind == "singular":  # the elbow straight and the wrist aligned: J loses rank
        d.qpos[:] = rng.uniform(-0.3, 0.3, 7) * np.array([1, 1, 1, 0, 1, 0, 1])
    else:
        lo, hi = m.jnt_range[:, 0], m.jnt_range[:, 1]
        d.qpos[:] = rng.uniform(lo, hi)
    d.qvel[:] = rng.normal(size=7) * rng.choice([0.0, 0.1, 3.0])
    mujoco.mj_forward(m, d)
    p_c = d.site_xpos[site] + rng.normal(size=3) * rng.choice([0.0, 1e-4, 1e-2])
    v_ff = rng.normal(size=3) * rng.choice([0.0, 0.1])
    q_posture = d.qpos + rng.normal(size=7) * 0.3
    return p_c, v_ff, q_posture


def _random_gains(rng):
    return InnerLoopGains(k_x_per_s=float(rng.uniform(1.0, 200.0)), k_v_per_s=float(rng.uniform(10.0, 600.0)),
                          k_null_per_s=float(rng.choice([0.0, rng.uniform(0.0, 20.0)])),
                          damping=float(rng.choice([1e-3, 0.1, 1e-8, rng.uniform(1e-6, 0.1)])))


def _kernel(inner: InnerLoop, d, p_c, v_ff, q_posture):
    inner.q_posture = q_posture
    return inner.torques(d, p_c, v_ff).copy()


@pytest.mark.parametrize("kind", ["random", "singular"])
def test_kernel_equals_the_c_helpers_bit_for_bit(kind):
    m = load_model()
    d = mujoco.MjData(m)
    site = m.site("tool_tip").id
    rng = np.random.default_rng(7 if kind == "random" else 8)
    for _ in range(1500):
        gains = _random_gains(rng)
        inner = InnerLoop(m, gains)
        p_c, v_ff, q_posture = _random_state(m, d, rng, kind)
        ref = reference_torques(m, d, site, gains, q_posture, p_c, v_ff)
        got = _kernel(inner, d, p_c, v_ff, q_posture)
        _assert_same(got, ref, 1.0 if EXACT else np.linalg.cond(_jjt_plus(m, d, site, gains.damping**2)))


def test_kernel_at_the_desired_orientation_and_rank_deficient():
    """The tool exactly at Q_TOOL (quat2Vel's small-axis branch), and a zero-damping-like A whose
    Cholesky pivots go negative (the clamp that clears a column)."""
    m = load_model()
    d = mujoco.MjData(m)
    site = m.site("tool_tip").id
    from fti_env.arm import solve_start_pose
    d.qpos[:] = solve_start_pose(m, np.array([0.4, 0.0, 0.3]))
    mujoco.mj_forward(m, d)
    gains = InnerLoopGains(damping=1e-10)
    posture = d.qpos.copy()
    for p_c in (d.site_xpos[site].copy(), d.site_xpos[site] + 1e-3):
        ref = reference_torques(m, d, site, gains, posture, p_c, np.zeros(3))
        got = _kernel(InnerLoop(m, gains), d, p_c, np.zeros(3), posture)
        _assert_same(got, ref, 1.0 if EXACT else np.linalg.cond(_jjt_plus(m, d, site, gains.damping**2)))
    if not EXACT:
        pytest.skip("the clamped-pivot cases below compare nan and inf patterns, which another BLAS order "
                    f"can change (numpy's OpenBLAS core here: {_openblas_core()})")
    # straight arm, no damping to speak of (lambda^2 underflows to 0): JJ' is singular to rounding
    clamped = 0
    rng = np.random.default_rng(3)
    for _ in range(300):
        d.qpos[:] = 0.0
        d.qpos[rng.integers(0, 7)] = rng.choice([0.0, 1e-9])
        d.qvel[:] = rng.normal(size=7)
        mujoco.mj_forward(m, d)
        g = InnerLoopGains(damping=float(rng.choice([1e-200, 1e-10])))
        p_c = d.site_xpos[site] + rng.normal(size=3) * 1e-3
        ref = reference_torques(m, d, site, g, d.qpos + 0.1, p_c, np.zeros(3))
        got = _kernel(InnerLoop(m, g), d, p_c, np.zeros(3), d.qpos + 0.1)
        assert np.array_equal(got, ref, equal_nan=True)
        a = _jjt_plus(m, d, site, g.damping**2)
        clamped += mujoco.mju_cholFactor(a, 0.0) < 6
    assert clamped > 30  # the clamp branch ran


def _jjt_plus(m, d, site, lam2):
    jac = np.zeros((6, 7))
    mujoco.mj_jacSite(m, d, jac[:3], jac[3:], site)
    return jac @ jac.T + lam2 * np.eye(6)


def test_chol_solve_equals_mujoco_on_spd_and_deficient_matrices():
    """The kernel's 6x6 Cholesky against mju_cholFactor + mju_cholSolve (no BLAS involved)."""
    from numba import njit

    @njit(error_model="numpy")
    def solve(a, y):
        ilk._chol_solve6(a, y)

    rng = np.random.default_rng(5)
    for _ in range(3000):
        j = rng.normal(size=(6, rng.integers(1, 9)))  # fewer columns than 6: rank-deficient
        a = j @ j.T + rng.choice([0.0, 1e-12, 1e-3]) * np.eye(6)
        rhs = rng.normal(size=6)
        ref_a, ref = a.copy(), np.zeros(6)
        mujoco.mju_cholFactor(ref_a, 0.0)
        mujoco.mju_cholSolve(ref, ref_a, rhs)
        got_a, got = a.reshape(-1).copy(), rhs.copy()
        solve(got_a, got)
        assert np.array_equal(got_a, ref_a.reshape(-1), equal_nan=True)
        assert np.array_equal(got, ref, equal_nan=True)


def test_batched_kernel_equals_the_single_kernel_per_row():
    m = load_model()
    n = 40
    phys = CpuPhysics(n, 2000)
    rng = np.random.default_rng(11)
    lo, hi = m.jnt_range[:, 0], m.jnt_range[:, 1]
    ids = np.arange(n)
    phys.reset(ids, rng.uniform(lo, hi, size=(n, 7)))
    phys.qvel[:, :7] = rng.normal(size=(n, 7))
    phys.forward(None)
    gains = _random_gains(rng)
    batched = BatchedInnerLoop(phys.model, gains)
    p_c = phys.site_xpos[:, phys.site] + rng.normal(size=(n, 3)) * 1e-2
    v_ff = rng.normal(size=(n, 3)) * 0.1
    q_posture = rng.uniform(lo, hi, size=(n, 7))
    sub = np.array([3, 4, 17, 39])
    for rows in (None, sub):
        idx = ids if rows is None else rows
        tau = batched.torques(phys, rows, p_c[idx], v_ff[idx], q_posture[idx])
        d = mujoco.MjData(phys.model)
        inner = InnerLoop(phys.model, gains)
        for k, r in enumerate(idx):
            d.qpos[:], d.qvel[:] = phys.qpos[r], phys.qvel[r]
            mujoco.mj_forward(phys.model, d)
            assert np.array_equal(d.M, phys.M[r])  # the same state in both
            assert np.array_equal(tau[k], _kernel(inner, d, p_c[r], v_ff[r], q_posture[r])), (rows, r)


def test_inner_loop_survives_pickle_and_deepcopy():
    m = load_model()
    d = mujoco.MjData(m)
    rng = np.random.default_rng(4)
    p_c, v_ff, q_posture = _random_state(m, d, rng)
    inner = InnerLoop(m, InnerLoopGains(k_x_per_s=80.0))
    ref = _kernel(inner, d, p_c, v_ff, q_posture)
    for twin in (copy.deepcopy(inner), pickle.loads(pickle.dumps(inner))):
        assert np.array_equal(twin.torques(d, p_c, v_ff), ref)
        d2 = copy.deepcopy(d)
        assert np.array_equal(twin.torques(d2, p_c, v_ff), ref)  # rebinds to another data


def test_inner_loop_reads_the_command_each_call_whatever_its_type():
    """The kernel finds p_c, v_ff and out by address: an array changed in place between calls, a
    list, or another dtype (converted, a copy) must all give the torques of their current values."""
    m = load_model()
    d = mujoco.MjData(m)
    p_c, v_ff, q_posture = _random_state(m, d, np.random.default_rng(9))
    ref = _kernel(InnerLoop(m), d, p_c, v_ff, q_posture)
    moved = _kernel(InnerLoop(m), d, p_c + 0.01, v_ff, q_posture)
    assert not np.array_equal(ref, moved)
    inner = InnerLoop(m)
    inner.q_posture = q_posture
    arr = p_c.copy()
    assert np.array_equal(inner.torques(d, arr, v_ff), ref)
    arr += 0.01
    assert np.array_equal(inner.torques(d, arr, v_ff), moved)  # the same array, changed in place
    lst = p_c.tolist()
    assert np.array_equal(inner.torques(d, lst, v_ff), ref)
    lst[:] = (p_c + 0.01).tolist()
    assert np.array_equal(inner.torques(d, lst, v_ff), moved)  # the same list, changed in place
    ints = np.zeros(3, np.int64)
    assert np.array_equal(inner.torques(d, p_c, ints), _kernel(InnerLoop(m), d, p_c, np.zeros(3), q_posture))
    out = np.zeros(7)
    assert inner.torques(d, p_c, v_ff, out=out) is out and np.array_equal(out, ref)
    for bad in (np.zeros(7, np.float32), np.zeros(6), np.zeros(14)[::2]):
        with pytest.raises(ValueError, match="out"):
            inner.torques(d, p_c, v_ff, out=bad)


def test_bad_arrays_are_refused_before_the_kernel_reads_them():
    """The kernel reads without bounds checks: wrong sizes, rows or another model's data are errors."""
    m = load_model()
    with pytest.raises(ValueError, match="another model"):
        InnerLoop(m).torques(mujoco.MjData(mujoco.MjModel.from_xml_string("<mujoco><worldbody/></mujoco>")),
                             np.zeros(3), np.zeros(3))
    phys = CpuPhysics(3, 2000)
    phys.reset(np.arange(3), np.zeros((3, 7)))
    batched = BatchedInnerLoop(phys.model)
    z3, z7 = np.zeros((2, 3)), np.zeros((2, 7))
    with pytest.raises(ValueError, match="ids"):
        batched.torques(phys, np.array([1, 3]), z3, z3, z7)
    with pytest.raises(ValueError, match="p_c"):
        batched.torques(phys, np.array([0, 1]), np.zeros((1, 3)), z3, z7)
    assert batched.torques(phys, np.array([0, 2]), z3, z3, z7).shape == (2, 7)
