"""FTI/SurfaceTracking-v0: API checks, determinism, pickling, row independence, today's task as its special
case, friction, the approach from free space, the wrist wrench, and the families' coverage."""

from __future__ import annotations

import copy
import pickle
import warnings

import gymnasium as gym
import numpy as np
import pytest

import fti_env  # noqa: F401  (registers the ids)
from fti_env.surface_scenario import SurfaceScenario, load_surface_scenario
from fti_env.surface_tracking_v0 import SurfaceTrackingEnv, SurfaceTrackingVectorEnv
from fti_env.validation import ConfigError

ENV_ID = "FTI/SurfaceTracking-v0"
PLANE_POSE = {"position_m": [0.4, 0.0, 0.3], "matrix": [[0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]]}


def plane_case(**over) -> dict:
    """A short plane scenario at today's wall (normal -x at x = 0.4 m): 0.1 m up at 0.1 m/s peak."""
    cfg = {"name": "test/plane", "surface": {"kind": "plane", "pose": PLANE_POSE},
           "stroke": {"kind": "straight", "length_m": 0.1, "speed_m_s": 0.1, "start_s": 0.3},
           "force": {"kind": "constant", "f_d_n": 30.0}, "x_d_depth_m": 0.01,
           "contact": {"stiffness": {"kind": "constant", "k_e_n_per_m": 1.0e4}},
           "duration_s": 2.5}
    for key, value in over.items():
        if isinstance(value, dict) and isinstance(cfg.get(key), dict):
            cfg[key] = {**cfg[key], **value}
        else:
            cfg[key] = value
    return cfg


def rollout(env, n, seed=0, actions=None):
    obs, info = env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    out = [obs]
    rewards = []
    for k in range(n):
        a = rng.uniform(-0.05, 0.05, env.action_space.shape).astype(np.float32) if actions is None else actions[k]
        obs, r, te, tr, _ = env.step(a)
        out.append(obs)
        rewards.append(r)
        if np.any(te) or np.any(tr):
            break
    return np.array(out), np.array(rewards)


# ---------------------------------------------------------------------- API
def test_gymnasium_env_checker_passes_without_bound_warnings():
    from gymnasium.utils.env_checker import check_env

    env = gym.make(ENV_ID, scenario="surface/train")
    with warnings.catch_warnings():
        warnings.filterwarnings("error", message=".*(infinity|too low|too high|out of date).*")
        check_env(env.unwrapped, skip_render_check=True)
    assert env.metadata["render_fps"] == 500  # one frame per control step


def test_sb3_env_checker_passes():
    sb3 = pytest.importorskip("stable_baselines3.common.env_checker")
    env = SurfaceTrackingEnv(plane_case())
    with warnings.catch_warnings():
        warnings.filterwarnings("error", message=".*(infinity|too low|too high).*")
        sb3.check_env(env, warn=True)


def test_make_vec_builds_the_native_vector_env():
    vec = gym.make_vec(ENV_ID, num_envs=2, vectorization_mode="vector_entry_point", scenario=plane_case())
    assert isinstance(vec.unwrapped if hasattr(vec, "unwrapped") else vec, SurfaceTrackingVectorEnv)
    obs, _ = vec.reset(seed=0)
    assert obs.shape == (2, 26) and obs.dtype == np.float32
    obs, r, _, _, info = vec.step(np.zeros((2, 3), np.float32))
    assert r.shape == (2,) and info["f_n_true_n"].shape == (2,) and info["_f_n_true_n"].all()


def test_reward_is_the_sum_of_its_terms_and_the_observation_is_finite():
    env = SurfaceTrackingEnv("surface/train")
    env.reset(seed=3)
    for _ in range(50):
        obs, r, te, tr, info = env.step(env.action_space.sample())
        assert np.all(np.isfinite(obs))
        assert r == pytest.approx(info["reward_force"] + info["reward_smooth"] + info["reward_terminal"], abs=1e-12)
        if te or tr:
            break


