"""Gymnasium conventions on every registered id: finite observation bounds that hold at every step (on
passing and failing episodes), ``render_fps`` equal to the step rate, a vector entry point, ``human`` and
``depth_array`` rendering, and no "out of date" warning from a current id or from the envs' own code."""

import math
import warnings

import gymnasium as gym
import mujoco
import numpy as np
import pytest
from conftest import making, out_of_date, short_scenario
from gymnasium.utils.env_checker import check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env

import fti  # noqa: F401  (registers every id)
from fti_env import observation as obs_layout

IDS = ["FTI/ForceTracking-v0", "FTI/ForceTracking-v1", "FTI/GainTuning-v0", "FTI/GainTuning-v1",
       "FTI/Residual-v0", "FTI/Residual-v1"]
SHORT = short_scenario("paper/fig6", 0.3)
# the checkers' warnings this suite must never see: infinite bounds, render_fps, an out-of-date id
CHECKER_WARNINGS = r"(?is).*(infinit|render_fps|out of date)"


def test_the_ids_checked_here_are_registered():
    """(A new id joins IDS once it follows these conventions.)"""
    assert set(IDS) <= set(gym.registry)


def _make(env_id, **kwargs):
    with making(env_id):
        return gym.make(env_id, **kwargs)


# ---------------------------------------------------------------- checkers
@pytest.mark.parametrize("env_id", IDS)
def test_both_checkers_pass_without_bound_fps_or_version_warnings(env_id):
    env = _make(env_id, scenario=SHORT)
    with warnings.catch_warnings():
        warnings.filterwarnings("error", message=CHECKER_WARNINGS)
        check_env(env.unwrapped, skip_render_check=True)
        sb3_check_env(env.unwrapped, warn=True)
    space = env.observation_space
    assert np.all(np.isfinite(space.low)) and np.all(np.isfinite(space.high)) and np.all(space.low < space.high)


def test_an_infinite_bound_is_what_the_filter_turns_into_an_error():
    """The filter above catches the checker's warning on infinite bounds (so the test before can fail)."""
    from gymnasium.utils.env_checker import check_space_limit

    with warnings.catch_warnings():
        warnings.filterwarnings("error", message=CHECKER_WARNINGS)
        with pytest.raises(UserWarning, match="infinity"):
            check_space_limit(gym.spaces.Box(-np.inf, np.inf, (2,)), "observation")


# ---------------------------------------------------------------- the bounds and what bounds them
def test_the_arm_geometry_behind_the_bounds():
    """The shoulder, the reach and the speed bound of fti_env.observation, from the arm model itself."""
    from fti_env.arm import N_JOINTS, load_model
    from fti_env.force_tracking_v0 import MAX_JOINT_SPEED_RAD_S

    m = load_model()
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    anchors = np.array([d.xanchor[m.joint(f"j{i + 1}").id] for i in range(N_JOINTS)])
    np.testing.assert_allclose(anchors[:3], [[obs_layout.SHOULDER_X_M, 0.0, obs_layout.SHOULDER_Z_M]] * 3, atol=1e-12)
    # the chain's offsets: the tip's largest distance from each joint's anchor, and from the shoulder
    offsets = [np.linalg.norm(m.body(name).pos) for name in ("link4", "link5", "link6", "link7", "tool")]
    offsets.append(np.linalg.norm(m.site("tool_tip").pos))
    # joints 1-3 at the shoulder, 4 at link4, 5 at link5, 6 and 7 at link6 (link7 has no offset)
    levers = [sum(offsets)] * 3 + [sum(offsets[1:]), sum(offsets[2:]), sum(offsets[3:]), sum(offsets[3:])]
    assert sum(offsets) == pytest.approx(obs_layout.REACH_M, abs=1e-12)
    assert MAX_JOINT_SPEED_RAD_S * math.sqrt(sum(r * r for r in levers)) < obs_layout.SPEED_BOUND_M_PER_S
    # sampled poses and joint velocities below the limit: the tip within the reach, its speed within the bound
    rng = np.random.default_rng(0)
    site = m.site("tool_tip").id
    jac = np.zeros((3, m.nv))
    for _ in range(2000):
        d.qpos[:N_JOINTS] = rng.uniform(m.jnt_range[:N_JOINTS, 0], m.jnt_range[:N_JOINTS, 1])
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        tip = d.site_xpos[site]
        assert np.hypot(tip[0] - obs_layout.SHOULDER_X_M, tip[2] - obs_layout.SHOULDER_Z_M) <= obs_layout.REACH_M + 1e-12
        mujoco.mj_jacSite(m, d, jac, None, site)
        qdot = rng.normal(size=m.nv)
        qdot *= MAX_JOINT_SPEED_RAD_S / np.linalg.norm(qdot)
        assert np.abs(jac @ qdot).max() < obs_layout.SPEED_BOUND_M_PER_S


