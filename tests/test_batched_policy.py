"""agents.batched_policy: the episodes of one learned policy as one object give, bit for bit, a PolicyController
per episode (fti.rollout.run_episode, whose policy calls SB3's model.predict on one row); RowPredictor is
model.predict row by row; the batched schedules added for it (Residual-v1's boost, the direct method) are
their scalar schedules."""

import gymnasium as gym
import numpy as np
import pytest

import fti_env  # noqa: F401
from agents.batched_policy import RowPredictor
from agents.batched_schedules import BatchedBoost, BatchedDirect, PerEnvSchedules, for_schedule
from agents.policy_controller import load_policy_controller
from fti.batched_rollout import run_episodes
from fti.rollout import run_episode
from conftest import short_scenario


SCENARIOS = [short_scenario("paper/fig9", 0.5),
             short_scenario("paper/fig6", 0.4, sensor={"noise_std_n": 0.5, "lowpass_hz": 200.0}),
             short_scenario("paper/fig8", 0.3, wall={"x_e_m": 0.4, "stiffness": {
                 "kind": "piecewise", "k_e_n_per_m": [2.0e4, 1.0e4], "switch_times_s": [0.15]}}),
             short_scenario("paper/fig6", 0.35, wall={"x_e_m": 0.4,
                                                     "stiffness": {"kind": "constant", "k_e_n_per_m": 2.0e3}})]


def _assert_same_trace(got, ref, where):
    assert got.termination_reason == ref.termination_reason, where
    assert got.reward == ref.reward and got.scenario == ref.scenario, where
    assert got.signals.keys() == ref.signals.keys(), where
    for key, v in ref.signals.items():
        assert np.array_equal(got.signals[key], v, equal_nan=True), f"{where}: {key}"


@pytest.mark.parametrize("spec, gain", [("ppo", 1.0), ("ppo", 30.0), ("sac", 1.0)])
def test_row_predictor_is_model_predict(spec, gain):
    """Every row's action the one ``model.predict(row, deterministic=True)`` gives (PPO's clip to the action
    space: its output layer scaled by ``gain`` so that the clip binds; SAC's squash and unscale), through the
    plain layers and through the policy's own ``_predict``."""
    import torch

    model = load_policy_controller(spec).model  # a model of its own (loaded from its file)
    with torch.no_grad():
        model.policy.action_net.weight.mul_(gain) if spec == "ppo" else None
    rng = np.random.default_rng(3)
    d = model.observation_space.shape[0]
    rows = np.concatenate([rng.normal(size=(40, d)), 30.0 * rng.normal(size=(20, d))]).astype(np.float32)
    ref = np.stack([model.predict(r, deterministic=True)[0] for r in rows])
    assert (np.abs(ref).max() == 1.0) == (gain > 1.0)  # the clip binds where the gain is large
    fast = RowPredictor(model)
    assert fast.plain  # the shipped MLP policies take the plain path
    for p in (fast, RowPredictor(model, plain=False)):
        got = p(rows)
        assert got.dtype == ref.dtype and got.shape == ref.shape
        assert np.array_equal(got, ref)
        assert np.array_equal(p(rows[:1]), ref[:1]) and p(rows[:0]).shape == (0, *ref.shape[1:])


@pytest.mark.parametrize("specs", [
    ["ppo", "sac"],  # GainTuning-v0, normalised (both in one batch)
    ["agents/trained/gain_v1/seed0", "agents/trained/residual_v1/seed0"],  # GainTuning-v1; Residual-v1 (stops deciding)
    ["agents/trained/direct/seed0", "agents/trained/residual_sc/seed0"],  # ForceTracking-v1; Residual-v0 over SC
])
def test_batched_policies_equal_per_episode_controllers(specs):
    """``run_episodes`` with the episodes of each policy as one batched policy (and a classical law beside them,
    episodes of different lengths: the ended ones drop out) against ``run_episode`` one by one."""
    from baselines.registry import make_controller

    templates = [load_policy_controller(s) for s in specs]
    controllers, plan = [], []
    for t in templates:
        for j, sc in enumerate(SCENARIOS):
            controllers.append(t.fresh())
            plan.append((t, sc, j))
    controllers.append(make_controller("lee_buss:tuned"))
    plan.append((None, SCENARIOS[0], 7))
    got = run_episodes(controllers, [sc for _, sc, _ in plan], [seed for _, _, seed in plan])
    env = gym.make("FTI/ForceTracking-v0", scenario="paper/fig6")
    for (t, sc, seed), trace in zip(plan, got):
        c = make_controller("lee_buss:tuned") if t is None else t.fresh()
        _assert_same_trace(trace, run_episode(env, c, seed=seed, scenario=sc), f"{t and t.label} on {sc.name}")
    if "agents/trained/residual_v1/seed0" in specs:  # the boost ended inside the episodes (deciding turned off)
        boost = [tr.signals["ctrl_boost_on"] for tr in got if "ctrl_boost_on" in tr.signals]
        assert boost and all(b[1] == 1.0 and b[-1] == 0.0 for b in boost)


