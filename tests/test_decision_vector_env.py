"""agents.decision_vector_env: each sub-env is the single decision env (GainTuning-v1, Residual-v0) with seed
s + i, bit for bit: features, rewards, flags and every info value, across next-step autoreset."""

import gymnasium as gym
import numpy as np
import pytest

import agents  # noqa: F401  (registers the ids)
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
    ("FTI/Residual-v0", {}),  # seraji_colbaugh:tuned (batched)
    ("FTI/Residual-v0", {"base": "lee_buss:tuned", "control_steps_per_decision": 4}),  # batched
    ("FTI/Residual-v0", {"base": "admittance_pi:tuned"}),  # no batched form: one scalar schedule per sub-env
])
def test_sub_envs_equal_single_decision_envs(env_id, kwargs):
    n, seed = 4, 9
    venv = gym.make_vec(env_id, num_envs=n, vectorization_mode="vector_entry_point", scenario=SHORT_FAMILY,
                        **kwargs)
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


@pytest.mark.parametrize("spec", ["lee_buss:tuned", "seraji_colbaugh:tuned", "seraji_colbaugh:default"])
def test_batched_laws_equal_the_scalar_laws(spec):
    """baselines.batched_laws on the observations of N single envs each run by its scalar law: the same actions and
    trace values at every control step (the scalar law is the reference; sub-envs end at different steps)."""
    from baselines.batched_laws import batched_law
    from baselines.jung_hsia_bonitz import JungHsiaBonitz, JungHsiaBonitzGains
    from baselines.registry import make_controller

    n = 4
    envs = [gym.make("FTI/ForceTracking-v0", scenario=SHORT_FAMILY).unwrapped for _ in range(n)]
    laws = [make_controller(spec) for _ in range(n)]
    batched = batched_law(make_controller(spec), n)
    obs = np.stack([e.reset(seed=3 + i)[0] for i, e in enumerate(envs)])
    for law, e in zip(laws, envs):
        law.reset(e.dt, e.x_dc_scale_m)
    batched.reset(np.arange(n), envs[0].dt, envs[0].x_dc_scale_m)
    live = np.ones(n, bool)
    rng = np.random.default_rng(2)
    for t in range(200):
        ids = np.flatnonzero(live)
        if not len(ids):
            break
        got = batched.act(ids, obs[ids])
        traces = batched.trace(ids)
        for j, i in enumerate(ids):
            want = laws[i].act(obs[i])
            assert got[j] == want[0] and got.dtype == want.dtype, (t, i)
            for key, value in laws[i].trace().items():
                assert np.array_equal(traces[key][j], value, equal_nan=True), (t, i, key)
            # a jitter on the plant's action, so the sub-envs part and some end early
            o, _, term, trunc, _ = envs[i].step(np.clip(want + rng.normal(0.0, 0.002), -1, 1).astype(np.float32))
            obs[i] = o
            live[i] = not (term or trunc)
    assert batched_law(JungHsiaBonitz(JungHsiaBonitzGains(discretization="euler")), n) is None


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