def test_the_validation_behind_the_bounds():
    """x_d, z_start and physics_hz are validated to the ranges the bounds assume; f_d to the arm's press limit."""
    from conftest import scenario_dict

    from fti_env.feasibility import MAX_PHYSICS_HZ, arm_press_limit_n
    from fti_env.motion import Motion
    from fti_env.scenario import Scenario
    from fti_env.validation import ConfigError

    assert obs_layout.MIN_CONTROL_PERIOD_S == 1.0 / MAX_PHYSICS_HZ
    assert arm_press_limit_n() < obs_layout.FORCE_BOUND_N
    lo, hi = obs_layout.Z_START_RANGE_M
    for z, ok in ((lo, True), (hi - 0.05, True), (lo - 1e-9, False), (hi + 1e-9, False)):
        cfg = {"length_m": 0.05, "z_start_m": z}
        if ok:
            Motion.from_config(cfg)
        else:
            with pytest.raises(ConfigError, match="z_start_m"):
                Motion.from_config(cfg)
    lo, hi = obs_layout.BOUNDS["x_d_m"]
    for x in (lo - 1e-9, hi + 1e-9):
        with pytest.raises(ConfigError, match="x_d_m"):
            Scenario.from_config(scenario_dict("paper/fig6", x_d_m=x))


def _failing_short(name="paper/fig6", **changes):
    return short_scenario(name, 0.6, **changes)


def _law_episode(env, law, scenario, seed=0):
    """Run a classical law on ``env`` asserting every observation is in the Box; the termination reason."""
    from baselines.registry import make_controller

    ctrl = make_controller(law)
    obs, info = env.reset(seed=seed, options={"scenario": scenario})
    ctrl.reset(env.unwrapped.dt, env.unwrapped.x_dc_scale_m)
    assert env.observation_space.contains(obs), obs
    while True:
        obs, _, term, trunc, info = env.step(ctrl.act(obs))
        assert env.observation_space.contains(obs), (obs, info["t_s"])
        if term or trunc:
            return info.get("termination_reason", "truncated")


def _action_episode(env, actions, seed=0):
    """Step ``actions(k)`` to the episode's end asserting every observation is in the Box; the reason."""
    obs, info = env.reset(seed=seed)
    assert env.observation_space.contains(obs), obs
    k = 0
    while True:
        obs, _, term, trunc, info = env.step(actions(k))
        assert env.observation_space.contains(obs), (k, obs)
        k += 1
        if term or trunc:
            return info.get("termination_reason", "truncated")


@pytest.mark.parametrize("env_id, kwargs", [
    ("FTI/ForceTracking-v0", {}), ("FTI/ForceTracking-v1", {}), ("FTI/ForceTracking-v1", {"normalize_obs": True}),
    ("FTI/ForceTracking-v0", {"x_dc_scale_m": 0.05}),
])
def test_plant_observations_stay_in_the_box(env_id, kwargs):
    env = _make(env_id, scenario=SHORT, **kwargs)
    reasons = [
        _law_episode(env, "lee_buss:paper", "paper/fig11"),  # the paper's gains hit the safety limit at once
        _law_episode(env, "lee_buss:tuned", SHORT),
        _law_episode(env, "pure_impedance:paper", _failing_short("paper/fig6", sensor={"noise_std_n": 3.0})),
        _action_episode(env, lambda k: np.array([-1.0], np.float32)),  # x_c deep in the wall
        _action_episode(env, lambda k: np.array([1.0 if k > 20 else -1.0], np.float32)),  # press, then pull away
        _action_episode(env, lambda k: np.array([(-1.0) ** k], np.float32)),  # bang-bang
    ]
    assert "safety_limit" in reasons[3:] and "truncated" in reasons  # failing and passing episodes both
    if not kwargs:  # the laws read SI observations at the default scale
        assert reasons[0] == "safety_limit" and reasons[1] == "truncated"


