"""fti_env.mj_batched against MuJoCo's own C functions, bit for bit, on random inputs."""

import mujoco
import numpy as np
import pytest

from fti_env import mj_batched as mb
from fti_env.arm import Q_TOOL, load_model

RNG = np.random.default_rng(12)


def _quats(n):
    q = RNG.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    q[: n // 4] = Q_TOOL + 1e-9 * RNG.normal(size=(n // 4, 4))  # near the tool's desired pose
    q[n // 4: n // 4 + 3] = Q_TOOL  # exactly at it (quat2Vel's small-axis branch)
    return q


def test_mat2quat_matches_mju_mat2quat():
    q = _quats(4000)
    mats = np.zeros((len(q), 9))
    for i, qi in enumerate(q):
        mujoco.mju_quat2Mat(mats[i], qi / np.linalg.norm(qi))
    ref = np.zeros((len(q), 4))
    for i in range(len(q)):
        mujoco.mju_mat2Quat(ref[i], mats[i])
    assert np.array_equal(mb.mat2quat(mats), ref)


def test_sub_quat_and_rot_vec_quat_match_mju():
    qb = _quats(3000)
    qb /= np.linalg.norm(qb, axis=1, keepdims=True)
    ref_sub = np.zeros((len(qb), 3))
    for i in range(len(qb)):
        mujoco.mju_subQuat(ref_sub[i], Q_TOOL, qb[i])
    got_sub = mb.sub_quat(Q_TOOL, qb)
    assert np.array_equal(got_sub, ref_sub)
    vec = RNG.normal(size=(len(qb), 3))
    vec[:5] = 0.0
    qb[5:8] = (1.0, 0.0, 0.0, 0.0)
    ref_rot = np.zeros_like(vec)
    for i in range(len(qb)):
        mujoco.mju_rotVecQuat(ref_rot[i], vec[i], qb[i])
    assert np.array_equal(mb.rot_vec_quat(vec, qb), ref_rot)


@pytest.mark.parametrize("n", range(0, 10))
def test_dot_matches_mju_dot(n):
    a, b = RNG.normal(size=(200, n)), RNG.normal(size=(200, n))
    ref = np.array([mujoco.mju_dot(a[i].copy(), b[i].copy()) if n else 0.0 for i in range(200)])
    assert np.array_equal(mb.dot(a, b, n), ref)


def test_chol_solve_matches_mju_chol():
    n = 2000
    jac = RNG.normal(size=(n, 6, 7))
    a = np.matmul(jac, jac.transpose(0, 2, 1)) + 1e-6 * np.eye(6)
    rhs = RNG.normal(size=(n, 6))
    ref = np.zeros((n, 6))
    for i in range(n):
        f = a[i].copy()
        mujoco.mju_cholFactor(f, 0.0)
        mujoco.mju_cholSolve(ref[i], f, rhs[i])
    assert np.array_equal(mb.chol_solve(a.copy(), rhs), ref)
    # and it solves the system (a check that does not share MuJoCo's order)
    np.testing.assert_allclose(np.matmul(a, ref[:, :, None])[:, :, 0], rhs, rtol=0, atol=1e-6)


def test_mass_matrix_and_object_velocity_match_mujoco():
    m = load_model()
    d = mujoco.MjData(m)
    site = m.site("tool_tip").id
    body = m.site_bodyid[site]
    mm = mb.MassMatrix(m)
    jac = mb.SiteJacobian(m, site)
    cdofs, ref_jac = [], []
    n = 300
    Ms, vecs, ref_mul, cvel, pts, com, ref_vel = [], RNG.normal(size=(n, 7)), np.zeros((n, 7)), [], [], [], []
    for i in range(n):
        d.qpos[:] = RNG.uniform(-1.5, 1.5, 7)
        d.qvel[:] = RNG.normal(size=7)
        mujoco.mj_forward(m, d)
        Ms.append(d.M.copy())
        mujoco.mj_mulM(m, d, ref_mul[i], vecs[i])
        v = np.zeros(6)
        mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_SITE, site, v, 0)
        ref_vel.append(v)
        cvel.append(d.cvel[body].copy())
        jp, jr = np.zeros((3, 7)), np.zeros((3, 7))
        mujoco.mj_jacSite(m, d, jp, jr, site)
        ref_jac.append((jp, jr))
        cdofs.append((d.cdof.copy(), d.subtree_com.copy()))
        pts.append(d.site_xpos[site].copy())
        com.append(d.subtree_com[m.body_rootid[body]].copy())
    assert np.array_equal(mm.mul(np.array(Ms), vecs), ref_mul)
    jp, jr = jac(np.array([c for c, _ in cdofs]), np.array([s for _, s in cdofs]), np.array(pts))
    assert np.array_equal(jp, np.array([p for p, _ in ref_jac])) and np.array_equal(jr, np.array([r for _, r in ref_jac]))
    assert np.array_equal(mb.object_velocity(np.array(cvel), np.array(pts), np.array(com)), np.array(ref_vel))
