"""The sample kernel reads what the bindings gave: MuJoCo's mj_objectVelocity and Python's own sum."""

import mujoco
import numpy as np

from fti_env import sample_kernel as sk
from fti_env.arm import load_model


def _states(m, n, rng):
    """Random joint angles and speeds (some huge, some zero, some non-finite) after mj_forward."""
    d = mujoco.MjData(m)
    for i in range(n):
        d.qpos[:] = rng.uniform(-2.5, 2.5, m.nq)
        scale = rng.choice([0.0, 1e-6, 1.0, 30.0, 1e3])
        d.qvel[:] = rng.normal(size=m.nv) * scale
        if i % 97 == 0:
            d.qvel[rng.integers(m.nv)] = rng.choice([np.nan, np.inf, -np.inf, -0.0])
        mujoco.mj_forward(m, d)
        yield d


def test_kernel_equals_mj_object_velocity_and_the_python_sum_bit_for_bit():
    m = load_model()
    site = m.site("tool_tip").id
    rng = np.random.default_rng(7)
    d0 = mujoco.MjData(m)
    out = np.zeros(sk.N_OUT)
    vel6 = np.zeros(6)
    n = 0
    for d in _states(m, 2000, rng):
        if d is not d0:
            table, d0 = sk.make_table(m, d, site, out), d
        sk.sample(table)
        mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_SITE, site, vel6, 0)
        q = d.qvel.tolist()
        s = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3] + q[4] * q[4] + q[5] * q[5] + q[6] * q[6]
        want = np.array([s, d.site_xpos[site, 0], d.site_xpos[site, 2], vel6[3], vel6[5]])
        assert out.tobytes() == want.tobytes(), (out, want)
        n += 1
    assert n == 2000


def test_table_refuses_a_wrong_output_array():
    m = load_model()
    d = mujoco.MjData(m)
    for bad in (np.zeros(4), np.zeros(sk.N_OUT, np.float32), np.zeros((sk.N_OUT, 2))[:, 0]):
        try:
            sk.make_table(m, d, 0, bad)
        except ValueError as exc:
            assert "out" in str(exc)
        else:
            raise AssertionError(f"accepted {bad!r}")