def test_bad_actions_and_calls_are_refused():
    env = SurfaceTrackingEnv(plane_case())
    with pytest.raises(RuntimeError, match="before reset"):
        env.step(np.zeros(3))
    env.reset(seed=0)
    for bad in (np.zeros(2), np.array([np.nan, 0, 0]), np.array([True, False, True]), "abc"):
        with pytest.raises(ValueError, match="action"):
            env.step(bad)
    _, _, _, _, info = env.step(np.array([2.0, 0.0, 0.0]))
    assert info["action_clipped"] and info["x_dc_m"][0] == pytest.approx(0.2)


# ---------------------------------------------------------------------- the N-row contract
def test_two_envs_with_the_same_seed_give_the_same_bits():
    a, ra = rollout(SurfaceTrackingEnv("surface/train"), 150, seed=11)
    b, rb = rollout(SurfaceTrackingEnv("surface/train"), 150, seed=11)
    assert np.array_equal(a, b) and np.array_equal(ra, rb)
    c, _ = rollout(SurfaceTrackingEnv("surface/train"), 150, seed=12)
    assert not np.array_equal(a[:5], c[:5])  # another seed is another draw


def test_pickled_and_copied_envs_start_again_identically():
    env = SurfaceTrackingEnv("surface/train", gravity_compensation=True)
    first, _ = rollout(env, 40, seed=5)
    for clone in (pickle.loads(pickle.dumps(env)), copy.deepcopy(env)):
        again, _ = rollout(clone, 40, seed=5)
        assert np.array_equal(first, again)


def test_a_row_does_not_depend_on_n_or_its_neighbours_and_the_single_env_is_row_one():
    """Row 0 of 1 and of 3 rows, and row 1 of 3 against 1 row seeded like it, bit for bit; the single env
    with the same seed gives the same observations."""
    rng = np.random.default_rng(0)
    acts = rng.uniform(-0.05, 0.05, (80, 3, 3)).astype(np.float32)
    scen = ["surface/train", plane_case(sensor_delay_steps=2, contact={"mu": 0.3, "stiffness": {"kind": "constant", "k_e_n_per_m": 1.0e4}}), "surface/test"]
    three = SurfaceTrackingVectorEnv(3, scenario=scen)
    o3 = [three.reset(seed=7)[0]]
    for a in acts:
        o3.append(three.step(a)[0])
    o3 = np.array(o3)
    for row in (0, 1):
        one = SurfaceTrackingVectorEnv(1, scenario=[scen[row]])
        o1 = [one.reset(seed=7 + row)[0]]
        for a in acts:
            o1.append(one.step(a[row:row + 1])[0])
        assert np.array_equal(np.array(o1)[:, 0], o3[:, row]), row
    single = SurfaceTrackingEnv(scen[0])
    s = [single.reset(seed=7)[0]]
    for a in acts:
        s.append(single.step(a[0])[0])
    assert np.array_equal(np.array(s), o3[:, 0])


# ---------------------------------------------------------------------- physics
def test_the_special_case_reproduces_todays_forces_on_paper_fig6():
    """A plane with normal -x at today's wall, mu = 0, no delay, a contact start and the same 0.4 m move up:
    today's FTI/ForceTracking-v0 actions of lee_buss:tuned on paper/fig6, replayed along x, give today's true
    force within 1e-3 N over the first 3 s (measured: 3.1e-4 N over the whole 10 s; the sources of the
    difference: the spring acts at the sphere's centre instead of its tip, and the tip's and the centre's
    positions differ at second order in the tool's small tilt)."""
    from baselines.registry import make_controller

    ref = gym.make("FTI/ForceTracking-v0", scenario="paper/fig6").unwrapped
    law = make_controller("lee_buss:tuned")
    obs, info = ref.reset(seed=0)
    law.reset(ref.dt, ref.x_dc_scale_m)
    actions, f_ref = [], [info["f_true_n"]]
    for _ in range(1500):
        a = law.act(obs)
        actions.append(float(np.asarray(a)[0]))
        obs, _, _, _, info = ref.step(a)
        f_ref.append(info["f_true_n"])
    env = SurfaceTrackingEnv("surface/plane_fig6")
    _, info = env.reset(seed=0)
    f = [info["f_n_true_n"]]
    for a in actions:
        _, _, te, tr, info = env.step(np.array([a, 0.0, 0.0], np.float32))
        assert not (te or tr)
        f.append(info["f_n_true_n"])
    f, f_ref = np.array(f), np.array(f_ref)
    assert f_ref[-1] == pytest.approx(50.0, abs=0.5)  # the law tracks f_d = 50 N there
    assert np.max(np.abs(f - f_ref)) < 1e-3


