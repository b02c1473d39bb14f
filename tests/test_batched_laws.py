"""baselines.batched_laws (pure_impedance, admittance_pi, jung_hsia_bonitz, duan_variable_damping): N rows of a
batched law give, bit for bit, the actions and trace values of N independent scalar controllers fed the same
observations. The reference is always the scalar law (``baselines/<law>.py``, ``impedance_filter.damped_step``)."""

import math
import zlib

import gymnasium as gym
import numpy as np
import pytest

import baselines.duan_variable_damping as duan_module
import fti_env  # noqa: F401
from baselines.admittance_pi import AdmittancePI, AdmittancePIGains
from baselines.batched_laws import batched_law, damped_steps
from baselines.duan_variable_damping import DuanVariableDamping, DuanVariableDampingGains
from baselines.impedance_filter import damped_step
from baselines.jung_hsia_bonitz import JungHsiaBonitz, JungHsiaBonitzGains
from baselines.pure_impedance import PureImpedance, PureImpedanceGains
from baselines.registry import make_controller
from fti.batched_rollout import run_episodes
from fti.rollout import run_episode
from fti.suites import load_suite
from fti_env.observation import IDX, SIZE
from fti_env.scenario import Scenario

DT_S, SCALE_M = 0.002, 0.2  # the env's 500 Hz control period and action scale
# PureImpedance has no SEARCH_SPACE (it is not tuned): its random gains come from these (log-uniform) ranges
PURE_RANGES = {"m_kg": (0.01, 10.0, "log"), "b_n_s_per_m": (1.0, 1.0e4, "log"), "k_n_per_m": (1.0, 1.0e5, "log")}
LAWS = [(PureImpedance, PURE_RANGES), (AdmittancePI, AdmittancePI.SEARCH_SPACE),
        (JungHsiaBonitz, JungHsiaBonitz.SEARCH_SPACE), (DuanVariableDamping, DuanVariableDamping.SEARCH_SPACE)]


def _random_gains(cls, ranges, rng):
    values = {k: float(math.exp(rng.uniform(math.log(lo), math.log(hi))) if kind == "log" else rng.uniform(lo, hi))
              for k, (lo, hi, kind) in ranges.items()}
    return cls.GAINS(**values)


def _cases():
    rng = np.random.default_rng(7)
    cases = []
    for cls, ranges in LAWS:
        for preset, gains in cls.presets().items():  # paper/default and tuned (configs/tuned/)
            cases.append(pytest.param(cls, gains, id=f"{cls.name}:{preset}"))
        for i in range(3):
            cases.append(pytest.param(cls, _random_gains(cls, ranges, rng), id=f"{cls.name}:random{i}"))
    return cases


def _bits(a, dtype=np.float64) -> np.ndarray:
    """The IEEE bits of each value; every NaN as one pattern: a NaN's sign is not an IEEE result (when both
    operands are NaN, CPython's float ops and numpy's array loops propagate different ones: +NaN + -NaN is -NaN
    in Python, +NaN in numpy; numpy's own scalars side with Python)."""
    a = np.array(a, dtype=dtype)
    a[np.isnan(a)] = np.nan
    return a.view(np.uint64 if dtype == np.float64 else np.uint32)


def _observations(rng, n: int, special: bool) -> np.ndarray:
    """One step's float32 rows: forces and rates over many magnitudes and both signs, exact zeros, positions
    near the wall; with ``special`` a few NaN and inf entries too."""
    o = rng.normal(size=(n, SIZE)) * 10.0 ** rng.uniform(-4.0, 2.5, size=(n, SIZE))
    o[:, IDX["x_m"]] = 0.4 + 0.01 * rng.normal(size=n)
    o[:, IDX["x_d_m"]] = 0.41 + 0.01 * rng.normal(size=n)
    o[rng.random((n, SIZE)) < 0.05] = 0.0
    o[:, IDX["e_f_n"]][rng.random(n) < 0.05] = -0.0
    if special:
        o[rng.random((n, SIZE)) < 0.01] = rng.choice([np.nan, np.inf, -np.inf])
        o[:, IDX["x_m"]][rng.random(n) < 0.3] = np.nan  # on an episode's first step too (admittance_pi's x_c0)
    return o.astype(np.float32)


