"""The gain-tuning env, training, and learned policies as controllers."""

import json
import zipfile

import gymnasium as gym
import numpy as np
import pytest
import yaml
from gymnasium.utils.env_checker import check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env

from agents.gain_schedule import CENTRE, GAIN_ORDER, HIGH, LOW, action_to_gains, gains_to_action
from agents.policy_controller import load_policy_controller
from conftest import making
from baselines.lee_buss import LeeBuss
from fti_env.validation import ConfigError


@pytest.mark.parametrize("i, name", list(enumerate(GAIN_ORDER)))
def test_action_map_hits_documented_gains(i, name):
    for a, expected in ((-1.0, LOW[name]), (0.0, CENTRE[name]), (1.0, HIGH[name])):
        action = np.zeros(3)
        action[i] = a
        assert getattr(action_to_gains(action), name) == pytest.approx(expected, rel=1e-12)
    half = np.zeros(3)
    half[i] = 0.5  # halfway in log10 between the centre and the upper end
    assert getattr(action_to_gains(half), name) == pytest.approx(np.sqrt(CENTRE[name] * HIGH[name]), rel=1e-12)


def test_paper_preset_is_inside_the_range_and_inverse_holds():
    paper = LeeBuss.PRESETS["paper"]
    corner = action_to_gains(gains_to_action(paper))
    for name in GAIN_ORDER:
        assert getattr(corner, name) == pytest.approx(getattr(paper, name), rel=1e-6)
    np.testing.assert_allclose(gains_to_action(paper), [1.0, 1.0, -1.0])
    rng = np.random.default_rng(0)
    for a in rng.uniform(-1, 1, size=(20, 3)):
        np.testing.assert_allclose(gains_to_action(action_to_gains(a)), a, atol=1e-6)


def test_gain_env_passes_both_checkers():
    with making("FTI/GainTuning-v0"):  # the frozen env the shipped ppo and sac policies run on
        env = gym.make("FTI/GainTuning-v0")
    check_env(env.unwrapped, skip_render_check=True)
    sb3_check_env(env.unwrapped)


def test_gain_env_reward_terms_and_decision_length():
    with making("FTI/GainTuning-v0"):
        env = gym.make("FTI/GainTuning-v0", scenario="paper/fig6", control_steps_per_decision=10)
    obs, _ = env.reset(seed=0)
    for _ in range(20):
        obs, r, term, trunc, info = env.step(np.zeros(3, np.float32))
        assert r == pytest.approx(sum(info[k] for k in ("reward_tracking", "reward_safety", "reward_contact",
                                                        "reward_terminal")))
        assert np.all(np.isfinite(obs))
    assert info["t_s"] == pytest.approx(20 * 10 * 0.002)  # 20 decisions of 10 control steps at 500 Hz
    assert info["gains"]["k_f"] == pytest.approx(CENTRE["k_f"])
    with pytest.raises(ValueError, match="action"):
        env.step(np.array([np.nan, 0, 0], np.float32))


class _Replay:
    """A stand-in policy: plays a fixed action sequence and records the features it was shown."""

    def __init__(self, actions):
        self.actions = list(actions)
        self.seen = []

    def predict(self, feats, deterministic=True):
        self.seen.append(np.array(feats, copy=True))
        return self.actions[min(len(self.seen), len(self.actions)) - 1], None  # then holds the last


