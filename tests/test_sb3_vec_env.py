"""agents.sb3_vec_env: SB3 on the vector env sees exactly what it sees on DummyVecEnv over the single envs."""

import gymnasium as gym
import numpy as np
import pytest
from stable_baselines3.common.vec_env import DummyVecEnv

import fti_env  # noqa: F401
from agents.sb3_vec_env import Sb3VecEnv, make_sb3_vec_env
from fti_env.validation import ConfigError
from fti_env.vector_env import ForceTrackingVectorEnv

SHORT = {"name": "short", "wall": {"x_e_m": 0.4, "stiffness": {"kind": "constant", "k_e_n_per_m": 1.0e4}},
         "force": {"kind": "constant", "f_d_n": 30.0}, "x_d_m": 0.41, "duration_s": 0.2,
         "motion": {"length_m": 0.02, "start_s": 0.02, "end_s": 0.18},
         "sensor": {"noise_std_n": 0.5, "lowpass_hz": 200.0}}


def test_adapter_equals_dummy_vec_env_across_resets():
    n = 3
    ours = make_sb3_vec_env("FTI/ForceTracking-v0", n_envs=n, seed=4, env_kwargs={"scenario": SHORT})
    ref = DummyVecEnv([lambda: gym.make("FTI/ForceTracking-v0", scenario=SHORT) for _ in range(n)])
    ref.seed(4)
    assert np.array_equal(ours.reset(), ref.reset())
    rng = np.random.default_rng(1)
    ends = 0
    for _ in range(230):  # 100 control steps per episode: two resets of each sub-env
        a = rng.uniform(-0.2, 0.3, size=(n, 1)).astype(np.float32)
        o1, r1, d1, i1 = ours.step(a)
        o2, r2, d2, i2 = ref.step(a)
        assert np.array_equal(o1, o2) and np.array_equal(r1, r2) and r1.dtype == r2.dtype
        assert np.array_equal(d1, d2)
        ends += int(d1.sum())
        for a_info, b_info in zip(i1, i2):
            assert a_info.keys() == b_info.keys()
            for key, value in b_info.items():
                assert np.array_equal(a_info[key], value), key
    assert ends == 2 * n


def test_bad_input():
    with pytest.raises(ConfigError, match="n_envs"):
        make_sb3_vec_env("FTI/ForceTracking-v0", n_envs=0)
    gym.register("FTI/NoVectorTest-v0", entry_point="fti_env.force_tracking_v0:ForceTrackingEnv")
    with pytest.raises(ConfigError, match="vector_entry_point"):
        make_sb3_vec_env("FTI/NoVectorTest-v0", n_envs=2)
    same_step = gym.make_vec("FTI/ForceTracking-v0", num_envs=2, vectorization_mode="sync",
                             vector_kwargs={"autoreset_mode": gym.vector.AutoresetMode.SAME_STEP}, scenario=SHORT)
    with pytest.raises(ConfigError, match="next-step"):
        Sb3VecEnv(same_step)
    assert isinstance(Sb3VecEnv(ForceTrackingVectorEnv(2, scenario=SHORT)).get_attr("render_mode"), list)