def _drive(controller, n: int, steps: int, rng, obs_at=None, special: bool = False):
    """Run the batched law of ``controller`` and n scalar copies on the same observations, as the batched eval
    does: a random subset of the rows acts at each step (the others idle), and some rows start a new episode
    (``reset``) now and then; with ``special``, NaN and inf now and then, on such a first step among others.
    Asserts the actions and every trace value equal, bit for bit."""
    law = batched_law(controller, n)
    assert law is not None
    cls, gains = type(controller), controller.gains
    scalars = [cls(gains) for _ in range(n)]
    for c in scalars:
        c.reset(DT_S, SCALE_M)
    law.reset(np.arange(n), DT_S, SCALE_M)
    keys = set(scalars[0].trace())
    for t in range(steps):
        if t % 61 == 60:  # some rows start over, mid-sequence
            again = np.flatnonzero(rng.random(n) < 0.4)
            for i in again:
                scalars[i].reset(DT_S, SCALE_M)
            law.reset(again, DT_S, SCALE_M)
        ids = np.arange(n) if t < 2 else np.flatnonzero(rng.random(n) < 0.8)
        odd = special and (t % 61 == 60 or t % 97 == 96)
        obs = _observations(rng, n, odd) if obs_at is None else obs_at(t, rng)
        got = law.act(ids, obs[ids])
        traces = law.trace(ids)
        want = np.concatenate([scalars[i].act(obs[i]) for i in ids]) if len(ids) else np.zeros(0, np.float32)
        assert got.dtype == np.float32 and want.dtype == np.float32
        np.testing.assert_array_equal(_bits(got, np.float32), _bits(want, np.float32), err_msg=f"step {t} action")
        assert set(traces) == keys
        for key in keys:
            np.testing.assert_array_equal(_bits(traces[key]), _bits([scalars[i].trace()[key] for i in ids]),
                                          err_msg=f"step {t} {key}")
        np.testing.assert_array_equal(_bits(law.x_dc[ids]), _bits([scalars[i].x_dc for i in ids]))
    return scalars


@pytest.mark.parametrize(("cls", "gains"), _cases())
def test_batched_law_equals_the_scalar_law(cls, gains):
    rng = np.random.default_rng(zlib.crc32(repr(gains).encode()))
    _drive(cls(gains), n=12, steps=300, rng=rng, special=True)


def test_damped_steps_is_damped_step_row_by_row():
    """Every branch of damped_step (|aT| < 1e-9, -aT > 700 with v nonzero or +-0 (then w's sign), the exp
    form), NaN and inf, on each row."""
    rng = np.random.default_rng(3)
    m = 0.37
    # |b / m T| < 1e-9 below |b| = 1.85e-7; -b / m T > 700 below b = -129500
    b_values = [0.0, -0.0, 1e-10, -2e-10, 1.8e-7, -1.8e-7, 1.9e-7, -1.9e-7, -129499.0, -129501.0, -1e9, -np.inf,
                np.inf, np.nan, 400.0, -400.0, 1e-3, 3e4, -3e4, 1e12]
    v_values = [0.0, -0.0, 1e-3, -2e-2, 5.0, np.nan, np.inf, -np.inf, 1e-300]
    w_values = [0.0, -0.0, 3.0, -7.5, np.nan, np.inf]
    grid = np.array([(x, v, w, b) for b in b_values for v in v_values for w in w_values
                     for x in (0.01, -np.inf)], dtype=np.float64)
    grid = np.concatenate([grid, np.column_stack([rng.normal(size=(200, 3)), rng.normal(size=200) * 1e5])])
    x, v, w, b = grid.T
    with np.errstate(all="ignore"):
        got_x, got_v = damped_steps(x.copy(), v.copy(), w.copy(), m, b.copy(), DT_S)
    want = np.array([damped_step(*row[:3], m, row[3], DT_S) for row in grid.tolist()])
    np.testing.assert_array_equal(_bits(got_x), _bits(want[:, 0]))
    np.testing.assert_array_equal(_bits(got_v), _bits(want[:, 1]))


def _obs(e_f_n: float) -> np.ndarray:
    o = np.zeros(SIZE, np.float32)
    o[IDX["x_m"]], o[IDX["x_d_m"]], o[IDX["e_f_n"]] = 0.4, 0.41, e_f_n
    return o


def _eps_for_zero_damping(m, b, sigma) -> float:
    """The eps for which the scalar Duan law's held damping b_t on the second step is 0 to the last bits, for
    e_f = 1 then 0 (b_t grows with eps: bisection on the scalar law)."""
    def b_t(eps):
        c = DuanVariableDamping(DuanVariableDampingGains(m, b, sigma, eps))
        c.reset(DT_S, SCALE_M)
        c.act(_obs(1.0))
        c.act(_obs(0.0))
        return c.b_t

    lo, hi = 1e-6, 1e-1
    assert b_t(lo) < 0.0 < b_t(hi)
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if b_t(mid) < 0.0 else (lo, mid)
    assert abs(b_t(hi) / m * DT_S) < 1e-9
    return hi