@pytest.mark.parametrize("n_per_decision, amplitude", [(1, 0.2), (7, 0.2), (7, 0.3)])  # the last one terminates
def test_env_and_policy_controller_share_one_gain_schedule(n_per_decision, amplitude):
    """The same decisions through FTI/GainTuning-v0 (training) and the policy controller on
    ForceTracking-v0 (evaluation) give the same features and the same force, step for step."""
    from agents.gain_schedule import GainScheduler
    from agents.policy_controller import PolicyController
    from fti.rollout import run_episode

    n_dec = 40
    actions = np.random.default_rng(3).uniform(-amplitude, amplitude, size=(n_dec + 1, 3)).astype(np.float32)
    from fti_env.scenario_catalog import load_scenario

    scenario = load_scenario("random/train").sample(np.random.default_rng(5))  # one concrete wall, noisy sensor
    with making("FTI/GainTuning-v0"):
        env = gym.make("FTI/GainTuning-v0", scenario=scenario.to_config(), control_steps_per_decision=n_per_decision)
    obs, _ = env.reset(seed=11)
    env_feats, env_force = [obs], []
    for a in actions[:n_dec]:
        obs, _, term, trunc, info = env.step(a)
        env_feats.append(obs)
        env_force.append(info["f_true_n"])
        if term or trunc:  # a window cut short ends both runs at the same control step
            break
    n_dec = len(env_force)
    inner_seed = int(np.random.default_rng(11).integers(2**31 - 1))  # how GainTuning seeds its inner env

    replay = _Replay(actions)
    ctrl = PolicyController(replay, None, GainScheduler(n_per_decision), label="replay")
    inner = gym.make("FTI/ForceTracking-v0", scenario=scenario.to_config())
    trace = run_episode(inner, ctrl, seed=inner_seed, scenario=scenario)
    n_seen = n_dec if term else n_dec + 1  # no decision follows a termination
    assert len(replay.seen) >= n_seen
    np.testing.assert_array_equal(np.array(replay.seen[:n_seen]), np.array(env_feats[:n_seen]))
    # the force at the end of each decision window, as the env reported it
    ends = np.minimum(np.arange(1, n_dec + 1) * n_per_decision, len(trace["f_true_n"]) - 1)
    np.testing.assert_array_equal(trace["f_true_n"][ends], np.array(env_force))
    np.testing.assert_array_equal(trace["ctrl_k_f"][ends[-1]], action_to_gains(actions[n_dec - 1]).k_f)


def test_gain_env_is_deterministic_per_seed():
    def run(seed):
        with making("FTI/GainTuning-v0"):
            env = gym.make("FTI/GainTuning-v0")
        obs, _ = env.reset(seed=seed)
        out = [obs]
        for k in range(30):
            obs, r, term, trunc, _ = env.step(np.full(3, 0.1 * np.sin(k), np.float32))
            out.append(np.append(obs, r))
            if term or trunc:
                break
        return np.concatenate(out)

    np.testing.assert_array_equal(run(5), run(5))


def _evaluator(n=1):
    from fti.suites import load_suite
    from fti.training import scenario_evaluator

    return scenario_evaluator(load_suite("dev").scenarios[:n])


def _tiny_config(tmp_path, algo="ppo"):
    cfg = {"FTI/GainTuning-v1": {
        "n_timesteps": 512, "policy": "MlpPolicy", "n_envs": 2,
        "normalize": {"norm_obs": True, "norm_reward": True, "gamma": 0.98},
        "env_kwargs": {"scenario": "random/train", "control_steps_per_decision": 10},
        "policy_kwargs": {"net_arch": [16, 16]}, "n_steps": 128, "batch_size": 64, "n_epochs": 2},
        "fti": {"eval_freq": 256, "n_eval_episodes": 1, "checkpoint_freq": 256}}
    path = tmp_path / f"{algo}.yml"
    path.write_text(yaml.safe_dump(cfg))
    return path


def test_short_ppo_run_trains_saves_resumes_and_loads(tmp_path):
    from agents.train import train

    run = tmp_path / "run"
    s = train("ppo", _tiny_config(tmp_path), _evaluator(), seed=0, run_dir=run, progress=False)
    assert s["timesteps"] >= 512 and (run / "model.zip").is_file() and (run / "vecnormalize.pkl").is_file()
    # the fti scalars at every evaluation (256 and 512 steps) and after the last step, in TensorBoard and curves.jsonl
    curves = [json.loads(line) for line in (run / "curves.jsonl").read_text().splitlines()]
    assert [c["timesteps"] for c in curves][:2] == [256, 512]
    for c in curves:
        assert {"force_rmse_n", "score", "failure_rate"} <= set(c) and -100 <= c["score"] <= 100
        assert sum(v for k, v in c.items() if k.startswith("termination/")) == pytest.approx(1.0)
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    tags = set()
    for events in (run / "tb").rglob("events.out.tfevents.*"):
        acc = EventAccumulator(str(events))
        acc.Reload()
        tags |= set(acc.Tags()["scalars"])
    assert {"fti/score", "fti/force_rmse_n", "fti/failure_rate"} <= tags
    assert (run / "best" / "model.zip").is_file() and (run / "best" / "vecnormalize.pkl").is_file()
    assert list((run / "checkpoints").glob("rl_model_*_steps.zip"))
    assert list((run / "monitor").glob("*.monitor.csv")) and (run / "tb").is_dir()
    with pytest.raises(ConfigError, match="--resume"):
        train("ppo", _tiny_config(tmp_path), None, seed=0, run_dir=run, progress=False)
    s2 = train("ppo", _tiny_config(tmp_path), None, seed=0, run_dir=run, resume=True, n_timesteps=1024, progress=False)
    assert s2["timesteps"] >= 1024 and s2["trained_this_call"] <= 1024 - 512
    ctrl = load_policy_controller(str(run / "model.zip"))
    assert ctrl.n == 10 and load_policy_controller(str(run)).n == 10  # a run directory loads as well


