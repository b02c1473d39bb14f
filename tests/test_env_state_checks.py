"""The decision envs and the vector envs check their inputs and state as the single env does
(``fti_env/force_tracking_v0.py``): ``step`` before ``reset`` or after the episode ended is a ``RuntimeError``;
an action that is not real finite numbers of the action's shape is a ``ValueError`` that names the field
and shows the value given, unrounded; pickling (EzPickle) rebuilds a fresh env that needs ``reset``."""

import copy
import pickle
import re

import gymnasium as gym
import numpy as np
import pytest

import fti  # noqa: F401  (registers every id)
from conftest import making, short_scenario

SCENARIO = short_scenario("paper/fig6", 0.3)  # 150 control steps: 15 GainTuning decisions
DECISION_IDS = ["FTI/GainTuning-v0", "FTI/GainTuning-v1", "FTI/Residual-v0", "FTI/Residual-v1"]
VECTOR_IDS = ["FTI/ForceTracking-v0", "FTI/ForceTracking-v1", "FTI/GainTuning-v0", "FTI/GainTuning-v1",
              "FTI/Residual-v0", "FTI/Residual-v1"]
N_ENVS = 2
BEFORE_RESET = r"step\(\) called before reset\(\); call reset\(\) first"


def _make(env_id):
    with making(env_id):  # the frozen ids are checked as well (Gymnasium says they are out of date)
        return gym.make(env_id, scenario=SCENARIO).unwrapped


def _make_vec(env_id):
    with making(env_id):
        return gym.make_vec(env_id, num_envs=N_ENVS, vectorization_mode="vector_entry_point",
                            scenario=SCENARIO).unwrapped


def _pickled(env):
    """``env`` through a pickle round trip."""
    return pickle.loads(pickle.dumps(env))


def _assert_same_steps(env_a, env_b, action, steps: int = 3):
    """Both envs return the same observation, reward and flags for ``steps`` steps of ``action``."""
    for _ in range(steps):
        out_a, out_b = env_a.step(action), env_b.step(action)
        for x, y in zip(out_a[:4], out_b[:4]):
            np.testing.assert_array_equal(x, y)


def _bad_actions(field: str, shape: tuple) -> list:
    """(action, pattern its ValueError must match) for an env whose action has ``shape``."""
    n = int(np.prod(shape))
    last = np.unravel_index(n - 1, shape)
    at = lambda idx: re.escape(str([int(idx[0])] if len(shape) == 1 else [tuple(map(int, idx))]))  # noqa: E731
    nan = np.zeros(shape)
    nan.flat[0] = np.nan
    inf = np.zeros(shape, np.float32)
    inf.flat[-1] = np.inf
    odd = np.full((1, *shape), 0.123456789012345)  # wrong shape, a value numpy's repr would round
    real = rf"{field}: expected real numbers \(float or int\), got "
    return [
        (np.ones(shape, bool), real + r"\[+True.* of dtype bool"),
        (np.ones(shape, bool).tolist(), real + r"\[+True.* of dtype bool"),
        (None, real + "None of dtype object"),
        (np.full(shape, None).tolist(), real + r"\[+None.* of dtype object"),
        (np.full(shape, "0.1").tolist(), real + r"\[+'0\.1'.* of dtype <U3"),
        (np.zeros(shape, complex), real + r"\[+0j.* of dtype complex128"),
        (nan, rf"{field}: must be finite, got \[nan\] at {at(np.unravel_index(0, shape))}"),
        (inf, rf"{field}: must be finite, got \[inf\] at {at(last)}"),
        (odd, rf"{field}: expected shape {re.escape(str(shape))}, got shape {re.escape(str(odd.shape))}: "
              r"\[+0\.123456789012345[,\]]"),
        (0.5, rf"{field}: expected shape {re.escape(str(shape))}, got shape \(\): 0\.5"),
    ]


# ---------------------------------------------------------------- the decision envs (single)
@pytest.mark.parametrize("env_id", DECISION_IDS)
def test_decision_env_step_before_reset_is_a_clear_error(env_id):
    env = _make(env_id)
    with pytest.raises(RuntimeError, match=BEFORE_RESET):
        env.step(np.zeros(env.action_space.shape, np.float32))


