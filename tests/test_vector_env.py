"""The vector env (fti_env.vector_env) against the single env it batches.

Each sub-env i of ``ForceTrackingVectorEnv`` reset with seed s must be, bit for
bit, the single ``FTI/ForceTracking-v0`` env reset with seed s + i and stepped
with the same actions: observation, reward, terminated, truncated and every info
value, across Gymnasium's next-step autoreset. The reference is the single env
itself (a different implementation: MuJoCo's C helpers on one MjData, scalar
Python), not a number copied from a run.
"""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode

import fti_env  # noqa: F401  (registers the ids)
from fti_env.validation import ConfigError
from fti_env.vector_env import ForceTrackingVectorEnv


def _short(source, **changes):
    """A paper scenario cut to a short episode whose motion still crosses its profile."""
    from fti_env.config_files import read_yaml
    from fti_env.scenario_catalog import SCENARIO_DIR

    cfg = read_yaml(SCENARIO_DIR / f"{source}.yaml")
    cfg.update({"duration_s": 0.6, "motion": {"length_m": 0.06, "start_s": 0.05, "end_s": 0.55, "z_start_m": 0.3}})
    cfg.update(changes)
    return cfg


FLAT_NOISY = _short("paper/fig6", name="flat_noisy",
                    sensor={"bias_n": 0.5, "noise_std_n": 0.8, "lowpass_hz": 200.0, "resolution_n": 0.05})
SWITCH = _short("paper/fig8", name="switch", wall={"x_e_m": 0.4, "profile": {"kind": "flat"}, "contact": "spring",
                                                   "stiffness": {"kind": "piecewise", "k_e_n_per_m": [2.0e4, 1.0e4],
                                                                 "switch_times_s": [0.3]}})
INDENT = _short("paper/fig9", name="indent", wall={
    "x_e_m": 0.4, "contact": "spring", "stiffness": {"kind": "constant", "k_e_n_per_m": 1.0e4},
    "profile": {"kind": "indent", "depth_m": 0.002, "center_m": 0.03, "half_width_m": 0.02}})


def _profile(kind, **params):
    return _short("paper/fig9", name=f"profile_{kind}", wall={
        "x_e_m": 0.4, "contact": "spring", "stiffness": {"kind": "constant", "k_e_n_per_m": 1.0e4},
        "profile": {"kind": kind, **params}})


# every profile kind, each crossed by the short motion (s from 0 to 0.06 m), with a noisy sensor on one
PROFILES = [_profile("indent", depth_m=0.002, center_m=0.03, half_width_m=0.02),
            _profile("burr", height_m=0.001, center_m=0.02, half_width_m=0.015),
            _profile("tilt", slope=-0.05), _profile("sinusoid", amplitude_m=0.001, wavelength_m=0.03, phase_rad=0.3),
            {**_profile("step", height_m=0.002, position_m=0.02, ramp_slope=0.1),
             "sensor": {"noise_std_n": 0.5, "lowpass_hz": 200.0}}, _profile("flat")]


def _run_both(scenario, num_envs, n_steps, seed, action_rng_seed=0, low=-0.05, high=0.15,
              env_id="FTI/ForceTracking-v0", **kwargs):
    """Step the vector env and num_envs single envs with the same random actions; compare everything."""
    venv = gym.make_vec(env_id, num_envs=num_envs, vectorization_mode="vector_entry_point", scenario=scenario,
                        **kwargs)
    specs = scenario if isinstance(scenario, list) else [scenario] * num_envs
    envs = [gym.make(env_id, scenario=s, **kwargs).unwrapped for s in specs]
    obs_v, info_v = venv.reset(seed=seed)
    ended = [False] * num_envs
    for i, env in enumerate(envs):
        obs, info = env.reset(seed=seed + i)
        _same(i, -1, obs, 0.0, False, False, info, obs_v, np.zeros(num_envs), np.zeros(num_envs, bool),
              np.zeros(num_envs, bool), info_v)
    rng = np.random.default_rng(action_rng_seed)
    n_resets, reasons = 0, []
    for t in range(n_steps):
        actions = rng.uniform(low, high, size=(num_envs, 1)).astype(np.float32)
        out_v = venv.step(actions)
        for i, env in enumerate(envs):
            if ended[i]:  # next-step autoreset: the sub-env resets, its action is ignored
                obs, info = env.reset()
                r, term, trunc = 0.0, False, False
                n_resets += 1
            else:
                obs, r, term, trunc, info = env.step(actions[i])
                reasons += [info["termination_reason"]] if term else []
            ended[i] = term or trunc
            _same(i, t, obs, r, term, trunc, info, *out_v)
    return n_resets, reasons


def _same(i, t, obs, r, term, trunc, info, obs_v, r_v, term_v, trunc_v, info_v):
    where = f"sub-env {i}, step {t}"
    assert np.array_equal(obs, obs_v[i]), f"{where}: obs {obs} != {obs_v[i]}"
    assert r == r_v[i], f"{where}: reward {r} != {r_v[i]}"
    assert (term, trunc) == (bool(term_v[i]), bool(trunc_v[i])), where
    for key, value in info.items():
        assert info_v[f"_{key}"][i], f"{where}: info {key} not set"
        assert info_v[key][i] == value, f"{where}: info {key} {value} != {info_v[key][i]}"
    extra = {k for k in info_v if not k.startswith("_") and info_v[f"_{k}"][i]} - set(info)
    assert not extra, f"{where}: vector info has {extra} that the single env has not"


