"""FTI/Residual-v1 (agents/residual_v1.py): the action map, a hand-computed boost command and hand-over,
the boost disabled equal to the Seraji & Colbaugh law run by fti.rollout on the plain env (bit for bit),
the reward against the score's own normaliser, the failure floor, input validation."""

import math

import gymnasium as gym
import numpy as np
import pytest

import fti_env  # noqa: F401
from agents.policy_controller import PolicyController
from agents.residual_v1 import BoostSchedule, ResidualV1Env, boost_parameters
from baselines.registry import make_controller
from fti.rollout import run_episode
from fti.score import reference_rms_n
from fti_env.observation import IDX
from fti_env.scenario_catalog import load_scenario
from fti_env.validation import ConfigError

SCENARIO = "random/test"  # a family: one fixed draw below
SEED = 7


def scenario():
    from fti_env.scenario_family import ScenarioFamily

    src = load_scenario(SCENARIO)
    return src.sample(np.random.default_rng(3)) if isinstance(src, ScenarioFamily) else src


def recording_env(sc, **kwargs):
    """Residual-v1 whose inner env is reset with SEED and whose every inner step's info is recorded."""
    env = ResidualV1Env(scenario=sc, **kwargs)
    infos = []
    reset, step = env.inner.reset, env.inner.step

    def reset_fixed(seed=None, options=None):
        obs, info = reset(seed=SEED, options=options)
        infos.append(info)
        return obs, info

    def step_rec(action):
        out = step(action)
        infos.append({**out[4], "action": float(np.asarray(action).reshape(-1)[0])})
        return out

    env.inner.reset, env.inner.step = reset_fixed, step_rec
    return env, infos


def play(env, action):
    env.reset(seed=0)
    total, n = 0.0, 0
    while True:
        _, r, term, trunc, info = env.step(np.asarray(action, dtype=np.float32))
        total, n = total + r, n + 1
        if term or trunc:
            return total, n, info


def test_action_map():
    for a, (b_want, phi_want) in [([0, 0], (3.0, 0.6)), ([-1, -1], (1.0, 0.3)), ([1, 1], (5.0, 0.9)),
                                  ([0.5, -0.5], (4.0, 0.45)), ([0, -1 / 3], (3.0, 0.5)), ([7, -9], (5.0, 0.3))]:
        b, phi = boost_parameters(a)
        assert math.isclose(b, b_want, rel_tol=1e-12) and math.isclose(phi, phi_want, rel_tol=1e-12), a
    with pytest.raises(ValueError):
        boost_parameters([0.0])


def test_boost_disabled_is_the_law_bit_for_bit():
    sc = scenario()
    plain = gym.make("FTI/ForceTracking-v0", scenario=sc)
    ref = run_episode(plain, make_controller("seraji_colbaugh:tuned"), seed=SEED, scenario=sc)
    env, infos = recording_env(sc, boost=False)
    total, n, _ = play(env, [0.7, -0.2])  # the action is ignored: no boost, one decision
    assert n == 1
    f = np.array([i["f_true_n"] for i in infos])
    assert np.array_equal(f, ref.signals["f_true_n"])
    assert np.array_equal(np.array([i["f_d_n"] for i in infos]), ref.signals["f_d_n"])
    # the return is -(N + 1) nRMSE^2 with the score's own normaliser (fti.score)
    expected = -np.sum((ref.signals["f_d_n"] - ref.signals["f_true_n"]) ** 2) / reference_rms_n(sc) ** 2
    assert math.isclose(total, expected, rel_tol=1e-12)


