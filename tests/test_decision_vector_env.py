"""agents.decision_vector_env: each sub-env is the single decision env (GainTuning-v1, Residual-v0) with seed
s + i, bit for bit: features, rewards, flags and every info value, across next-step autoreset."""

import gymnasium as gym
import numpy as np
import pytest

import agents  # noqa: F401  (registers the ids)
from conftest import making
from fti_env.validation import ConfigError

def _short_family():
    """random/train's family (its own ranges, whatever its schema) with 0.3 s episodes."""
    from fti_env.config_files import read_yaml
    from fti_env.scenario_catalog import SCENARIO_DIR

    cfg = read_yaml(SCENARIO_DIR / "random" / "train.yaml")
    cfg["name"] = "short"
    cfg["base"] = {**cfg.get("base", {}), "duration_s": 0.3,
                   "motion": {"length_m": 0.05, "start_s": 0.02, "end_s": 0.28, "z_start_m": 0.3}}
    return cfg


SHORT_FAMILY = _short_family()


@pytest.mark.parametrize("env_id, kwargs", [
    ("FTI/GainTuning-v0", {"control_steps_per_decision": 10}),
    ("FTI/GainTuning-v1", {"control_steps_per_decision": 10}),
    ("FTI/GainTuning-v1", {"control_steps_per_decision": 7}),  # the last window of an episode is cut short
    ("FTI/Residual-v0", {}),  # seraji_colbaugh:tuned
    ("FTI/Residual-v0", {"base": "lee_buss:tuned", "control_steps_per_decision": 4}),
    ("FTI/Residual-v0", {"base": "admittance_pi:tuned"}),
])
def test_sub_envs_equal_single_decision_envs(env_id, kwargs):
    n, seed = 4, 9
    with making(env_id):
        venv = gym.make_vec(env_id, num_envs=n, vectorization_mode="vector_entry_point", scenario=SHORT_FAMILY,
                            **kwargs)
    with making(env_id):
        envs = [gym.make(env_id, scenario=SHORT_FAMILY, **kwargs).unwrapped for _ in range(n)]
    fv, iv = venv.reset(seed=seed)
    for i, e in enumerate(envs):
        f, info = e.reset(seed=seed + i)
        assert np.array_equal(f, fv[i])
        for key, value in info.items():
            assert iv[key][i] == value, key
    rng = np.random.default_rng(0)
    ended = [False] * n
    ends = 0
    for t in range(70):  # 15 decisions (GainTuning) / 30 (Residual) per episode: several autoresets
        a = rng.uniform(-1, 1, size=(n, *venv.single_action_space.shape)).astype(np.float32)
        fv, rv, tv, trv, iv = venv.step(a)
        for i, e in enumerate(envs):
            if ended[i]:
                f, info = e.reset()
                r, te, tr = 0.0, False, False
            else:
                f, r, te, tr, info = e.step(a[i])
            ended[i] = te or tr
            ends += ended[i]
            where = f"step {t}, sub-env {i}"
            assert np.array_equal(f, fv[i]), where
            assert r == rv[i] and (te, tr) == (bool(tv[i]), bool(trv[i])), where
            for key, value in info.items():
                assert iv[f"_{key}"][i], f"{where}: {key} unset"
                assert np.array_equal(iv[key][i], value), f"{where}: {key} {iv[key][i]} != {value}"
    assert ends >= n


def test_physics_threads_change_nothing():
    """nthread (fti train's fti.nthread) steps the plant on more threads; each sub-env's numbers stay the same."""
    out = []
    for nthread in (1, 2):
        venv = gym.make_vec("FTI/GainTuning-v1", num_envs=3, vectorization_mode="vector_entry_point",
                            scenario=SHORT_FAMILY, nthread=nthread)
        rows = [venv.reset(seed=4)[0]]
        rng = np.random.default_rng(1)
        for _ in range(20):
            f, r, te, tr, _ = venv.step(rng.uniform(-1, 1, size=(3, 3)).astype(np.float32))
            rows += [f, r, te, tr]
        out.append(rows)
    assert all(np.array_equal(a, b) for a, b in zip(*out))


def test_refused_before_any_work():
    with pytest.raises(ConfigError, match="randomize"):
        gym.make_vec("FTI/GainTuning-v1", num_envs=2, vectorization_mode="vector_entry_point",
                     randomize={"payload_kg": [0.0, 0.5]})
    with pytest.raises(ConfigError, match="num_envs"):
        gym.make_vec("FTI/GainTuning-v1", num_envs=0, vectorization_mode="vector_entry_point")