@pytest.mark.parametrize("scenario", [FLAT_NOISY, SWITCH, INDENT], ids=["flat_noisy", "switch", "indent"])
def test_sub_envs_equal_single_envs_across_autoreset(scenario):
    # 300 control steps per episode: 700 steps cross two autoresets of every sub-env
    assert _run_both(scenario, 3, 700, seed=11) == (6, [])


def test_every_profile_kind_equals_the_single_env():
    # the vector env evaluates each kind's array form (fti_env.wall_profile), the single env the scalar methods
    assert _run_both(PROFILES, len(PROFILES), 320, seed=4)[0] == len(PROFILES)


def test_env_arguments_reach_every_sub_env():
    kwargs = {"inner_loop": {"k_x_per_s": 40.0, "k_v_per_s": 200.0}, "x_dc_scale_m": 0.1, "de_f_cutoff_hz": 30.0,
              "smooth_weight": 0.5, "termination_penalty": 10.0}
    _run_both(SWITCH, 2, 120, seed=2, low=-0.3, high=0.3, **kwargs)


@pytest.mark.parametrize("normalize_obs", [False, True])
def test_v1_sub_envs_equal_single_v1_envs(normalize_obs):
    # v1's terminal reward (penalty + worst rest return) on early ends; its normalised observation
    n_resets, reasons = _run_both([FLAT_NOISY, SWITCH], 2, 350, seed=5, low=-1.0, high=1.0,
                                  env_id="FTI/ForceTracking-v1", normalize_obs=normalize_obs)
    assert reasons


def test_family_draws_per_sub_env():
    # random/train: each sub-env draws its own wall (any profile), k_e, f_d shape and sensor from seed s + i
    n_resets, _ = _run_both("random/train", 3, 250, seed=21)
    venv = ForceTrackingVectorEnv(3, scenario="random/train")
    venv.reset(seed=21)
    assert len({sc.to_config()["wall"]["x_e_m"] for sc in venv.scenarios}) == 3


def test_sub_envs_with_different_scenarios_and_terminations():
    # x_c up to 20 cm behind the wall (a < 0) ends episodes early (safety_limit); a > 0 lifts off (contact_lost)
    scenarios = [FLAT_NOISY, SWITCH, "paper/fig6"]
    n_resets, reasons = _run_both(scenarios, 3, 400, seed=3, low=-1.0, high=1.0)
    assert reasons and n_resets >= len(reasons)


def test_make_vec_uses_the_vector_entry_point():
    venv = gym.make_vec("FTI/ForceTracking-v0", num_envs=2, vectorization_mode="vector_entry_point",
                        scenario=FLAT_NOISY)
    assert isinstance(venv.unwrapped, ForceTrackingVectorEnv)
    assert venv.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP
    obs, _ = venv.reset(seed=5)
    assert obs.shape == (2, 11) and obs.dtype == np.float32
    assert venv.unwrapped.np_random_seed == (5, 6)
    assert venv.action_space.shape == (2, 1)
    obs, rew, term, trunc, info = venv.step(np.zeros((2, 1), np.float32))
    assert rew.shape == term.shape == trunc.shape == (2,)


def test_bad_input_is_rejected_before_any_work():
    with pytest.raises(ConfigError, match="num_envs"):
        ForceTrackingVectorEnv(0)
    with pytest.raises(ConfigError, match="one rate"):
        ForceTrackingVectorEnv(2, scenario=[FLAT_NOISY, {**FLAT_NOISY, "physics_hz": 4000}])
    with pytest.raises(ConfigError, match="spring"):
        ForceTrackingVectorEnv(1, scenario={**FLAT_NOISY, "wall": {**FLAT_NOISY["wall"], "contact": "mujoco"}})
    with pytest.raises(ConfigError, match="one entry per sub-env"):
        ForceTrackingVectorEnv(3, scenario=[FLAT_NOISY, FLAT_NOISY])
    venv = ForceTrackingVectorEnv(2, scenario=FLAT_NOISY)
    with pytest.raises(RuntimeError, match="before reset"):
        venv.step(np.zeros((2, 1)))
    venv.reset(seed=0)
    with pytest.raises(ValueError, match="shape"):
        venv.step(np.zeros((3, 1)))
    with pytest.raises(ValueError, match="finite"):
        venv.step(np.array([[0.0], [np.nan]]))
    with pytest.raises(ConfigError, match="seed"):
        venv.reset(seed=[1, 2, 3])
    with pytest.raises(ConfigError, match="options"):
        venv.reset(options={"scenaro": "paper/fig6"})
    before = venv.sources
    with pytest.raises(ConfigError, match="one rate"):
        venv.reset(options={"scenario": {**FLAT_NOISY, "control_hz": 250}})
    assert venv.sources is before  # nothing half-changed