@pytest.mark.parametrize("env_id", ["FTI/ForceTracking-v1", "FTI/ForceTracking-v0"])
def test_the_fields_the_physics_does_not_bound_are_clipped_and_only_beyond_their_bounds(env_id):
    """f, e_f and de_f/dt beyond their bounds (a sensor spike, a derivative at an impact) are clipped, in
    the single env and in the vector env alike; inside them they are the values themselves."""
    from fti_env.vector_env import ForceTrackingVectorEnv

    env = gym.make(env_id, scenario=SHORT).unwrapped
    venv = ForceTrackingVectorEnv(2, scenario=SHORT)
    env.reset(seed=0)
    venv.reset(seed=0)
    idx = [obs_layout.IDX[f] for f in obs_layout.CLIPPED]
    low, high = env.observation_space.low[idx], env.observation_space.high[idx]
    for values, expected in (((12.5, -3.25, 1234.5), (12.5, -3.25, 1234.5)), ((1e6, 1e6, 1e12), high),
                             ((-1e6, -1e6, -1e12), low), ((9999.0, 19999.0, 2.5e9), (9999.0, 19999.0, 2.5e9))):
        env._sample.f_measured_n, env._e_f, env._de_f = values
        np.testing.assert_array_equal(env._observation()[idx], np.float32(expected))
        venv.f_meas[:], venv.e_f[:], venv.de_f[:] = values
        venv._write_obs(np.arange(2))
        np.testing.assert_array_equal(venv._observations()[:, idx], np.float32([expected] * 2))


@pytest.mark.parametrize("env_id, kwargs, actions, failing", [
    ("FTI/GainTuning-v0", {}, lambda k, rng: np.array([1, 1, -1], np.float32), True),  # the paper's gains
    ("FTI/GainTuning-v0", {}, lambda k, rng: rng.uniform(-1, 1, 3).astype(np.float32), False),
    ("FTI/GainTuning-v1", {}, lambda k, rng: np.ones(3, np.float32), True),  # the fastest loop
    ("FTI/GainTuning-v1", {}, lambda k, rng: rng.uniform(-1, 1, 3).astype(np.float32), False),
    ("FTI/Residual-v0", {"base": "lee_buss:paper"}, lambda k, rng: rng.uniform(-1, 1, 1).astype(np.float32), True),
    ("FTI/Residual-v0", {}, lambda k, rng: np.array([(-1.0) ** k], np.float32), False),
    ("FTI/Residual-v1", {}, lambda k, rng: np.ones(2, np.float32), True),  # the hardest push (safety 60 N below)
    ("FTI/Residual-v1", {}, lambda k, rng: rng.uniform(-1, 1, 2).astype(np.float32), False),
])
def test_decision_observations_stay_in_the_box(env_id, kwargs, actions, failing):
    scenario = (_failing_short("paper/fig9", safety_force_n=60.0) if env_id == "FTI/Residual-v1" and failing
                else _failing_short("paper/fig9"))
    env = _make(env_id, scenario=scenario, **kwargs)
    rng = np.random.default_rng(1)
    reasons = [_action_episode(env, lambda k: actions(k, rng), seed=s) for s in range(2)]
    if failing:
        assert "safety_limit" in reasons or "diverged" in reasons, reasons


@pytest.mark.parametrize("env_id", IDS)
def test_vector_observations_stay_in_the_box(env_id):
    with making(env_id):
        venv = gym.make_vec(env_id, num_envs=3, vectorization_mode="vector_entry_point",
                            scenario=_failing_short("paper/fig9"))
    single = _make(env_id, scenario=SHORT).observation_space
    assert venv.single_observation_space == single
    rng = np.random.default_rng(2)
    obs, _ = venv.reset(seed=0)
    ended = 0
    for k in range(30 if env_id == "FTI/Residual-v1" else 120):  # a Residual-v1 step can be a whole episode
        assert venv.observation_space.contains(obs) and all(single.contains(o) for o in obs), (k, obs)
        a = rng.uniform(-1, 1, venv.action_space.shape).astype(np.float32)
        a[0] = -1.0 if env_id.startswith("FTI/ForceTracking") else 1.0  # sub-env 0 fails
        obs, _, term, trunc, _ = venv.step(a)
        ended += int((term | trunc).sum())
    assert ended > 0
    venv.close()