def test_friction_opposes_sliding_with_magnitude_mu_f_n():
    mu = 0.5
    v_eps = 0.01
    env = SurfaceTrackingEnv(plane_case(contact={"mu": mu, "friction_v_eps_m_s": v_eps}, stroke={"speed_m_s": 0.2}))
    obs, info = env.reset(seed=0)
    checked = 0
    for _ in range(1000):
        obs, _, te, _, info = env.step(np.zeros(3, np.float32))
        assert not te
        n = info["normal_true"]
        v = obs[9:12].astype(float)
        v_t = v - np.dot(v, n) * n
        f_t, f_n = info["friction_n"], info["f_n_true_n"]
        if f_n > 1.0 and np.linalg.norm(v_t) > 7 * v_eps:  # sliding well beyond the regularisation speed
            checked += 1
            assert np.dot(f_t, v_t) < -0.999 * np.linalg.norm(f_t) * np.linalg.norm(v_t)  # against the sliding
            assert 0.98 * mu * f_n <= np.linalg.norm(f_t) <= mu * f_n * (1 + 1e-12)
            assert abs(np.dot(f_t, n)) < 1e-9  # tangential
    assert checked > 50


def test_a_free_space_start_reaches_contact():
    env = SurfaceTrackingEnv(plane_case(initial={"kind": "standoff", "standoff_m": 0.01}))
    _, info = env.reset(seed=0)
    assert info["f_n_true_n"] == 0.0 and info["penetration_m"] == pytest.approx(-0.01, abs=1e-6)  # IK to 1e-6 m
    for k in range(250):
        _, _, te, _, info = env.step(np.zeros(3, np.float32))
        assert not te
        if info["f_n_true_n"] > 0.0:
            break
    else:
        pytest.fail("no contact within 0.5 s")
    assert k > 0  # the approach took time


@pytest.mark.parametrize("compensated", [False, True])
def test_the_wrist_reads_the_tools_weight_in_free_space(compensated):
    env = SurfaceTrackingEnv(plane_case(initial={"kind": "standoff", "standoff_m": 0.02}),
                             gravity_compensation=compensated)
    obs, _ = env.reset(seed=0)
    weight = np.array([0.0, 0.0, 0.0 if compensated else -0.8 * 9.81])
    assert np.allclose(obs[0:3], weight, atol=1e-3)
    if compensated:
        assert np.allclose(obs[3:6], 0.0, atol=1e-4)
    else:  # the weight's torque about the wrist: the tool's centre of mass 0.02 m out along the tool (world +x)
        assert np.allclose(obs[3:6], [0.0, 0.8 * 9.81 * 0.02, 0.0], atol=1e-3)


def test_the_sensor_delay_shifts_the_observed_wrench():
    base = plane_case()
    rows = SurfaceTrackingVectorEnv(2, scenario=[base, plane_case(sensor_delay_steps=3)])
    obs = [rows.reset(seed=0)[0]]
    for _ in range(20):
        obs.append(rows.step(np.zeros((2, 3), np.float32))[0])
    obs = np.array(obs)
    assert np.array_equal(obs[10:, 1, :6], obs[7:-3, 0, :6])
    assert not np.array_equal(obs[10:, 1, :6], obs[10:, 0, :6])


