"""Gymnasium conventions, after gymnasium/tests/envs/test_envs.py and dm_control's domains_test.py."""

import pickle

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env

from fti_env import observation


def test_gymnasium_check_env():
    env = gym.make("FTI/ForceTracking-v0", scenario="paper/fig6")
    check_env(env.unwrapped, skip_render_check=True)


def test_sb3_check_env():
    env = gym.make("FTI/ForceTracking-v0", scenario="random/train")
    sb3_check_env(env.unwrapped, warn=True)


def _rollout(env, seed, n=400):
    obs, _ = env.reset(seed=seed)
    out = [obs]
    rng = np.random.default_rng(123)
    for _ in range(n):
        obs, r, term, trunc, info = env.step(rng.uniform(-0.05, 0.1, size=1).astype(np.float32))
        out.append(np.concatenate([obs, [r, info["f_true_n"]]]))
        if term or trunc:
            break
    return out, env.unwrapped.scenario


def test_determinism_two_envs_same_seed():
    a, sa = _rollout(gym.make("FTI/ForceTracking-v0", scenario="random/train"), seed=7)
    b, sb = _rollout(gym.make("FTI/ForceTracking-v0", scenario="random/train"), seed=7)
    assert sa == sb
    assert len(a) == len(b)
    for x, y in zip(a, b):
        np.testing.assert_array_equal(x, y)
    c, sc = _rollout(gym.make("FTI/ForceTracking-v0", scenario="random/train"), seed=8)
    assert sc != sa  # another seed draws another scenario


def test_noisy_sensor_is_seeded():
    cfg = {"name": "noisy", "wall": {"x_e_m": 0.4, "stiffness": {"kind": "constant", "k_e_n_per_m": 1e4}},
           "force": {"kind": "constant", "f_d_n": 50}, "x_d_m": 0.42, "sensor": {"noise_std_n": 1.0}}
    runs = [_rollout(gym.make("FTI/ForceTracking-v0", scenario=cfg), seed=s, n=50)[0] for s in (1, 1, 2)]
    np.testing.assert_array_equal(runs[0][-1], runs[1][-1])
    assert not np.array_equal(runs[0][-1], runs[2][-1])


def test_pickle_roundtrip_continues_identically():
    env = gym.make("FTI/ForceTracking-v0", scenario="paper/fig8").unwrapped
    env.reset(seed=3)
    clone = pickle.loads(pickle.dumps(env))  # EzPickle: rebuilt from the constructor arguments
    clone.reset(seed=3)
    env.reset(seed=3)
    for _ in range(100):
        o1, r1, *_ = env.step(np.array([0.05], np.float32))
        o2, r2, *_ = clone.step(np.array([0.05], np.float32))
        np.testing.assert_array_equal(o1, o2)
        assert r1 == r2


def test_reward_is_sum_of_info_terms_and_obs_finite_and_unshared():
    env = gym.make("FTI/ForceTracking-v0", scenario="paper/fig10")
    obs, _ = env.reset(seed=0)
    prev = obs
    for k in range(300):
        obs, r, term, trunc, info = env.step(np.array([np.sin(k / 20) * 0.1], np.float32))
        assert r == pytest.approx(info["reward_force"] + info["reward_smooth"] + info["reward_terminal"])
        assert np.all(np.isfinite(obs)) and obs.dtype == np.float32 and obs.shape == (observation.SIZE,)
        assert not np.shares_memory(obs, prev)
        assert "k_e_n_per_m" in info and "penetration_m" in info
        prev = obs


def test_truncates_at_scenario_duration(fig6_dict):
    env = gym.make("FTI/ForceTracking-v0", scenario={**fig6_dict, "duration_s": 1.5})
    env.reset(seed=0)
    n = env.unwrapped.scenario.n_control_steps
    assert n == 750
    for k in range(1, n + 1):
        _, _, term, trunc, info = env.step(np.array([0.08], np.float32))  # x_c = 0.404 m
        if term:
            pytest.fail(f"terminated early: {info}")
        assert trunc == (k == n)


