"""FTI/ForceTracking-v1: crashing never pays, the normalised observation, render_fps from dt."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from baselines.registry import make_controller
from conftest import scenario_dict
from fti_env import observation


@pytest.mark.parametrize("normalize_obs", [False, True])
def test_gymnasium_check_env(normalize_obs):
    env = gym.make("FTI/ForceTracking-v1", scenario="paper/fig6", normalize_obs=normalize_obs)
    check_env(env.unwrapped, skip_render_check=True)


def _episode(env, policy, seed=0):
    obs, _ = env.reset(seed=seed)
    total, info = 0.0, {}
    while True:
        obs, r, term, trunc, info = env.step(policy(obs))
        total += r
        if term or trunc:
            return total, info


def test_crashing_scores_below_holding_still_and_below_a_good_law():
    env = gym.make("FTI/ForceTracking-v1", scenario="paper/fig6")
    u = env.unwrapped
    sc = u.scenario
    crash, info = _episode(env, lambda o: np.array([-1.0], np.float32))  # x_c = x_d + 0.2 m: into the wall
    assert info["termination_reason"] == "safety_limit"
    k = round(info["t_s"] / u.dt)
    # by hand: a penalty of 1 plus (N - k) steps of the worst reward, 2 (force) + 4 * 1 (smoothness)
    assert info["reward_terminal"] == pytest.approx(-(1.0 + (sc.n_control_steps - k) * 6.0))
    a_still = np.array([0.0], np.float32)  # hold x_c = x_d: pressed, far from f_d, never safe-limited
    still, info_still = _episode(env, lambda o: a_still)
    assert "termination_reason" not in info_still
    law = make_controller("lee_buss:tuned")
    law.reset(u.dt, u.x_dc_scale_m)
    good, info_good = _episode(env, law.act)
    assert "termination_reason" not in info_good
    assert crash < still < good
    # v0's penalty of 100 paid the crash: it beat holding still there
    v0 = gym.make("FTI/ForceTracking-v0", scenario="paper/fig6")
    assert _episode(v0, lambda o: np.array([-1.0], np.float32))[0] > _episode(v0, lambda o: a_still)[0]


def test_terminating_never_returns_more_than_carrying_on(fig6_dict):
    """From the state where a crash policy terminates, the penalty is at least what any continuation
    could lose: compare with the return of the same actions up to one step earlier and a hold-still rest."""
    env = gym.make("FTI/ForceTracking-v1", scenario={**fig6_dict, "duration_s": 2.0})
    u = env.unwrapped
    for smooth_weight in (0.0, 1.0):
        u.smooth_weight = smooth_weight
        ret, info = _episode(env, lambda o: np.array([-0.4], np.float32))
        k = round(info["t_s"] / u.dt)
        per_step = 2.0 + 4.0 * smooth_weight
        assert info["reward_terminal"] <= -(u.scenario.n_control_steps - k) * per_step
        assert ret < -(u.scenario.n_control_steps - k) * per_step


def test_normalised_observation_is_v0s_scaled_by_the_documented_table():
    v0 = gym.make("FTI/ForceTracking-v0", scenario="paper/fig8")
    v1 = gym.make("FTI/ForceTracking-v1", scenario="paper/fig8", normalize_obs=True)
    o0, _ = v0.reset(seed=0)
    o1, _ = v1.reset(seed=0)
    for _ in range(200):
        np.testing.assert_allclose(o1, observation.normalize(o0), rtol=1e-6, atol=1e-6)
        o0, *_ = v0.step(np.array([0.05], np.float32))
        o1, *_ = v1.step(np.array([0.05], np.float32))
    by_hand = dict(zip(observation.FIELDS, [50.0, 50.0, 0.0, 200.0, 0.41, 0.01, 0.2, 0.1, 0.42, 0.04, 0.5]))
    norm = observation.as_dict(observation.normalize(np.array([by_hand[f] for f in observation.FIELDS])))
    expected = {"f_n": 0.5, "f_d_n": 0.5, "e_f_n": 0.0, "de_f_dt_n_per_s": 0.2, "x_m": 1.0, "xdot_m_per_s": 0.1,
                "s_m": 0.5, "sdot_m_per_s": 0.5, "x_d_m": 2.0, "x_dc_m": 0.2, "phase": 0.5}
    assert norm == pytest.approx(expected, abs=1e-5)
    with pytest.raises(ValueError, match="normalize_obs"):
        gym.make("FTI/ForceTracking-v1", scenario="paper/fig6", normalize_obs="yes")


@pytest.mark.parametrize("control_hz", [250, 500, 1000])
def test_render_fps_is_the_control_rate(control_hz):
    cfg = scenario_dict("paper/fig6", control_hz=control_hz, physics_hz=4000)
    env = gym.make("FTI/ForceTracking-v1", scenario=cfg, render_mode="rgb_array")
    assert env.metadata["render_fps"] == control_hz  # through the wrappers, as RecordVideo reads it
    assert env.unwrapped.metadata["render_fps"] * env.unwrapped.dt == pytest.approx(1.0)
