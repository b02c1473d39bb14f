"""The surface task's classical baselines: the normal estimate, a 1-D law along it, and the privileged oracle."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest

import fti_env  # noqa: F401  (registers the ids)
from baselines.along_normal import DE_F_CUTOFF_HZ, AlongNormal, SurfaceController
from baselines.normal_estimate import NormalEstimate, model_tool_weight_n
from baselines.oracle import Oracle
from baselines.registry import CONTROLLERS, controller_names, make_controller
from baselines.surface_rollout import run_surface_episode
from fti_env.surface_tracking_v0 import SurfaceTrackingEnv

DT_S = 0.002
WEIGHT = np.array([0.0, 0.0, -0.8 * 9.81])  # the tool's weight in the uncompensated wrist reading


def unit(x):
    return x / np.linalg.norm(x, axis=-1, keepdims=True)


def synthetic(rng, n_rows):
    """Random outward normals n, sliding velocities v tangent to them, the wrist reading of a contact force
    f_n n - mu f_n v_hat plus the tool's weight, and nominal normals within 20 degrees of n."""
    n = unit(rng.normal(size=(n_rows, 3)))
    v = rng.normal(size=(n_rows, 3))
    v = 0.15 * unit(v - np.sum(v * n, axis=1, keepdims=True) * n)
    f_n, mu = rng.uniform(5.0, 80.0, n_rows), rng.uniform(0.0, 0.8, n_rows)
    reading = f_n[:, None] * n - (mu * f_n)[:, None] * unit(v) + WEIGHT
    axis = unit(np.cross(n, rng.normal(size=(n_rows, 3))))
    angle = rng.uniform(0.0, math.radians(20.0), n_rows)[:, None]
    nominal = n * np.cos(angle) + np.cross(axis, n) * np.sin(angle)  # n turned about an axis normal to it
    return n, v, reading, nominal


def tilted_plane(**over) -> dict:
    """A short plane scenario near today's wall, its normal tilted 0.2 rad from -x, a 10 mm standoff."""
    c, s = math.cos(0.2), math.sin(0.2)
    cfg = {"name": "test/tilted_plane",
           "surface": {"kind": "plane", "pose": {"position_m": [0.4, 0.0, 0.3],
                                                 "matrix": [[0.0, s, -c], [0.0, c, s], [1.0, 0.0, 0.0]]}},
           "stroke": {"kind": "straight", "length_m": 0.1, "speed_m_s": 0.1, "start_s": 0.3},
           "force": {"kind": "constant", "f_d_n": 30.0}, "x_d_depth_m": 0.01,
           "contact": {"stiffness": {"kind": "constant", "k_e_n_per_m": 1.0e4}},
           "initial": {"kind": "standoff", "standoff_m": 0.01}, "duration_s": 2.5}
    cfg.update(over)
    return cfg


# ---------------------------------------------------------------------- the estimate
def test_the_model_weight_is_the_tools():
    assert model_tool_weight_n() == pytest.approx(0.8 * 9.81, rel=1e-9)


def test_unfiltered_it_recovers_the_normal_of_a_wrench_with_friction():
    n, v, reading, nominal = synthetic(np.random.default_rng(0), 200)
    est = NormalEstimate(200, DT_S, tau_s=0.0)
    n_hat = est.update(reading, v, nominal)
    assert est.in_contact.all()
    assert np.max(np.abs(n_hat - n)) < 1e-12
    # the raw force direction is off by atan(mu): the friction removal is what recovers n
    assert np.max(np.degrees(np.arccos(np.clip(np.sum(unit(reading - WEIGHT) * n, axis=1), -1, 1)))) > 20.0


def test_without_removing_the_weight_it_would_be_wrong():
    n, v, reading, nominal = synthetic(np.random.default_rng(1), 50)
    wrong = NormalEstimate(50, DT_S, tau_s=0.0, tool_weight_n=0.0).update(reading, v, nominal)
    assert np.max(np.abs(wrong - n)) > 1e-2


def test_out_of_contact_it_falls_back_to_the_nominal_normal():
    rng = np.random.default_rng(2)
    n, v, reading, nominal = synthetic(rng, 6)
    reading[3:] = WEIGHT + rng.normal(scale=0.5, size=(3, 3))  # rows 3-5: free space, below 3 N
    reading[2] = WEIGHT + 40.0 * -nominal[2]  # row 2: a force pointing into the part (no surface gives it)
    est = NormalEstimate(6, DT_S, tau_s=0.0)
    n_hat = est.update(reading, v, 2.0 * nominal)  # the nominal normal need not be unit
    assert est.in_contact.tolist() == [True, True, False, False, False, False]
    assert np.allclose(n_hat[2:], nominal[2:], atol=1e-12)
    assert np.allclose(n_hat[:2], n[:2], atol=1e-12)