def test_paper_gains_hit_the_safety_limit_without_nan():
    """The paper's continuous-time gains sampled at 500 Hz bang the tool between the action limits."""
    from baselines.registry import make_controller

    env = gym.make("FTI/ForceTracking-v0", scenario="paper/fig6")
    obs, _ = env.reset(seed=0)
    ctrl = make_controller("lee_buss:paper")
    ctrl.reset(env.unwrapped.dt, env.unwrapped.x_dc_scale_m)
    for _ in range(5000):
        obs, r, term, trunc, info = env.step(ctrl.act(obs))
        assert np.all(np.isfinite(obs))
        if term:
            break
    assert term and info["termination_reason"] == "safety_limit" and info["t_s"] < 0.5
    assert info["reward_terminal"] == -100.0
    with pytest.raises(RuntimeError, match="reset"):
        env.unwrapped.step(np.array([0.0], np.float32))


def test_non_finite_state_ends_as_diverged_with_finite_obs():
    env = gym.make("FTI/ForceTracking-v0", scenario="paper/fig6").unwrapped
    obs0, _ = env.reset(seed=0)
    env.data.qvel[2] = np.nan
    obs, r, term, trunc, info = env.step(np.array([0.0], np.float32))
    assert term and info["termination_reason"] == "diverged"
    assert np.all(np.isfinite(obs)) and np.isfinite(r)


def test_contact_loss_terminates():
    cfg = {"name": "retreat", "wall": {"x_e_m": 0.4, "stiffness": {"kind": "constant", "k_e_n_per_m": 1e4}},
           "force": {"kind": "constant", "f_d_n": 50}, "x_d_m": 0.42, "contact_loss_limit_s": 0.2}
    env = gym.make("FTI/ForceTracking-v0", scenario=cfg)
    env.reset(seed=0)
    reason = None
    for k in range(1000):
        a = 0.05 if k < 100 else 0.25  # press (x_c = 0.41), then back off to x_c = 0.37
        _, _, term, _, info = env.step(np.array([a], np.float32))
        if term:
            reason = info["termination_reason"]
            break
    assert reason == "contact_lost"
    assert 0.2 < info["t_s"] - 0.2 < 0.6  # 100 steps pressing, a short retreat, then 0.2 s without contact


def test_out_of_range_action_is_clipped():
    env = gym.make("FTI/ForceTracking-v0", scenario="paper/fig6").unwrapped
    env.reset(seed=0)
    _, _, _, _, info = env.step(np.array([3.0], np.float32))
    assert info["action_clipped"] and info["x_dc_m"] == pytest.approx(env.x_dc_scale_m)


def test_render_rgb_array_not_blank():
    env = gym.make("FTI/ForceTracking-v0", scenario="paper/fig6", render_mode="rgb_array", width=320, height=240)
    env.reset(seed=0)
    try:
        frame = env.render()
    except Exception as exc:  # no GL context on this machine
        pytest.skip(f"no OpenGL for MuJoCo rendering (set MUJOCO_GL=egl and install libegl1): {exc}")
    assert frame.shape == (240, 320, 3) and frame.dtype == np.uint8
    assert frame.std() > 10  # not a blank image
    env.close()


@pytest.mark.parametrize("action, match", [
    ([True], r"action: expected real numbers"),
    (np.array([True]), r"action: expected real numbers"),
    (["0.1"], r"action: expected real numbers"),
    ("0.1", r"action: expected real numbers"),
    (np.array([0.1 + 0.2j]), r"action: expected real numbers"),
    ([None], r"action: expected real numbers"),
    (0.1, r"action: expected shape \(1,\), got \(\)"),
    (np.array([[0.1]]), r"action: expected shape \(1,\), got \(1, 1\)"),
])
def test_actions_must_be_real_numbers_of_shape_one(action, match):
    env = gym.make("FTI/ForceTracking-v0", scenario="paper/fig6").unwrapped
    env.reset(seed=0)
    with pytest.raises(ValueError, match=match):
        env.step(action)
    env.step([0])  # an int list is a real number of the right shape