def test_fixed_action_hand_computed_boost_and_hand_over():
    sc = scenario()
    env, infos = recording_env(sc, horizon_s=0.3)
    env.reset(seed=0)
    obs0 = env._obs
    law = make_controller("seraji_colbaugh:tuned")
    k_e0 = law.gains.k_e0_n_per_m  # the first step: f(0) ~ 0 < f_contact, no estimator update
    assert obs0[IDX["f_n"]] < law.gains.f_contact_n
    env.step(np.array([0.5, -0.5], dtype=np.float32))  # B = 4, phi = 0.45
    x_c = float(obs0[IDX["x_m"]]) + 4.0 * float(obs0[IDX["f_d_n"]]) / k_e0
    x_dc = float(obs0[IDX["x_d_m"]]) - x_c
    assert math.isclose(infos[1]["action"], np.float32(max(-1.0, x_dc / env.inner.x_dc_scale_m)), rel_tol=1e-6)
    # keep deciding the same: the boost ends at the first measured f >= 0.45 f_d, then it is the law's x_dc
    sched = env.schedule
    shadow = make_controller("seraji_colbaugh:tuned")  # the law run alongside on the same observations
    shadow.reset(env.inner.dt, env.inner.x_dc_scale_m)
    shadow.act(obs0)
    decisions = 1
    while sched.deciding:
        decisions += 1
        obs, j = env._obs, len(infos)  # infos[j]: the inner step this decision's first control step makes
        _, _, end, _, _ = env.step(np.array([0.5, -0.5], dtype=np.float32))
        a_law = shadow.act(obs)
        handed_over = not sched.deciding
        f, f_d = float(obs[IDX["f_n"]]), float(obs[IDX["f_d_n"]])
        if handed_over:
            assert f >= 0.45 * f_d
            assert infos[j]["action"] == a_law[0]  # the law's own action, from its own (uninterrupted) state
            assert end  # the rest (to the horizon) ran inside this step
        else:
            assert f < 0.45 * f_d
            assert infos[j]["action"] != a_law[0]
            assert math.isclose(sched.x_dc, float(obs[IDX["x_d_m"]]) - (sched.base.x0[0] + 4.0 * f_d / shadow.k_e_hat[0]),
                                rel_tol=1e-12)
            assert sched.base.k_e_hat[0] == shadow.k_e_hat[0]  # the law's estimator ran through the boost
    assert 1 < decisions <= 50  # one per control step while the boost is on (max_boost_s 0.1 s at 500 Hz)


def test_policy_controller_plays_what_the_env_trains_on():
    class Constant:
        def predict(self, obs, deterministic=True):
            return np.array([0.2, -0.4], dtype=np.float32), None

    sc = scenario()
    env, infos = recording_env(sc)
    play(env, [0.2, -0.4])
    ctrl = PolicyController(Constant(), None, BoostSchedule(), "const")
    tr = run_episode(gym.make("FTI/ForceTracking-v0", scenario=sc), ctrl, seed=SEED, scenario=sc)
    assert np.array_equal(np.array([i["f_true_n"] for i in infos]), tr.signals["f_true_n"])


def test_failure_scores_the_floor():
    sc = scenario()
    env, _ = recording_env(sc, horizon_s=0.2)
    step = env.inner.step
    count = [0]

    def failing(action):
        obs, r, term, trunc, info = step(action)
        count[0] += 1
        return obs, r, count[0] >= 3, trunc, info

    env.inner.step = failing
    total, n, info = play(env, [0.0, 0.0])
    assert count[0] == 3 and n == 3
    assert math.isclose(total, -(100 + 1) * 4.0, rel_tol=1e-12)  # 0.2 s at 500 Hz: score -100 is nRMSE 2
    assert info["reward_terminal"] < 0


def test_validation():
    with pytest.raises(ConfigError, match="base"):
        BoostSchedule(base="lee_buss:tuned")
    with pytest.raises(ConfigError, match="boost"):
        BoostSchedule(boost="yes")
    with pytest.raises(ConfigError, match="max_boost_s"):
        BoostSchedule(max_boost_s=0.0)
    with pytest.raises(ConfigError, match="horizon_s"):
        ResidualV1Env(scenario="paper/fig6", horizon_s=-1.0)
    env = ResidualV1Env(scenario="paper/fig6", horizon_s=0.05)
    env.reset(seed=0)
    with pytest.raises(ValueError, match="action"):
        env.step(np.array([np.nan, 0.0]))