def test_an_unknown_schedule_kind_runs_one_scalar_schedule_per_episode():
    """A schedule kind without a batched form (here a subclass of v0's) runs as one scalar schedule per sub-env
    behind the batched policy, the same traces."""
    from agents.gain_schedule import GainScheduler
    from agents.policy_controller import PolicyController

    class Other(GainScheduler):
        pass

    ppo = load_policy_controller("ppo")
    template = PolicyController(ppo.model, ppo.normalizer, Other(10), "policy:other", lambda: Other(10))
    assert isinstance(for_schedule(2, template.schedule, template.new_schedule), PerEnvSchedules)
    scenarios = SCENARIOS[:2]
    got = run_episodes([template.fresh() for _ in scenarios], scenarios, [0, 1])
    env = gym.make("FTI/ForceTracking-v0", scenario="paper/fig6")
    for seed, (sc, trace) in enumerate(zip(scenarios, got)):
        _assert_same_trace(trace, run_episode(env, template.fresh(), seed=seed, scenario=sc), sc.name)


@pytest.mark.parametrize("kind, kwargs", [
    ("boost", {}), ("boost", {"max_boost_s": 0.03}), ("boost", {"boost": False}),
    ("direct", {"normalize_obs": True}), ("direct", {"normalize_obs": False}),
])
def test_batched_schedules_equal_the_scalar_schedules(kind, kwargs):
    """BatchedBoost / BatchedDirect against N scalar schedules, each driving its own single env with random
    decisions (beyond [-1, 1] too: the clips), on walls of different stiffness (the boost ends at different
    steps): features, plant actions and traces equal at every step; decisions only while ``deciding``."""
    from agents.direct import DirectSchedule
    from agents.residual_v1 import BoostSchedule

    make = (lambda: BoostSchedule(**kwargs)) if kind == "boost" else (lambda: DirectSchedule(**kwargs))
    scalars = [make() for _ in SCENARIOS]
    batched = for_schedule(len(SCENARIOS), make(), make)
    assert isinstance(batched, BatchedBoost if kind == "boost" else BatchedDirect)
    envs = [gym.make("FTI/ForceTracking-v0", scenario=sc).unwrapped for sc in SCENARIOS]
    obs = [e.reset(seed=i)[0] for i, e in enumerate(envs)]
    rng = np.random.default_rng(5)
    ids = np.arange(len(envs))
    dt, scale = envs[0].dt, envs[0].x_dc_scale_m
    fb = batched.reset(ids, np.stack(obs), dt, scale)
    for i, s in enumerate(scalars):
        assert np.array_equal(s.reset(obs[i], dt, scale), fb[i])
    live = np.ones(len(envs), bool)
    deciding_seen = set()
    for k in range(int(0.5 * envs[0].scenario.control_hz)):
        idx = np.flatnonzero(live)
        if not len(idx):
            break
        a = rng.uniform(-1.3, 1.3, size=(len(idx), *batched.action_shape))
        deciding = getattr(batched, "deciding", np.ones(len(envs), bool))[idx].copy()
        deciding_seen.update(deciding.tolist())
        for i, row in zip(idx, a):
            assert getattr(scalars[i], "deciding", True) == deciding[list(idx).index(i)]
            scalars[i].decide(row.astype(np.float32))
        batched.decide(idx, a.astype(np.float32).astype(np.float64))
        out = batched.act(idx, np.stack([obs[i] for i in idx]))
        tb = batched.trace(idx)
        for r, i in enumerate(idx):
            assert np.array_equal(scalars[i].act(obs[i]), out[r:r + 1]), (k, i)
            ts = scalars[i].trace()
            assert list(ts) == list(tb)
            assert all(ts[key] == tb[key][r] or (np.isnan(ts[key]) and np.isnan(tb[key][r])) for key in ts), (k, i)
            obs[i], _, term, trunc, _ = envs[i].step(out[r:r + 1])
            scalars[i].observe(obs[i])
            live[i] = not (term or trunc)
        batched.observe(idx, np.stack([obs[i] for i in idx]))
        fb = batched.features(idx)
        for r, i in enumerate(idx):
            assert np.array_equal(scalars[i].features(), fb[r]), (k, i)
    if kind == "boost" and kwargs.get("boost", True):
        assert deciding_seen == {True, False}