def test_step_before_reset_and_after_the_end_is_a_clear_error(fig6_dict):
    env = gym.make("FTI/ForceTracking-v0", scenario={**fig6_dict, "duration_s": 0.1}).unwrapped
    with pytest.raises(RuntimeError, match=r"step\(\) called before reset\(\)"):
        env.step(np.array([0.0], np.float32))
    env.reset(seed=0)
    for _ in range(50):
        *_, trunc, info = env.step(np.array([0.0], np.float32))
    assert trunc and info["t_s"] == pytest.approx(0.1)
    with pytest.raises(RuntimeError, match=r"after the episode ended \(truncated at duration_s = 0\.1 s\)"):
        env.step(np.array([0.0], np.float32))
    env.reset(seed=0)
    env.step(np.array([0.0], np.float32))  # a reset opens a new episode


def test_deepcopy_of_a_running_env_continues_identically():
    """A stiffness switch, a moving indent and a noisy sensor: physics, wall, filters and RNG all copy."""
    import copy

    cfg = {"name": "copy", "wall": {"x_e_m": 0.4, "profile": {"kind": "indent", "depth_m": 0.003},
                                     "stiffness": {"kind": "piecewise", "k_e_n_per_m": [2e4, 1e4],
                                                   "switch_times_s": [1.0]}},
           "force": {"kind": "constant", "f_d_n": 30}, "x_d_m": 0.405, "duration_s": 2.0,
           "motion": {"length_m": 0.4, "start_s": 0.1, "end_s": 1.9, "z_start_m": 0.3},
           "sensor": {"noise_std_n": 0.5, "lowpass_hz": 200.0}}
    env = gym.make("FTI/ForceTracking-v0", scenario=cfg)
    env.reset(seed=4)
    rng = np.random.default_rng(0)
    for _ in range(300):
        env.step(rng.uniform(-0.01, 0.01, size=1).astype(np.float32))
    clone = copy.deepcopy(env)
    assert clone.unwrapped.data is not env.unwrapped.data and clone.unwrapped.model is not env.unwrapped.model
    for _ in range(500):  # across the switch at 1 s
        a = rng.uniform(-0.01, 0.01, size=1).astype(np.float32)
        o1, r1, t1, tr1, i1 = env.step(a)
        o2, r2, t2, tr2, i2 = clone.step(a)
        np.testing.assert_array_equal(o1, o2)
        assert (r1, t1, tr1) == (r2, t2, tr2) and i1 == i2
        assert not t1
    assert i1["f_measured_n"] != i1["f_true_n"]  # the noise was drawn from the copied RNG


@pytest.mark.parametrize("gains, match", [
    ({"k_x_per_s": 0.0}, r"inner_loop\.k_x_per_s: must be > 0, got 0"),
    ({"k_v_per_s": 5000.0}, r"inner_loop\.k_v_per_s: must be <= 1000, got 5000"),
    ({"damping": -1.0}, r"inner_loop\.damping: must be > 0"),
    ({"k_x": 60.0}, r"inner_loop: unknown key\(s\) \['k_x'\]"),
])
def test_bad_inner_loop_gains(gains, match):
    with pytest.raises(ValueError, match=match):
        gym.make("FTI/ForceTracking-v0", scenario="paper/fig6", inner_loop=gains)


def test_inner_loop_must_be_stable_at_the_control_rate(fig6_dict):
    """K_v = 900 1/s is fine at 500 Hz; at 100 Hz the sampled loop's map (by hand for K_x -> 0 it is
    |1 - K_v T| = 8 > 1) is unstable, and reset refuses it."""
    env = gym.make("FTI/ForceTracking-v0", scenario={**fig6_dict, "control_hz": 100, "physics_hz": 2000},
                   inner_loop={"k_v_per_s": 900.0}).unwrapped
    with pytest.raises(ValueError, match=r"inner_loop: k_x_per_s = 60 and k_v_per_s = 900 1/s at the control "
                                         r"period 0\.01 s give .* spectral radius .* not below the bound 1"):
        env.reset(seed=0)
