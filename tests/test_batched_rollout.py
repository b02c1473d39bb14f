"""fti.batched_rollout.run_episodes: N episodes on the batched plant give fti.rollout.run_episode's traces."""

import gymnasium as gym
import numpy as np
import pytest

import fti_env  # noqa: F401
from baselines.registry import make_controller
from fti.batched_rollout import run_episodes
from fti.rollout import run_episode
from fti_env.scenario import Scenario
from fti_env.scenario_catalog import load_scenario
from fti_env.validation import ConfigError


def _short(name, duration_s, **changes):
    cfg = load_scenario(name).to_config()
    cfg.update({"name": f"{name}-short", "duration_s": duration_s,
                "motion": {"length_m": 0.05, "start_s": 0.05, "end_s": duration_s - 0.05, "z_start_m": 0.3}})
    cfg.update(changes)
    return Scenario.from_config(cfg)


def test_batched_traces_equal_per_episode_traces():
    scenarios = [_short("paper/fig9", 0.5), _short("paper/fig8", 0.3, wall={
        "x_e_m": 0.4, "stiffness": {"kind": "piecewise", "k_e_n_per_m": [2.0e4, 1.0e4], "switch_times_s": [0.15]}}),
                 _short("paper/fig6", 0.4, sensor={"noise_std_n": 0.5, "lowpass_hz": 200.0}), _short("paper/fig6", 0.4)]
    specs = ["lee_buss:tuned", "seraji_colbaugh:tuned", "lee_buss:tuned", "lee_buss:paper"]  # paper gains diverge
    seeds = [0, 1, 2, 3]
    batched = run_episodes([make_controller(s) for s in specs], scenarios, seeds)
    env = gym.make("FTI/ForceTracking-v0", scenario="paper/fig6")
    ended_early = 0
    for spec, sc, seed, got in zip(specs, scenarios, seeds, batched):
        ref = run_episode(env, make_controller(spec), seed=seed, scenario=sc)
        assert got.termination_reason == ref.termination_reason
        ended_early += ref.termination_reason is not None
        assert got.reward == ref.reward and got.scenario == ref.scenario and got.spec == ref.spec
        assert got.signals.keys() == ref.signals.keys()
        for key, v in ref.signals.items():
            assert np.array_equal(got.signals[key], v, equal_nan=True), key
    assert ended_early >= 1  # one episode ends early while the others run on


def test_bad_input():
    with pytest.raises(ConfigError, match="as many"):
        run_episodes([make_controller("lee_buss:tuned")], [], [0])


def test_run_jobs_batched_backend_gives_the_pool_records():
    from fti.evaluation import run_jobs

    fast = _short("paper/fig6", 0.3, control_hz=250).to_config()  # another rate: its own batch
    jobs = [("lee_buss:tuned", _short("paper/fig9", 0.4).to_config(), 0), ("seraji_colbaugh:tuned", fast, 1),
            ("lee_buss:tuned", _short("paper/fig6", 0.35).to_config(), 2)]
    pool = run_jobs(jobs)
    batched = run_jobs(jobs, backend="batched", batch_size=2)
    for a, b in zip(pool, batched):
        trace_a, trace_b = a.pop("trace"), b.pop("trace")
        assert a == b
        assert all(np.array_equal(trace_a[k], trace_b[k], equal_nan=True) for k in trace_a)
    with pytest.raises(ConfigError, match="backend"):
        run_jobs(jobs, backend="ray")