@pytest.mark.parametrize("env_id", DECISION_IDS)
@pytest.mark.parametrize("clone", [_pickled, copy.deepcopy], ids=["pickle", "deepcopy"])
def test_decision_env_copied_mid_episode_is_fresh_and_needs_reset(env_id, clone):
    env = _make(env_id)
    a = np.full(env.action_space.shape, 0.2, np.float32)
    env.reset(seed=3)
    env.step(a)
    copied = clone(env)
    assert type(copied) is type(env) and copied.action_space == env.action_space
    with pytest.raises(RuntimeError, match=BEFORE_RESET):
        copied.step(a)
    f1, _ = env.reset(seed=3)
    f2, _ = copied.reset(seed=3)  # rebuilt from the constructor's arguments: it plays what the original plays
    np.testing.assert_array_equal(f1, f2)
    _assert_same_steps(env, copied, a)


@pytest.mark.parametrize("env_id", DECISION_IDS)
def test_decision_env_pickle_round_trip_of_a_fresh_env(env_id):
    env = _make(env_id)
    copied = _pickled(env)
    assert copied.observation_space == env.observation_space and copied.scenario == env.scenario
    with pytest.raises(RuntimeError, match=BEFORE_RESET):
        copied.step(np.zeros(env.action_space.shape, np.float32))
    np.testing.assert_array_equal(env.reset(seed=1)[0], copied.reset(seed=1)[0])
    _assert_same_steps(env, copied, np.zeros(env.action_space.shape, np.float32))


@pytest.mark.parametrize("env_id", DECISION_IDS)
def test_decision_env_step_after_the_end_is_a_clear_error(env_id):
    env = _make(env_id)
    env.reset(seed=0)
    a = np.zeros(env.action_space.shape, np.float32)
    for _ in range(200):
        _, _, terminated, truncated, _ = env.step(a)
        if terminated or truncated:
            break
    assert terminated or truncated
    with pytest.raises(RuntimeError, match=r"step\(\) called after the episode ended \(.+\); call reset\(\) first"):
        env.step(a)
    env.reset(seed=0)
    env.step(a)  # a reset opens a new episode


def test_residual_v1_step_after_its_horizon_is_a_clear_error():
    """The reward's horizon ends the episode before the plant's: no step may follow it either."""
    env = gym.make("FTI/Residual-v1", scenario=SCENARIO, horizon_s=0.1).unwrapped
    env.reset(seed=0)
    a = np.zeros(env.action_space.shape, np.float32)
    for _ in range(200):
        *_, terminated, truncated, info = env.step(a)
        if terminated or truncated:
            break
    assert terminated and info["t_s"] == pytest.approx(0.1)
    with pytest.raises(RuntimeError, match=r"after the episode ended \(reached horizon_s = 0\.1 s\)"):
        env.step(a)


@pytest.mark.parametrize("env_id", DECISION_IDS)
def test_decision_env_bad_actions_are_refused_before_any_work(env_id):
    env, twin = _make(env_id), _make(env_id)
    env.reset(seed=2)
    twin.reset(seed=2)
    for action, pattern in _bad_actions("action", env.action_space.shape):
        with pytest.raises(ValueError, match=pattern):
            env.step(action)
    # nothing was decided or stepped by the refused actions: the env goes on as its twin
    _assert_same_steps(env, twin, np.full(env.action_space.shape, 0.1, np.float32))


@pytest.mark.parametrize("env_id", DECISION_IDS)
def test_decision_env_out_of_range_is_clipped_and_ints_are_numbers(env_id):
    env, twin = _make(env_id), _make(env_id)
    env.reset(seed=4)
    twin.reset(seed=4)
    shape = env.action_space.shape
    out, ref = env.step(np.full(shape, 5.0)), twin.step(np.ones(shape, np.float32))
    for x, y in zip(out[:4], ref[:4]):
        np.testing.assert_array_equal(x, y)
    out, ref = env.step(np.zeros(shape, np.int64)), twin.step(np.zeros(shape))
    for x, y in zip(out[:4], ref[:4]):
        np.testing.assert_array_equal(x, y)


