"""The classical laws on rows: checked against computations they do not share (the paper's steady states on the
ideal 1-DoF plant, a first step by hand), and row independence: a row's actions and trace never depend on N or
on the other rows (each row alone and in a batch with random neighbours: identical bits)."""

import math

import numpy as np
import pytest
from scipy.signal import cont2discrete

from baselines.controller import unit_action
from baselines.lee_buss import LeeBuss, LeeBussGains
from baselines.pure_impedance import PureImpedance, PureImpedanceGains
from baselines.registry import CONTROLLERS
from fti_env.ideal_plant import IdealPlant
from fti_env.observation import IDX, SIZE

DT_S, SCALE_M = 0.002, 0.2  # the env's 500 Hz control period and action scale


def _run(ctrl, plant, n_steps):
    obs = plant.reset()
    ctrl.reset(plant.dt, plant.x_dc_scale_m)
    for _ in range(n_steps):
        obs = plant.step(ctrl.act(obs))
    return obs


@pytest.mark.parametrize("k_e", [3e3, 1e4])
def test_lee_buss_steady_state_error_is_f_d_over_k0_k_f_plus_1(k_e):
    """Eq. (13): e_ss = f_d / (k0 k_f + 1), whatever k_e; k0 k_f = 10 and b = 1000 are stable sampled at 500 Hz."""
    gains = LeeBussGains(m_kg=1.0, b_n_s_per_m=1000.0, k0_n_per_m=1e3, k_f=1e-2, k_v_s=0.0)
    obs = _run(LeeBuss(gains), IdealPlant(k_e, 50.0, 0.42, x_e_m=0.4), 3000)
    assert obs[IDX["e_f_n"]] == pytest.approx(50.0 / 11.0, abs=1e-3)


def test_pure_impedance_steady_force_is_eq_5():
    """Eq. (5): f_ss = k k_e / (k + k_e) (x_d - x_e) = 18.18 N for the paper's Fig. 5 (whatever f_d)."""
    obs = _run(PureImpedance(PureImpedanceGains()), IdealPlant(1e4, 50.0, 0.42, x_e_m=0.4), 3000)
    assert obs[IDX["f_n"]] == pytest.approx(1e3 * 1e4 / 1.1e4 * 0.02, abs=1e-3)


def test_lee_buss_first_step_by_hand():
    """The filter starts at rest at x_dc = x_d - x; one ZOH period (scipy's) of m x'' + b x' = w with
    w = f - k0 (k_f e_f + k_v de_f/dt); the action is x_dc / 0.2 m, and k(t) = k0 alpha / x_dc."""
    g = LeeBussGains(m_kg=1.0, b_n_s_per_m=400.0, k0_n_per_m=1e3, k_f=2e-3, k_v_s=1e-4)
    obs = np.zeros(SIZE, np.float32)
    obs[[IDX["f_n"], IDX["e_f_n"], IDX["de_f_dt_n_per_s"], IDX["x_m"], IDX["x_d_m"]]] = [30.0, 20.0, -500.0, 0.405, 0.42]
    ctrl = LeeBuss(g)
    ctrl.reset(DT_S, SCALE_M)
    action = ctrl.act(obs)
    alpha = 2e-3 * 20.0 + 1e-4 * -500.0
    w = 30.0 - 1e3 * alpha
    ad, bd, *_ = cont2discrete((np.array([[0.0, 1.0], [0.0, -400.0]]), np.array([[0.0], [1.0]]), np.eye(2),
                                np.zeros((2, 1))), DT_S, method="zoh")
    x_dc = ad[0, 0] * float(np.float32(0.42) - np.float32(0.405)) + bd[0, 0] * w
    assert ctrl.x_dc[0] == pytest.approx(x_dc, rel=1e-9)
    assert action.shape == (1,) and action.dtype == np.float32 and action[0] == np.float32(x_dc / SCALE_M)
    trace = ctrl.trace()
    assert trace["alpha"] == pytest.approx(alpha, rel=1e-12)
    assert trace["k_t_n_per_m"] == pytest.approx(1e3 * alpha / x_dc, rel=1e-9)


def test_actions_clip_to_the_unit_range_and_nan_gives_minus_one():
    got = unit_action(np.array([0.5, -0.3, math.nan, math.inf, -math.inf, -0.0]), SCALE_M)
    assert got.dtype == np.float32 and got.tolist() == [1.0, -1.0, -1.0, 1.0, -1.0, 0.0]
    assert math.copysign(1.0, got[-1]) == -1.0


def _specs():
    """Every law with every preset, and Euler filters where a law has the option."""
    out = []
    for name, cls in CONTROLLERS.items():
        for preset, g in cls.presets().items():
            out.append(pytest.param(cls, g, id=f"{name}:{preset}"))
        if "discretization" in g.to_dict():
            out.append(pytest.param(cls, g.replace(discretization="euler"), id=f"{name}:euler"))
    return out


def _obs_stream(rng, steps: int) -> np.ndarray:
    """One row's float32 observations: a force near f_d = 50 N with noise and steps, contact positions."""
    o = np.zeros((steps, SIZE), np.float32)
    f = 50.0 + 20.0 * np.cumsum(rng.normal(size=steps)) / np.sqrt(steps) + rng.normal(size=steps)
    f[rng.random(steps) < 0.05] = 0.0  # contact lost now and then
    o[:, IDX["f_n"]], o[:, IDX["f_d_n"]] = f, 50.0
    o[:, IDX["e_f_n"]] = 50.0 - f
    o[:, IDX["de_f_dt_n_per_s"]] = np.gradient(50.0 - f) / DT_S
    o[:, IDX["x_m"]] = 0.4 + 1e-4 * rng.normal(size=steps)
    o[:, IDX["x_d_m"]] = 0.41
    return o


@pytest.mark.parametrize("cls, gains", _specs())
def test_a_row_does_not_depend_on_n_or_its_neighbours(cls, gains):
    """Row r of a batch of 5 (random neighbours, random subsets acting each step, resets mid-stream) gives the
    bits it gives alone (N = 1) on the same observations, acting and resetting at the same steps."""
    steps, n, r = 120, 5, 2
    rng = np.random.default_rng(3)
    obs = np.stack([_obs_stream(rng, steps) for _ in range(n)], axis=1)  # (steps, n, SIZE)
    acting = rng.random((steps, n)) < 0.8
    acting[:, r] = True
    reset_at = {40, 90}
    batch, alone = cls(gains, num_envs=n), cls(gains)
    batch.reset(DT_S, SCALE_M)
    alone.reset(DT_S, SCALE_M)
    row0 = np.zeros(1, np.int64)
    for t in range(steps):
        if t in reset_at:
            batch.reset_rows(np.array([0, r]), DT_S, SCALE_M)
            alone.reset_rows(row0, DT_S, SCALE_M)
        ids = np.flatnonzero(acting[t])
        got = batch.act_rows(ids, obs[t, ids])[ids == r]
        want = alone.act_rows(row0, obs[t, r:r + 1])
        assert got.tobytes() == want.tobytes(), t
        got_trace, want_trace = batch.trace_rows(np.array([r])), alone.trace_rows(row0)
        assert got_trace.keys() == want_trace.keys()
        for key in want_trace:
            assert got_trace[key].tobytes() == want_trace[key].tobytes(), (t, key)