def test_the_filter_is_first_order_with_the_documented_time_constant():
    rng = np.random.default_rng(3)
    n, v, reading, nominal = synthetic(rng, 1)
    tau = 0.02
    est = NormalEstimate(1, DT_S, tau_s=tau)
    free = WEIGHT[None, :].copy()
    est.update(free, v, nominal)  # starts at its target: the nominal normal
    assert np.allclose(est.n_hat, unit(nominal), atol=1e-15)
    angle0 = math.acos(float(unit(nominal)[0] @ n[0]))
    steps = 10
    for _ in range(steps):
        est.update(reading, v, nominal)
    angle = math.acos(min(1.0, float(est.n_hat[0] @ n[0])))
    # a small-angle normalised lerp: the angle shrinks by about (1 - alpha) a step, exp(-T / tau)
    assert angle == pytest.approx(angle0 * math.exp(-steps * DT_S / tau), rel=0.05)
    assert np.linalg.norm(est.n_hat[0]) == pytest.approx(1.0, abs=1e-12)


def test_rows_are_independent():
    rng = np.random.default_rng(4)
    n_rows, steps = 5, 30
    seq = [synthetic(rng, n_rows) for _ in range(steps)]
    for k in range(10, 20):  # rows 1 and 3 leave contact for a while
        seq[k][2][[1, 3]] = WEIGHT
    together = NormalEstimate(n_rows, DT_S)
    out = np.array([together.update(r, v, nom).copy() for _, v, r, nom in seq])
    for row in range(n_rows):
        alone = NormalEstimate(1, DT_S)
        one = np.array([alone.update(r[row:row + 1], v[row:row + 1], nom[row:row + 1])[0].copy()
                        for _, v, r, nom in seq])
        assert np.array_equal(one, out[:, row])


def test_on_the_env_it_starts_at_the_nominal_normal_with_the_weight_removed():
    for compensated, weight in ((False, None), (True, 0.0)):
        env = SurfaceTrackingEnv(tilted_plane(), gravity_compensation=compensated)
        obs, _ = env.reset(seed=0)  # in free space, at rest, an ideal sensor
        est = NormalEstimate(1, env.dt, tool_weight_n=weight)
        assert np.allclose(est.contact_force(obs[None, 0:3]), 0.0, atol=1e-3)
        est.update(obs[None, 0:3], obs[None, 9:12], obs[None, 18:21])
        assert not est.in_contact[0]
        assert np.allclose(est.n_hat[0], obs[18:21], atol=1e-6)


def test_in_steady_contact_the_wrist_reads_the_normal_force():
    env = SurfaceTrackingEnv("surface/plane_fig6")
    env.reset(seed=0)
    for _ in range(200):
        obs, _, _, _, info = env.step(np.array([-0.02, 0.0, 0.0], np.float32))
    assert info["f_n_true_n"] > 100.0
    f_c = NormalEstimate(1, env.dt).contact_force(obs[None, 0:3])[0]
    assert f_c @ info["normal_true"] == pytest.approx(info["f_n_true_n"], rel=0.02)


# ---------------------------------------------------------------------- a 1-D law along it
def one_d_specs():
    """Every 1-D law's presets, the paper's law first."""
    specs = sorted(f"{name}:{p}" for name, cls in CONTROLLERS.items() for p in cls.presets())
    return sorted(specs, key=lambda s: not s.startswith("lee_buss:"))


def surface_obs_from_1d(o1, a_last, x_e_m, depth_m):
    """The surface observation of a plane with outward normal -x at x = x_e_m (today's wall), with the
    tool's weight in the reading, from a 1-D observation: force (-f, 0, -m g), tool (x, 0, s), path point
    (x_e, 0, s), tangent +z, normal -x."""
    o = np.zeros(26, np.float32)
    o[0:3] = [-o1[0], 0.0, WEIGHT[2]]
    o[6:9] = [o1[4], 0.0, o1[6]]
    o[9:12] = [o1[5], 0.0, o1[7]]
    o[12:15] = [x_e_m, 0.0, o1[6]]
    o[15:18] = [0.0, 0.0, 1.0]
    o[18:21] = [-1.0, 0.0, 0.0]
    o[21] = o1[1]
    o[22:25] = [a_last, 0.0, 0.0]
    o[25] = o1[10]
    return o