# ---------------------------------------------------------------- the vector envs
@pytest.mark.parametrize("env_id", VECTOR_IDS)
def test_vector_env_step_before_reset_is_a_clear_error(env_id):
    venv = _make_vec(env_id)
    with pytest.raises(RuntimeError, match=BEFORE_RESET):
        venv.step(np.zeros(venv.action_space.shape, np.float32))


@pytest.mark.parametrize("env_id", VECTOR_IDS)
@pytest.mark.parametrize("clone", [_pickled, copy.deepcopy], ids=["pickle", "deepcopy"])
def test_vector_env_copied_mid_episode_is_fresh_and_needs_reset(env_id, clone):
    venv = _make_vec(env_id)
    a = np.full(venv.action_space.shape, 0.2, np.float32)
    venv.reset(seed=5)
    venv.step(a)
    copied = clone(venv)
    assert type(copied) is type(venv) and copied.num_envs == N_ENVS and copied.action_space == venv.action_space
    with pytest.raises(RuntimeError, match=BEFORE_RESET):
        copied.step(a)
    o1, _ = venv.reset(seed=5)
    o2, _ = copied.reset(seed=5)
    np.testing.assert_array_equal(o1, o2)
    _assert_same_steps(venv, copied, a)


def test_decision_vector_env_with_a_lambda_says_it_cannot_be_pickled():
    from agents.batched_schedules import BatchedGainSchedulerV1
    from agents.decision_vector_env import DecisionVectorEnv

    venv = DecisionVectorEnv(1, lambda n: BatchedGainSchedulerV1(n, 10), scenario=SCENARIO)
    with pytest.raises(TypeError, match=r"cannot pickle this DecisionVectorEnv: .*make_schedules .*lambda"):
        pickle.dumps(venv)


@pytest.mark.parametrize("env_id", VECTOR_IDS)
def test_vector_env_bad_actions_are_refused_before_any_work(env_id):
    venv, twin = _make_vec(env_id), _make_vec(env_id)
    venv.reset(seed=6)
    twin.reset(seed=6)
    shape = venv.action_space.shape
    cases = _bad_actions("actions", shape) + [
        (np.zeros(shape[1:]), rf"actions: expected shape {re.escape(str(shape))}, got shape "),  # one sub-env's
        (np.zeros((N_ENVS + 1, *shape[1:])), rf"actions: expected shape {re.escape(str(shape))}, got shape "),
        ([[0.0] * shape[1], [0.0] * (shape[1] + 1)], r"actions: expected real numbers \(float or int\) of shape"),
    ]
    for action, pattern in cases:
        with pytest.raises(ValueError, match=pattern):
            venv.step(action)
    _assert_same_steps(venv, twin, np.full(shape, 0.1, np.float32))


@pytest.mark.parametrize("env_id", ["FTI/ForceTracking-v0", "FTI/ForceTracking-v1"])
def test_vector_env_out_of_range_is_clipped(env_id):
    venv, twin = _make_vec(env_id), _make_vec(env_id)
    venv.reset(seed=7)
    twin.reset(seed=7)
    out = venv.step(np.array([[3.0], [-0.5]]))
    ref = twin.step(np.array([[1.0], [-0.5]], np.float32))
    for x, y in zip(out[:4], ref[:4]):
        np.testing.assert_array_equal(x, y)
    assert out[4]["action_clipped"].tolist() == [True, False]


def test_vector_env_step_some_on_an_ended_sub_env_is_a_clear_error():
    from fti_env.vector_env import ForceTrackingVectorEnv

    venv = ForceTrackingVectorEnv(N_ENVS, scenario=SCENARIO)
    venv.reset(seed=0)
    a = np.zeros((N_ENVS, 1), np.float32)
    both = np.ones(N_ENVS, bool)
    for _ in range(SCENARIO.n_control_steps):
        _, _, terminated, truncated, _ = venv.step_some(a, both)
    assert (terminated | truncated).all()
    with pytest.raises(RuntimeError, match=r"step_some\(\) called on sub-envs \[0, 1\] whose episode ended"):
        venv.step_some(a, both)
    venv.reset(options={"reset_mask": np.array([False, True])})
    venv.step_some(a, np.array([False, True]))  # the reset one steps again
    with pytest.raises(RuntimeError, match=r"sub-envs \[0\] whose episode ended"):
        venv.step_some(a, both)