def test_config_typo_is_rejected(tmp_path):
    from agents.train import load_config

    path = _tiny_config(tmp_path)
    cfg = yaml.safe_load(path.read_text())
    cfg["FTI/GainTuning-v1"]["learnig_rate"] = 1e-3
    path.write_text(yaml.safe_dump(cfg))
    with pytest.raises(ConfigError, match="learnig_rate"):
        load_config(path, "ppo")
    del cfg["FTI/GainTuning-v1"]["learnig_rate"]
    cfg["FTI/GainTuning-v1"]["eval_freq"] = 10  # RL Zoo would hand it to PPO: it belongs under `fti`
    path.write_text(yaml.safe_dump(cfg))
    with pytest.raises(ConfigError, match="under the top-level key 'fti'"):
        load_config(path, "ppo")
    cfg["FTI/GainTuning-v1"].pop("eval_freq")
    cfg["fti"]["eval_frq"] = 10
    path.write_text(yaml.safe_dump(cfg))
    with pytest.raises(ConfigError, match="eval_frq"):
        load_config(path, "ppo")


@pytest.mark.parametrize("algo", ["ppo", "sac"])
def test_pretrained_policy_evaluates_deterministically(algo):
    from fti.evaluation import run_one
    from fti_env.scenario_catalog import load_scenario

    cfg = load_scenario("paper/fig8").to_config()
    a = run_one(f"policy:{algo}", cfg, seed=0)
    b = run_one(f"policy:{algo}", cfg, seed=0)
    assert a["metrics"] == b["metrics"]
    np.testing.assert_array_equal(a["trace"]["f_true_n"], b["trace"]["f_true_n"])
    assert np.all(np.isfinite(a["trace"]["f_true_n"]))
    assert "ctrl_k_f" in a["trace"]  # the controller reports the gains it scheduled


def test_corrupted_policy_files_give_clear_errors(tmp_path):
    from stable_baselines3 import PPO

    garbage = tmp_path / "garbage.zip"
    garbage.write_bytes(b"not a zip at all")
    with pytest.raises(ConfigError, match="not a stable-baselines3 policy file"):
        load_policy_controller(str(garbage))
    empty = tmp_path / "empty" / "model.zip"
    empty.parent.mkdir()
    with zipfile.ZipFile(empty, "w") as z:
        z.writestr("hello.txt", "hi")
    with pytest.raises(ConfigError, match="could not be loaded as a PPO policy"):
        load_policy_controller(str(empty))
    other = tmp_path / "pendulum" / "model.zip"
    other.parent.mkdir()
    PPO("MlpPolicy", "Pendulum-v1", n_steps=64, device="cpu").save(other)
    with pytest.raises(ConfigError, match=r"trained for observations \(3,\)"):
        load_policy_controller(str(other), normalize=False)
    with pytest.raises(ConfigError, match="does not exist"):
        load_policy_controller(str(tmp_path / "missing.zip"))


def test_short_sac_run_resumes_with_its_replay_buffer(tmp_path):
    from stable_baselines3 import SAC

    from agents.train import train

    cfg = {"FTI/GainTuning-v1": {"n_timesteps": 300, "policy": "MlpPolicy", "n_envs": 1,
                                 "normalize": {"norm_obs": True, "norm_reward": False},
                                 "policy_kwargs": {"net_arch": [8, 8]}, "learning_starts": 50, "buffer_size": 1000,
                                 "batch_size": 32},
           "fti": {"eval_freq": 10**9, "n_eval_episodes": 1, "checkpoint_freq": 200}}
    path = tmp_path / "sac.yml"
    path.write_text(yaml.safe_dump(cfg))
    run = tmp_path / "run"
    train("sac", path, None, seed=0, run_dir=run, progress=False)
    buffer = run / "checkpoints" / "rl_model_replay_buffer_200_steps.pkl"
    assert buffer.is_file()
    s = train("sac", path, None, seed=0, run_dir=run, resume=True, n_timesteps=500, progress=False)
    assert s["timesteps"] == 500 and s["trained_this_call"] == 300
    model = SAC.load(run / "model.zip", device="cpu")
    model.load_replay_buffer(buffer)
    # the checkpoint at step 200 runs before that step's transition is stored: 199 transitions kept
    assert model.replay_buffer.size() == 199