# ---------------------------------------------------------------- render_fps
@pytest.mark.parametrize("env_id, kwargs, steps_per_frame", [
    ("FTI/ForceTracking-v0", {}, 1), ("FTI/ForceTracking-v1", {}, 1),
    ("FTI/GainTuning-v0", {"control_steps_per_decision": 10}, 10), ("FTI/GainTuning-v1", {}, 10),
    ("FTI/Residual-v0", {"control_steps_per_decision": 5}, 5), ("FTI/Residual-v1", {}, 1),
])
@pytest.mark.parametrize("control_hz", [500, 250])
def test_render_fps_is_the_step_rate(env_id, kwargs, steps_per_frame, control_hz):
    sc = short_scenario("paper/fig6", 0.4, control_hz=control_hz)
    env = _make(env_id, scenario=sc, **kwargs)
    assert env.metadata["render_fps"] == control_hz / steps_per_frame  # before the first reset, through wrappers
    env.reset(seed=0)
    assert env.metadata["render_fps"] == control_hz / steps_per_frame
    assert type(env.unwrapped).metadata["render_fps"] != 0  # the class keeps its default


def test_render_fps_follows_a_swapped_scenario():
    env = gym.make("FTI/ForceTracking-v0", scenario=SHORT)
    env.reset(seed=0, options={"scenario": short_scenario("paper/fig6", 0.4, control_hz=250)})
    assert env.metadata["render_fps"] == 250
    env.reset(seed=0, options={"scenario": SHORT})
    assert env.metadata["render_fps"] == 500


# ---------------------------------------------------------------- vector entry points
@pytest.mark.parametrize("env_id", IDS)
def test_every_id_has_a_vector_entry_point(env_id):
    assert gym.spec(env_id).vector_entry_point is not None


def _residual_v1_pairs(kwargs, scenario, n, seed, steps, actions):
    """The vector Residual-v1 and n single envs (seed s + i) side by side, across autoreset; the sub-env
    episodes ended and how."""
    with warnings.catch_warnings():
        warnings.simplefilter("error", DeprecationWarning)
        venv = gym.make_vec("FTI/Residual-v1", num_envs=n, vectorization_mode="vector_entry_point",
                            scenario=scenario, **kwargs)
    envs = [gym.make("FTI/Residual-v1", scenario=scenario, **kwargs).unwrapped for _ in range(n)]
    fv, iv = venv.reset(seed=seed)
    for i, e in enumerate(envs):
        f, info = e.reset(seed=seed + i)
        assert np.array_equal(f, fv[i])
        assert iv["f_true_n"][i] == info["f_true_n"]
    pending = [False] * n  # the sub-env ended last step: the vector env resets it in this one
    reasons = []
    for k in range(steps):
        a = actions(k)
        fv, rv, tv, trv, iv = venv.step(a)
        assert not trv.any()
        for i, e in enumerate(envs):
            if pending[i]:
                f, _ = e.reset()
                assert np.array_equal(fv[i], f) and rv[i] == 0.0 and not tv[i]
                pending[i] = False
                continue
            f, r, t, tr, info = e.step(a[i])
            assert np.array_equal(fv[i], f), (k, i)
            assert rv[i] == r and tv[i] == t and not tr, (k, i, rv[i], r)
            for key in ("reward_tracking", "reward_terminal", "f_true_n", "t_s", "push_factor", "boost_on", "x_dc_m"):
                assert iv[key][i] == info[key] and iv["_" + key][i], (k, i, key)
            if t:
                pending[i] = True
                reasons.append(info.get("termination_reason", "end"))
    return reasons


def test_residual_v1_sub_envs_equal_single_envs_with_a_horizon():
    rng = np.random.default_rng(3)
    reasons = _residual_v1_pairs({"horizon_s": 0.1}, "random/train", 3, 5, 80,
                                 lambda k: rng.uniform(-1, 1, (3, 2)).astype(np.float32))
    assert len(reasons) >= 3  # several episodes of several lengths


def test_residual_v1_sub_envs_equal_single_envs_to_the_end_and_on_failure():
    """Whole episodes (the rest played inside the last step), one sub-env pushed over its safety limit."""
    sc = short_scenario("paper/fig9", 0.4, safety_force_n=60.0)
    reasons = _residual_v1_pairs({}, sc, 3, 0, 40, lambda k: np.array([[1, 1], [0, 0], [-1, -1]], np.float32))
    assert "safety_limit" in reasons and "end" in reasons  # a failed episode and a full one


def test_residual_v1_without_boost_plays_each_episode_in_one_step():
    venv = gym.make_vec("FTI/Residual-v1", num_envs=2, vectorization_mode="vector_entry_point", scenario=SHORT,
                        boost=False)
    venv.reset(seed=0)
    _, _, terminated, _, info = venv.step(np.zeros((2, 2), np.float32))
    assert terminated.all() and np.allclose(info["t_s"], SHORT.duration_s)


