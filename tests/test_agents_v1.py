"""The v1 learned-controller envs: GainTuning-v1 (k_e estimate, loop speed), Residual-v0, domain randomisation."""

import math

import gymnasium as gym
import numpy as np
import pytest
from conftest import making

from agents.domain_randomization import DomainRandomization
from agents.gain_tuning_v1 import K_E_PRIOR_N_PER_M, GainSchedulerV1, StiffnessEstimate
from agents.policy_controller import SCHEDULES, PolicyController
from fti_env.validation import ConfigError


def test_stiffness_estimate_recovers_a_known_wall():
    est = StiffnessEstimate()
    assert est.k_e_n_per_m == K_E_PRIOR_N_PER_M  # no contact yet: the prior
    rng = np.random.default_rng(0)
    k_true, x_e = 3.0e4, 0.40
    for x in 0.40 + 0.003 * np.sin(np.linspace(0, 20, 400)) ** 2:  # a 3 mm press, repeated
        est.add(x, max(k_true * (x - x_e) + rng.normal(0, 0.2), 0.0))
    assert est.k_e_n_per_m == pytest.approx(k_true, rel=0.05)
    for _ in range(2000):  # out of contact: the memory fades back to the prior
        est.add(0.39, 0.0)
    assert est.k_e_n_per_m == pytest.approx(K_E_PRIOR_N_PER_M, rel=0.05)


def test_v1_action_sets_the_loop_speed_against_its_sampled_limit():
    s = GainSchedulerV1(10)
    s.dt_s = 0.002  # the control period, as reset sets it
    g = s.gains_for(np.zeros(3))
    # centre: the tuned preset (k_f 5.07, b 9.42e5) at the prior k_e, b = 5069 * 1e4 * 0.002 / (2 * 0.054)
    assert g.k_f == pytest.approx(5.068, rel=1e-3) and g.b_n_s_per_m == pytest.approx(9.387e5, rel=1e-3)
    for x in np.linspace(0.400, 0.402, 50):  # the estimate is an observation: the action's gains ignore it
        s.k_e.add(x, 5.0e4 * (x - 0.399))
    assert s.k_e.k_e_n_per_m > 2e4 and s.gains_for(np.zeros(3)) == g
    for a1, rho in ((1.0, 1.0), (-1.0, 1e-3), (0.5, math.sqrt(0.054))):
        g = s.gains_for([0.3, a1, 0.0])
        loop = 1.0 + g.k0_n_per_m * g.k_f
        assert loop * K_E_PRIOR_N_PER_M * 0.002 / (2.0 * g.b_n_s_per_m) == pytest.approx(rho, rel=1e-9)


def test_residual_at_zero_is_its_base_law_exactly():
    from baselines.registry import make_controller
    from fti.rollout import run_episode
    from fti_env.scenario_catalog import load_scenario

    sc = load_scenario("random/train").sample(np.random.default_rng(2))
    with making("FTI/Residual-v0"):  # the frozen env the shipped residual_sc and residual_lb runs trained on
        env = gym.make("FTI/Residual-v0", scenario=sc.to_config(), base="lee_buss:tuned", control_steps_per_decision=3)
    env.reset(seed=4)
    forces = []
    while True:
        _, _, term, trunc, info = env.step(np.zeros(1, np.float32))
        forces.append(info["f_true_n"])
        if term or trunc:
            break
    inner_seed = int(np.random.default_rng(4).integers(2**31 - 1))
    trace = run_episode(gym.make("FTI/ForceTracking-v0", scenario=sc.to_config()), make_controller("lee_buss:tuned"),
                        seed=inner_seed, scenario=sc)
    ends = np.minimum(np.arange(1, len(forces) + 1) * 3, len(trace["f_true_n"]) - 1)
    np.testing.assert_array_equal(trace["f_true_n"][ends], forces)


def _play(env, obs, actions):
    """Step ``env`` with ``actions`` until it ends: (observations from ``obs`` on, true forces, terminated)."""
    feats, forces, term = [obs], [], False
    for a in actions:
        obs, _, term, trunc, info = env.step(a)
        feats.append(obs)
        forces.append(info["f_true_n"])
        if term or trunc:
            break
    return feats, forces, term


class _Replay:
    """A stand-in SB3 model that answers with ``actions`` in turn and records what it was shown."""

    def __init__(self, actions):
        self.actions = actions
        self.seen = []

    def predict(self, f, deterministic=True):
        self.seen.append(np.array(f, copy=True))
        return self.actions[min(len(self.seen), len(self.actions)) - 1], None


