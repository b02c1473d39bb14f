"""The single env's per-step shortcuts decide as the computations they replace."""

import numpy as np

from fti_env.force_tracking_v0 import MAX_JOINT_SPEED_RAD_S, _speed2_below_limit


def test_speed_check_decides_as_np_dot_at_and_near_the_limit():
    rng = np.random.default_rng(0)
    limit = MAX_JOINT_SPEED_RAD_S**2
    qvels = []
    for _ in range(20000):
        q = rng.normal(size=7)
        q *= MAX_JOINT_SPEED_RAD_S / np.linalg.norm(q) * (1.0 + rng.choice([0.0, 1e-16, -1e-16, 1e-13, 1e-9, 0.3, -0.3]))
        qvels.append(q)
    qvels += [np.full(7, np.nan), np.full(7, np.inf), np.zeros(7), np.array([50.0, 0, 0, 0, 0, 0, 0])]
    near = 0
    for q in qvels:
        a, b, c, d, e, f, g = q.tolist()
        s = a * a + b * b + c * c + d * d + e * e + f * f + g * g  # the sample kernel's sum (tests/test_sample_kernel.py)
        assert _speed2_below_limit(s, q) == bool(np.dot(q, q) < limit), q
        near += abs(float(np.dot(q, q)) - limit) < 1e-9
    assert near > 1000  # the fallback ran