# ---------------------------------------------------------------- rendering
@pytest.mark.parametrize("env_id, kwargs", [("FTI/ForceTracking-v0", {}), ("FTI/ForceTracking-v1", {}),
                                            ("FTI/GainTuning-v1", {})])
def test_depth_array_is_the_distance_from_the_camera(env_id, kwargs):
    env = _make(env_id, scenario=SHORT, render_mode="depth_array", width=160, height=120) \
        if env_id.startswith("FTI/ForceTracking") else _make(env_id, scenario=SHORT, render_mode="depth_array")
    env.reset(seed=0)
    try:
        depth = env.render()
    except Exception as exc:  # no GL context on this machine
        pytest.skip(f"no OpenGL for MuJoCo rendering (set MUJOCO_GL=egl and install libegl1): {exc}")
    h, w = (120, 160) if env_id.startswith("FTI/ForceTracking") else (480, 640)
    assert depth.shape == (h, w) and depth.dtype == np.float32
    assert np.all(np.isfinite(depth)) and depth.min() > 0 and depth.std() > 0.01  # metres, not a blank image
    assert depth.min() < 5.0  # the arm and the wall are a few metres at most from the side camera
    env.close()


@pytest.mark.parametrize("env_id", IDS)
def test_human_without_a_display_is_a_clear_error(env_id, monkeypatch):
    import sys

    if not sys.platform.startswith("linux"):
        pytest.skip("the display check is the X11 / Wayland environment of Linux")
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    with pytest.raises(RuntimeError, match=r"render_mode='human' .*no display was found"):
        _make(env_id, scenario=SHORT, render_mode="human")


class _FakeViewer:
    """What the env uses of MuJoCo's passive viewer handle, recording the calls."""

    def __init__(self, model, data):
        self.model, self.data, self.syncs, self.closed, self.running = model, data, 0, False, True
        self.cam = mujoco.MjvCamera()

    def is_running(self):
        return self.running

    def sync(self):
        self.syncs += 1

    def close(self):
        self.closed = True


@pytest.mark.parametrize("env_id", ["FTI/ForceTracking-v1", "FTI/GainTuning-v1"])
def test_human_syncs_mujocos_viewer_at_every_control_step(env_id, monkeypatch):
    """With a display (faked here, as is the viewer) the env opens launch_passive on its own model and data
    once, from the side camera, syncs it at reset and every control step, and closes it."""
    import mujoco.viewer

    opened = []
    monkeypatch.setenv("DISPLAY", ":0")
    monkeypatch.setattr(mujoco.viewer, "launch_passive", lambda m, d: opened.append(_FakeViewer(m, d)) or opened[-1])
    monkeypatch.setattr("time.sleep", lambda s: None)  # no real-time pacing in a test
    env = _make(env_id, scenario=SHORT, render_mode="human")
    env.reset(seed=0)
    plant = env.unwrapped if env_id.startswith("FTI/ForceTracking") else env.unwrapped.inner
    assert len(opened) == 1 and opened[0].model is plant.model and opened[0].data is plant.data
    assert opened[0].cam.fixedcamid == plant.model.camera("side").id and opened[0].syncs == 1
    env.step(np.zeros(env.action_space.shape, np.float32))
    steps = 1 if env_id.startswith("FTI/ForceTracking") else 10
    assert opened[0].syncs == 1 + steps and env.render() is None
    opened[0].running = False  # the user closed the window: the episode goes on without it
    env.step(np.zeros(env.action_space.shape, np.float32))
    env.close()
    assert len(opened) == 1 and opened[0].closed


@pytest.mark.parametrize("env_id", IDS)
def test_every_id_offers_human_rgb_and_depth(env_id):
    assert set(_make(env_id, scenario=SHORT).metadata["render_modes"]) == {"human", "rgb_array", "depth_array"}


# ---------------------------------------------------------------- ids and versions
@pytest.mark.parametrize("env_id", [i for i in IDS if not out_of_date(i)])  # the old ids' tests expect it
def test_current_ids_make_without_a_deprecation_warning(env_id):
    """Neither the id nor the envs' own code (a decision env builds its plant from the class) warns."""
    with warnings.catch_warnings():
        warnings.simplefilter("error", DeprecationWarning)
        gym.make(env_id, scenario=SHORT).reset(seed=0)
        gym.make_vec(env_id, num_envs=2, vectorization_mode="vector_entry_point", scenario=SHORT).reset(seed=0)