@pytest.mark.parametrize("env_id, kwargs", [
    ("FTI/GainTuning-v1", {"control_steps_per_decision": 7}),
    ("FTI/Residual-v0", {"control_steps_per_decision": 4, "base": "seraji_colbaugh:tuned"}),
])
def test_v1_envs_and_their_policy_controllers_share_one_schedule(env_id, kwargs):
    """The same decisions through the env and through the controller on ForceTracking-v0: same features and force."""
    from fti.rollout import run_episode
    from fti_env.scenario_catalog import load_scenario

    sc = load_scenario("random/train").sample(np.random.default_rng(5))
    with making(env_id):
        env = gym.make(env_id, scenario=sc.to_config(), **kwargs)
    shape = env.action_space.shape
    actions = np.random.default_rng(3).uniform(-0.3, 0.3, size=(41, *shape)).astype(np.float32)
    obs, _ = env.reset(seed=11)
    feats, forces, term = _play(env, obs, actions[:40])
    replay = _Replay(actions)
    ctrl = PolicyController(replay, None, SCHEDULES[env_id](kwargs), label="replay")
    inner_seed = int(np.random.default_rng(11).integers(2**31 - 1))
    trace = run_episode(gym.make("FTI/ForceTracking-v0", scenario=sc.to_config()), ctrl, seed=inner_seed, scenario=sc)
    n_seen = len(forces) if term else len(forces) + 1
    np.testing.assert_array_equal(np.array(replay.seen[:n_seen]), np.array(feats[:n_seen]))
    n = kwargs["control_steps_per_decision"]
    ends = np.minimum(np.arange(1, len(forces) + 1) * n, len(trace["f_true_n"]) - 1)
    np.testing.assert_array_equal(trace["f_true_n"][ends], forces)


def test_ending_early_never_pays():
    """A terminating decision is charged the worst the rest could earn: -4 per decision left."""
    env = gym.make("FTI/GainTuning-v1", scenario="paper/fig6")
    env.reset(seed=0)
    n_total = math.ceil(env.unwrapped.scenario.n_control_steps / 10)
    k, ret = 0, 0.0
    while True:  # loop gain 1e6 at the sampled limit: unstable on the arm
        _, r, term, trunc, info = env.step(np.array([1.0, 1.0, 0.0], np.float32))
        k += 1
        ret += r
        if term or trunc:
            break
    assert term, "the fastest loop should trip a limit on the arm"
    assert k < n_total and info["reward_terminal"] == pytest.approx(-4.0 * (n_total - k))


def test_domain_randomization_draws_in_range_and_restores_the_plant():
    cfg = {"payload_kg": [0.0, 0.5], "joint_damping_scale": [0.5, 2.0], "inner_gain_scale": [0.8, 1.25],
           "sensor_noise_std_n": [0.0, 1.0], "sensor_bias_n": [-0.5, 0.5]}
    env = gym.make("FTI/GainTuning-v1", randomize=cfg)
    u = env.unwrapped
    plant = u._plant
    for seed in range(5):
        env.reset(seed=seed)
        m = u.inner.model
        payload = m.body_mass[plant.tool_body] - plant.mass0
        scale = m.dof_damping[:7] / plant.damping0
        assert 0.0 <= payload <= 0.5 and 0.5 <= scale[0] <= 2.0 and np.allclose(scale, scale[0])
        assert 0.8 <= u.inner.inner.k_x / plant.k_x0 <= 1.25
        s = u.scenario.sensor
        assert 0.0 <= s.noise_std_n <= 1.0 and -0.5 <= s.bias_n <= 0.5
    with pytest.raises(ConfigError, match="payload_k"):
        DomainRandomization.from_config({"payload_k": [0, 1]})
    with pytest.raises(ConfigError, match="joint_damping_scale"):
        DomainRandomization.from_config({"joint_damping_scale": [0.0, 2.0]})
    with pytest.raises(ConfigError, match="low <= high"):
        DomainRandomization.from_config({"sensor_bias_n": [1.0, -1.0]})


def test_learning_curve_interval_is_the_t_interval(tmp_path):
    import json

    from agents.learning_curves import main, mean_ci, read_curves

    scores = {0: [10.0, 20.0, 30.0], 1: [14.0, 26.0, 33.0], 2: [12.0, 23.0, 36.0]}
    for seed, vals in scores.items():
        d = tmp_path / "m" / f"seed{seed}"
        d.mkdir(parents=True)
        lines = [{"timesteps": 100 * (i + 1), "score": v, "failure_rate": 0.0} for i, v in enumerate(vals)]
        d.joinpath("curves.jsonl").write_text("\n".join(json.dumps(x) for x in lines))
    steps, mean, lo, hi = mean_ci(read_curves(tmp_path / "m"), "score")
    np.testing.assert_array_equal(steps, [100, 200, 300])
    # by hand at step 100: values 10, 14, 12 -> mean 12, sd 2, t(0.975, 2) = 4.302653
    assert mean[0] == pytest.approx(12.0) and hi[0] - mean[0] == pytest.approx(4.302653 * 2 / math.sqrt(3), rel=1e-6)
    assert main([str(tmp_path / "m"), "--out", str(tmp_path / "c.png")]) == 0 and (tmp_path / "c.png").stat().st_size
    assert main([str(tmp_path), "--out", str(tmp_path / "d.png")]) == 2  # no seed*/curves.jsonl there