# ---------------------------------------------------------------------- scenarios
@pytest.mark.parametrize("name", ["surface/train", "surface/test"])
def test_a_family_draw_has_every_surface_kind_friction_and_delay(name):
    fam = load_surface_scenario(name)
    rng = np.random.default_rng(0)
    draws = [fam.sample(rng) for _ in range(30)]
    kinds = {getattr(sc.nominal, "base", sc.nominal).kind for sc in draws}
    assert kinds == {"plane", "cylinder", "sphere", "freeform"}
    assert any(sc.mu > 0 for sc in draws) and any(sc.sensor_delay_steps > 0 for sc in draws)
    assert any(sc.initial == "standoff" for sc in draws) and any(hasattr(sc.nominal, "features") for sc in draws)


def test_the_test_family_is_wider_than_the_train_family_on_every_axis():
    train, test = (load_surface_scenario(f"surface/{n}").ranges for n in ("train", "test"))
    for key, r in train.items():
        if isinstance(r, tuple) and len(r) == 2 and not isinstance(r[0], str):
            lo, hi = test[key]
            if r[0] == r[1] and lo == hi:  # a fixed size (the jitter's half width): larger
                assert lo > r[0], key
            else:
                assert lo <= r[0] and hi >= r[1] and (lo, hi) != r, key


@pytest.mark.parametrize("over, message", [
    ({"sensor_delay_steps": 1250}, r"sensor_delay_steps: must be <= 50, got 1250"),
    ({"sensor_delay_steps": 30, "duration_s": 0.05}, r"sensor_delay_steps: 30 is not shorter than the episode \(25"),
    ({"initial": {"kind": "standoff", "standoff_m": 0.05}}, r"initial.standoff_m: must be <= 0.03, got 0.05"),
    ({"force": {"kind": "constant", "f_d_n": 400.0}}, r"force: max f_d 400 N must be below safety_force_n = 300 N"),
    ({"stroke": {"speed_m_s": 0.01}}, r"stroke: the motion ends at 19.05 s .* after duration_s = 2.5 s"),
    ({"contact": {"mu": 0.6, "friction_v_eps_m_s": 0.001}}, r"contact.friction_v_eps_m_s: 0.001 m/s .* above the bound 1"),
    ({"surface": {"kind": "cylinder", "radius_m": 0.019, "side": "concave", "pose": PLANE_POSE},
      "surface_error": {"curvature_scale": 0.5}, "stroke": {"length_m": 0.004, "speed_m_s": 0.01}},
     r"surface: along the path the true surface's concave radius 0.0095 m is not above the tool radius 0.01 m"),
    ({"surface": {"kind": "plane", "pose": {"position_m": [0.9, 0.0, 0.3], "matrix": PLANE_POSE["matrix"]}}},
     r"out of the arm's reach"),
])
def test_infeasible_scenarios_are_refused_naming_field_value_and_bound(over, message):
    with pytest.raises(ConfigError, match=message):
        SurfaceScenario.from_config(plane_case(**over))


def test_the_contact_uses_each_rows_true_surface_within_the_compiled_tolerance():
    """The contact kernel's compiled query (fti_env.surfaces.compiled) against the numpy reference query of
    each row's own true surface at the tool sphere's centre, on rows of every kind, after some steps."""
    n = 12
    vec = SurfaceTrackingVectorEnv(n, scenario="surface/train")
    vec.reset(seed=3)
    task = vec.task
    kinds = set()
    for _ in range(30):
        _, _, _, _, info = vec.step(np.zeros((n, 3), np.float32))
        for i in range(n):
            q = task.true[i].query(task.physics.site_xpos[i, task.center])
            assert np.max(np.abs(info["closest_true_m"][i] - q.closest_m[0])) < 1e-12
            assert np.max(np.abs(info["normal_true"][i] - q.normal[0])) < 1e-12
            kinds.add(task.true[i].kind)
    assert kinds == {"plane", "cylinder", "sphere", "freeform"}
