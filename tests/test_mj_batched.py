"""fti_env.mj_batched against MuJoCo's own C function, bit for bit, on random states."""

import mujoco
import numpy as np

from fti_env import mj_batched as mb
from fti_env.arm import load_model

RNG = np.random.default_rng(12)


def test_object_velocity_matches_mujoco():
    m = load_model()
    d = mujoco.MjData(m)
    site = m.site("tool_tip").id
    body = m.site_bodyid[site]
    n = 300
    cvel, pts, com, ref_vel = [], [], [], []
    for _ in range(n):
        d.qpos[:] = RNG.uniform(-1.5, 1.5, 7)
        d.qvel[:] = RNG.normal(size=7)
        mujoco.mj_forward(m, d)
        v = np.zeros(6)
        mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_SITE, site, v, 0)
        ref_vel.append(v)
        cvel.append(d.cvel[body].copy())
        pts.append(d.site_xpos[site].copy())
        com.append(d.subtree_com[m.body_rootid[body]].copy())
    assert np.array_equal(mb.object_velocity(np.array(cvel), np.array(pts), np.array(com)), np.array(ref_vel))