def test_policy_without_its_normalisation_statistics_is_refused(tmp_path):
    """A model copied without vecnormalize.pkl runs only when told --no-normalize (issue 11.4)."""
    import shutil

    from agents.policy_controller import PRETRAINED_DIR

    alone = tmp_path / "alone" / "model.zip"
    alone.parent.mkdir()
    shutil.copy(PRETRAINED_DIR / "ppo" / "model.zip", alone)
    with pytest.raises(ConfigError, match="no VecNormalize statistics.*--no-normalize"):
        load_policy_controller(str(alone))
    assert load_policy_controller(str(alone), normalize=False).normalizer is None
    shutil.copy(PRETRAINED_DIR / "ppo" / "config.yml", alone.parent / "config.yml")  # its record says normalize
    with pytest.raises(ConfigError, match="its record does not say"):
        load_policy_controller(str(alone))
    assert load_policy_controller("ppo").normalizer is not None


def test_rl_zoo_trains_on_the_shipped_config_and_its_log_dir_evaluates(tmp_path):
    """`python -m rl_zoo3.train --env FTI/GainTuning-v1 --gym-packages fti --conf-file agents.zoo_gain_v1_ppo`
    (the README's command: configs/agents/gain_v1_ppo.yml through the package)
    runs a few hundred steps; its log directory loads as a policy with its VecNormalize statistics."""
    pytest.importorskip("rl_zoo3", reason="RL Baselines3 Zoo (the `zoo` extra) is not installed")
    import pickle
    import subprocess
    import sys

    from stable_baselines3.common.vec_env import VecNormalize

    from fti.evaluation import run_one
    from fti_env.scenario_catalog import load_scenario

    cmd = [sys.executable, "-m", "rl_zoo3.train", "--algo", "ppo", "--env", "FTI/GainTuning-v1", "--gym-packages",
           "fti", "--conf-file", "agents.zoo_gain_v1_ppo", "-n", "256", "--log-folder",
           str(tmp_path / "logs"), "--eval-freq", "-1", "--seed", "0",
           "-params", "n_envs:2", "n_steps:128", "batch_size:64", "n_epochs:1"]
    done = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    log_dir = tmp_path / "logs" / "ppo" / "FTI-GainTuning-v1_1"
    ctrl = load_policy_controller(str(log_dir))
    with open(log_dir / "FTI-GainTuning-v1" / "vecnormalize.pkl", "rb") as fh:
        saved = pickle.load(fh)
    assert isinstance(saved, VecNormalize) and saved.obs_rms.count > 256  # statistics of the run's 256+ steps
    np.testing.assert_array_equal(ctrl.normalizer.obs_rms.mean, saved.obs_rms.mean)
    assert ctrl.n == 10  # the config's env_kwargs reached the controller
    ep = run_one(f"policy:{log_dir}", load_scenario("paper/fig6").to_config(), seed=0)
    assert np.isfinite(ep["score"]) and np.all(np.isfinite(ep["trace"]["f_true_n"]))
    (log_dir / "FTI-GainTuning-v1" / "vecnormalize.pkl").unlink()
    with pytest.raises(ConfigError, match="no VecNormalize statistics"):
        load_policy_controller(str(log_dir))


def test_track_without_wandb_is_a_clear_error_before_any_work(tmp_path):
    import importlib.util

    from agents.train import train

    if importlib.util.find_spec("wandb") is not None:
        pytest.skip("wandb is installed: --track would start a real run")
    run = tmp_path / "run"
    with pytest.raises(ConfigError, match="--track: needs Weights & Biases"):
        train("ppo", _tiny_config(tmp_path), None, seed=0, run_dir=run, progress=False, track=True)
    assert not run.exists()  # refused before the run dir was written