def test_direct_policy_controller_on_v0_replays_its_v1_training_env():
    """A direct policy trained on ForceTracking-v1 (normalised observation) sees the same observations and
    produces the same force when it runs as a controller on the v0 evaluation env."""
    from fti.rollout import run_episode
    from fti_env.observation import normalize
    from fti_env.scenario_catalog import load_scenario

    sc = load_scenario("random/train").sample(np.random.default_rng(5))
    env = gym.make("FTI/ForceTracking-v1", scenario=sc.to_config(), normalize_obs=True)
    obs, _ = env.reset(seed=11)
    actions = 0.02 + 0.01 * np.sin(np.arange(300) / 7.0)[:, None].astype(np.float32)
    feats, forces, term = _play(env, obs, actions[:-1])
    replay = _Replay(actions)
    ctrl = PolicyController(replay, None, SCHEDULES["FTI/ForceTracking-v1"]({"normalize_obs": True}), label="replay")
    trace = run_episode(gym.make("FTI/ForceTracking-v0", scenario=sc.to_config()), ctrl, seed=11, scenario=sc)
    n = len(forces) if term else len(forces) + 1
    np.testing.assert_array_equal(np.array(replay.seen[:n]), np.array(feats[:n]))
    np.testing.assert_array_equal(trace["f_true_n"][1:len(forces) + 1], forces)
    raw0, _ = gym.make("FTI/ForceTracking-v0", scenario=sc.to_config()).reset(seed=11)
    np.testing.assert_array_equal(feats[0], normalize(raw0))  # v1's observation is v0's, normalised


@pytest.mark.parametrize("randomize", [None, {"payload_kg": [0.0, 0.3], "sensor_bias_n": [-0.5, 0.5]}])
def test_residual_trains_on_the_vector_env_or_randomised_on_dummy_vec_env(tmp_path, randomize):
    import yaml

    from agents.train import train

    kwargs = {"scenario": "random/train", "base": "lee_buss:tuned", **({"randomize": randomize} if randomize else {})}
    cfg = {"FTI/Residual-v0": {"n_timesteps": 256, "policy": "MlpPolicy", "n_envs": 2,
                               "normalize": {"norm_obs": True, "norm_reward": False}, "env_kwargs": kwargs,
                               "policy_kwargs": {"net_arch": [8]}, "n_steps": 64, "batch_size": 64, "n_epochs": 1},
           "fti": {"eval_freq": 10**9, "n_eval_episodes": 1, "checkpoint_freq": 10**9}}
    path = tmp_path / "residual.yml"
    path.write_text(yaml.safe_dump(cfg))
    with making("FTI/Residual-v0"):
        s = train("ppo", path, None, seed=0, run_dir=tmp_path / "run", progress=False)
    assert s["timesteps"] >= 256
    monitors = sorted(p.name for p in (tmp_path / "run" / "monitor").iterdir())
    # randomised: one Monitor CSV per DummyVecEnv sub-env; else the native vector env's VecMonitor file
    assert monitors == (["0.monitor.csv", "1.monitor.csv"] if randomize else ["vec.monitor.csv"])
    assert (s["n_envs"], s["vec_env"]) == (2, "dummy" if randomize else "native")


def test_shipped_configs_train_on_the_native_vector_env():
    """Every shipped config, unless randomised or of an id that trains faster on DummyVecEnv (Residual-v1), trains
    on its vector env
    with several sub-envs; SAC's updates per decision stay one (gradient_steps = n_envs at train_freq 1)."""
    import gymnasium as gym

    from agents.train import DUMMY_VEC_ENV_IDS, load_config
    from fti_env.config_files import config_path

    for path in sorted(config_path("agents", "ppo.yml").parent.glob("*.yml")):
        algo = "sac" if path.stem == "sac" else "ppo"
        env_id, cfg, _ = load_config(path, algo)
        if cfg.get("env_kwargs", {}).get("randomize") or env_id in DUMMY_VEC_ENV_IDS:
            continue
        assert gym.spec(env_id).vector_entry_point is not None and cfg["n_envs"] > 1, path.name
        if algo == "sac":
            assert cfg.get("train_freq", 1) == 1 and cfg["gradient_steps"] == cfg["n_envs"], path.name


def test_fresh_policy_controller_shares_the_model_and_replays_the_loaded_one():
    """PolicyController.fresh (for fti eval: one load, a controller per episode): the same model and normaliser
    objects, its own schedule, and the same actions as a freshly loaded controller on the same episode."""
    from agents.policy_controller import load_policy_controller

    def play(controller):
        env = gym.make("FTI/ForceTracking-v0", scenario="paper/fig6").unwrapped
        obs, _ = env.reset(seed=1)
        controller.reset(env.dt, env.x_dc_scale_m)
        out = []
        for _ in range(60):
            a = controller.act(obs)
            out.append(a.copy())
            obs, _, term, trunc, _ = env.step(a)
            if term or trunc:
                break
        return np.array(out)

    loaded = load_policy_controller("ppo")
    first = play(loaded)
    again = loaded.fresh()
    assert again.model is loaded.model and again.normalizer is loaded.normalizer
    assert again.schedule is not loaded.schedule
    assert np.array_equal(play(again), first)
    assert np.array_equal(play(load_policy_controller("ppo")), first)