# lee_buss:paper diverges in the sampled loop from its first step (docs/sampled_stability.md): the tool
# leaves the wall at speed, where the estimate's friction removal (which assumes a tangent velocity) tilts it
@pytest.mark.parametrize("spec", [s for s in one_d_specs() if s != "lee_buss:paper"])
def test_on_a_plane_with_normal_x_it_is_the_1d_law(spec):
    """paper/fig6's first 0.5 s (the contact and the press before the move) and 0.2 s of the move: the
    wrapper, fed the same observations as surface observations, sends the 1-D law's actions along +x."""
    env = gym.make("FTI/ForceTracking-v0", scenario="paper/fig6").unwrapped
    assert env.de_f_cutoff_hz == DE_F_CUTOFF_HZ  # the derivative the wrapper copies
    law = make_controller(spec)
    wrapped = make_controller(spec + "@surface")
    assert isinstance(wrapped, AlongNormal) and type(wrapped.law) is type(law)
    obs, _ = env.reset(seed=0)
    x_e = env.scenario.wall.surface_m(0.0)
    depth = env.scenario.x_d_m - x_e
    law.reset(env.dt, env.x_dc_scale_m)
    wrapped.reset(env.dt, env.x_dc_scale_m, depth)
    a_last = 0.0
    for k in range(350):
        a1 = law.act(obs)
        a3 = wrapped.act(surface_obs_from_1d(obs, a_last, x_e, depth))
        # the only differences: float32 rounding of x - x_e and of f (|a| <= 1)
        assert np.allclose(a3, [a1[0], 0.0, 0.0], atol=2e-6), (k, a1, a3)
        assert wrapped.obs_1d[3] == pytest.approx(obs[3], rel=1e-3, abs=1e-2)  # de_f/dt, the same definition
        obs, _, terminated, truncated, _ = env.step(a1)
        a_last = float(a1[0])
        assert not (terminated or truncated)


def test_a_law_pushes_along_the_estimate_only():
    rng = np.random.default_rng(5)
    n, v, reading, nominal = synthetic(rng, 1)
    ctrl = make_controller("lee_buss:tuned@surface")
    ctrl.reset(DT_S, 0.2, 0.01)
    o = np.zeros(26, np.float32)
    o[0:3], o[9:12], o[18:21], o[21] = reading[0], v[0], nominal[0], 60.0
    o[6:9] = o[12:15] = [0.4, 0.0, 0.4]
    o[15:18] = unit(v)[0]
    along = []
    for _ in range(5):
        a = ctrl.act(o)
        along.append(float(a @ -ctrl.n_hat))
        assert np.allclose(a, along[-1] * -ctrl.n_hat, atol=1e-7)  # no tangential part
    assert np.allclose(ctrl.n_hat, n[0], atol=1e-3)
    # f = f_n < f_d = 60 N: the law pushes further in each step (x_dc along the inward normal decreases)
    assert np.all(np.diff(along) < 0.0)


def test_the_registry_names_the_surface_controllers():
    names = controller_names()
    assert "oracle:default" in names and "lee_buss:tuned@surface" in names
    assert all(f"{s}@surface" in names for s in one_d_specs())
    assert isinstance(make_controller("oracle:default"), Oracle)
    assert isinstance(make_controller("seraji_colbaugh:tuned@surface"), SurfaceController)


# ---------------------------------------------------------------------- the oracle and privileged info
class _Spy(AlongNormal):
    """A law that fails if anything passes it info."""

    def observe_info(self, info):
        raise AssertionError("a non-privileged controller was given info")


def test_only_the_oracle_reads_info():
    env = SurfaceTrackingEnv("surface/train")
    spy = _Spy(make_controller("lee_buss:tuned"))
    run_surface_episode(env, spy, seed=0, max_steps=20)

    class Counting(Oracle):
        calls = 0

        def observe_info(self, info):
            Counting.calls += 1
            super().observe_info(info)

    ep = run_surface_episode(env, Counting(), seed=0, max_steps=20)
    assert Counting.calls == ep["steps"] == 20
    assert [s for s in controller_names() if getattr(make_controller(s), "privileged", False)] == ["oracle:default"]
    with pytest.raises(RuntimeError, match="observe_info"):
        o = Oracle()
        o.reset(DT_S, 0.2, 0.01)
        o.act(np.zeros(26, np.float32))


@pytest.mark.parametrize("seed", [0, 3])
def test_the_oracle_scores_above_the_laws_along_the_estimate(seed):
    """1.5 s of two surface/train draws (a free-space start each): the laws track along their estimate, below
    the oracle."""
    env = SurfaceTrackingEnv("surface/train")
    oracle = run_surface_episode(env, make_controller("oracle:default"), seed=seed, max_steps=750)
    assert oracle["termination_reason"] is None and oracle["score"] > 80.0
    for spec in ("lee_buss:tuned@surface", "seraji_colbaugh:tuned@surface"):
        law = run_surface_episode(env, make_controller(spec), seed=seed, max_steps=750)
        assert law["score"] < oracle["score"], spec
        assert law["score"] > 60.0, spec