def test_duan_branches(monkeypatch):
    """Duan's filter through each branch of damped_step, counted on the scalar law: the held damping at 0 (to
    the last bits, |aT| < 1e-9), large negative damping (-aT > 700: inf), the exp form with either sign of b_t;
    the filter velocity v (copysign(eps, v)) of both signs and crossing 0."""
    counts = {"small": 0, "big": 0, "rest": 0, "neg": 0, "v+": 0, "v-": 0}

    def counting(x, v, w, m, b, dt):
        a = b / m
        counts["small" if abs(a * dt) < 1e-9 else "big" if -a * dt > 700.0 else "rest"] += 1
        counts["neg"] += b < 0.0
        counts["v+"] += v > 0.0
        counts["v-"] += v < 0.0
        return damped_step(x, v, w, m, b, dt)

    monkeypatch.setattr(duan_module, "damped_step", counting)
    rng = np.random.default_rng(11)
    m, b, sigma = 1.3, 100.0, 0.4
    gains = DuanVariableDampingGains(m, b, sigma, _eps_for_zero_damping(m, b, sigma))
    n = 8

    def zero_damping_then_random(t, rng):  # half the rows: e_f = 1, then 0: b_t = 0 on step 2
        o = _observations(rng, n, special=False)
        if t <= 1:
            o[: n // 2, IDX["e_f_n"]] = 1.0 - t
        return o

    _drive(DuanVariableDamping(gains), n, 120, rng, obs_at=zero_damping_then_random)
    assert counts["small"] >= n // 2
    # tiny eps: |Delta_b| up to b |Phi| / eps, hugely negative where v and Phi differ in sign
    _drive(DuanVariableDamping(DuanVariableDampingGains(0.05, 100.0, 0.5, 1e-6)), 16, 200, rng)
    assert counts["big"] > 0 and counts["rest"] > 0 and counts["neg"] > 0
    assert counts["v+"] > 0 and counts["v-"] > 0


def test_no_batched_form_for_euler_or_other_controllers():
    for c in (JungHsiaBonitz(JungHsiaBonitzGains(discretization="euler")),
              DuanVariableDamping(DuanVariableDampingGains(discretization="euler"))):
        assert batched_law(c, 3) is None
    for c in (PureImpedance(PureImpedanceGains()), AdmittancePI(AdmittancePIGains())):
        assert batched_law(c, 3) is not None

    class Custom:  # no gains (e.g. a learned policy): no batched form
        def act(self, obs):
            return np.zeros(1, np.float32)

    assert batched_law(Custom(), 3) is None


def _short_dev(i: int, duration_s: float) -> Scenario:
    cfg = load_suite("dev").scenarios[i].to_config()
    cfg.update({"name": f"{cfg['name']}-short", "duration_s": duration_s,
                "motion": {"length_m": 0.05, "start_s": 0.05, "end_s": duration_s - 0.05, "z_start_m": 0.3}})
    if cfg["force"].get("switch_times_s"):
        cfg["force"]["switch_times_s"] = [duration_s / 2]
    return Scenario.from_config(cfg)


def test_real_episodes_equal_run_episode():
    """fti.batched_rollout.run_episodes on short dev scenarios (two episodes of each law in one batch, so they
    act as one batched law) gives fti.rollout.run_episode's traces."""
    specs = ["admittance_pi:tuned", "jung_hsia_bonitz:tuned", "duan_variable_damping:tuned", "pure_impedance:paper"]
    assert all(batched_law(make_controller(s), 2) is not None for s in specs)
    scenarios = [_short_dev(0, 0.4), _short_dev(5, 0.5), _short_dev(11, 0.3)]
    jobs = [(spec, scenarios[(j + k) % 3], j + k) for j, spec in enumerate(specs) for k in range(2)]
    batched = run_episodes([make_controller(s) for s, _, _ in jobs], [sc for _, sc, _ in jobs],
                           [seed for _, _, seed in jobs])
    env = gym.make("FTI/ForceTracking-v0", scenario="paper/fig6")
    for (spec, sc, seed), got in zip(jobs, batched):
        ref = run_episode(env, make_controller(spec), seed=seed, scenario=sc)
        assert got.termination_reason == ref.termination_reason and got.reward == ref.reward
        assert got.signals.keys() == ref.signals.keys()
        assert any(k.startswith("ctrl_") for k in ref.signals)
        for key, v in ref.signals.items():
            np.testing.assert_array_equal(_bits(got.signals[key]), _bits(v), err_msg=f"{spec} {sc.name} {key}")
