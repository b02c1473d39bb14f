"""Metrics v2 on synthetic force traces whose answers are derived by hand (beside each check)."""

import math

import numpy as np
import pytest

from fti.metrics import BAND_MIN_N, TRANSIENT_S, disturbances, episode_metrics, f_d_steps
from fti_env.scenario_catalog import load_scenario

DT = 0.002
T = np.arange(0, 4.0 + DT / 2, DT)  # 2001 samples
N = T.size
FD = np.full_like(T, 50.0)
ZERO = np.zeros_like(T)


def m_of(f, f_d=FD, **kw):
    return episode_metrics(T, f, f_d, ZERO, ZERO, **kw)


def test_perfect_tracking():
    m = m_of(FD)
    assert m["force_rmse"] == 0 and m["tracking_error"] == 0 and m["overshoot"] == 0
    assert m["settling_time"] == 0 and m["contact_loss_fraction"] == 0 and not m["failed"]
    assert m["peak_force"] == 50 and m["safety_events"] == 0 and m["position_rmse"] == 0


def test_never_settles_is_missing_not_a_number():
    m = m_of(FD - 3.0)  # 3 N short everywhere: outside the 1 N band at the last sample
    assert m["settling_time"] is None
    assert m["force_rmse"] == pytest.approx(3.0) and m["tracking_error"] == pytest.approx(3.0)
    assert m["overshoot"] == 0.0


def test_first_order_rise():
    tau = 0.1
    f = 50.0 * (1 - np.exp(-T / tau))
    m = m_of(f)
    # band = max(2% of 50, 0.5) = 1 N; the error 50 exp(-t/tau) leaves the band for good at t = tau ln 50
    assert m["settling_time"] == pytest.approx(tau * math.log(50), abs=DT)
    assert m["overshoot"] == 0.0
    # the whole episode counts, the f = 0 first sample included: RMS of 50 exp(-t/tau) over every sample
    assert m["force_rmse"] == pytest.approx(50 * math.sqrt(np.sum(np.exp(-2 * T / tau)) / N), rel=1e-9)
    assert m["tracking_error"] == pytest.approx(0.0, abs=1e-3)  # 50 exp(-10) after 1 s


def test_hover_then_touch():
    """Off the wall until 3.9 s of 4: the error is f_d for 3.9 s, so it is not a good episode."""
    f = np.where(T >= 3.9, 50.0, 0.0)
    m = m_of(f)
    n_off = np.count_nonzero(T < 3.9)  # 1950 samples at error 50
    assert m["force_rmse"] == pytest.approx(50 * math.sqrt(n_off / N))
    assert m["contact_loss_fraction"] == 0.0 and not m["failed"]
    assert m["settling_time"] == pytest.approx(3.9, abs=DT / 2)
    n_window = np.count_nonzero(T >= TRANSIENT_S)
    n_off_window = np.count_nonzero((T >= TRANSIENT_S) & (T < 3.9))
    assert m["tracking_error"] == pytest.approx(50 * n_off_window / n_window)


def test_settle_then_drift():
    f = FD.copy()
    drift = T >= 2.0
    f[drift] = 50.0 - 4.0 * (T[drift] - 2.0)  # leaves the 1 N band at 2.25 s, never comes back
    m = m_of(f)
    assert m["settling_time"] is None
    f[(T > 3.0)] = 50.0  # comes back at 3 s: the last sample outside is just before 3 s
    m = m_of(f)
    assert m["settling_time"] == pytest.approx(3.0, abs=1.5 * DT)


def test_time_varying_f_d_tracking_error():
    """A sine f_d tracked with an error 2 sin(2 pi t): mean |e| over whole periods is 2 * 2/pi."""
    f_d = 40.0 + 10.0 * np.sin(2 * np.pi * 1.0 * T)
    f = f_d - 2.0 * np.sin(2 * np.pi * 1.0 * T)
    m = m_of(f, f_d)
    assert m["tracking_error"] == pytest.approx(4 / math.pi, rel=2e-3)
    # it leaves the band for the last time where 2 |sin| > 2 % of (40 + 10 sin), sin < 0: sin < -0.8/2.2,
    # i.e. t = 4 - asin(0.8/2.2) / (2 pi) = 3.9408 s (the last sample, t = 4 s, has e = 0)
    assert m["settling_time"] == pytest.approx(4 - math.asin(0.8 / 2.2) / (2 * math.pi), abs=2 * DT)
    # a ramp tracked with a 0.1 s lag: e = slope * 0.1 while it ramps (10 N/s from 1 s to 3 s) = 1 N
    f_d = np.clip(20.0 + 10.0 * (T - 1.0), 20.0, 40.0)
    f = np.clip(20.0 + 10.0 * (T - 1.1), 20.0, 40.0)
    m = m_of(f, f_d)
    # error 1 N on [1.1, 3.0], ramping 0..1 N on [1.0, 1.1], 1..0 on [3.0, 3.1]; window t >= 1 s
    w = T >= TRANSIENT_S
    expected = (1.0 * 1.9 + 0.5 * 0.1 + 0.5 * 0.1) / (np.count_nonzero(w) * DT)
    assert m["tracking_error"] == pytest.approx(expected, rel=5e-3)


def test_impact_spike():
    f = FD.copy()
    f[T == T[250]] = 120.0  # one sample at 0.5 s
    m = m_of(f)
    assert m["peak_force"] == 120.0 and m["overshoot"] == pytest.approx(70.0) and m["safety_events"] == 1
    assert m["settling_time"] == pytest.approx(T[251])  # in the band from the next sample on


def test_overshoot_and_settling_per_f_d_step():
    f_d = np.where(T < 2.0, 30.0, 60.0)
    f = f_d.copy()
    up = (T >= 2.0) & (T < 2.2)
    f[up] = 66.0  # 6 N above after the step up, back in band at 2.2 s
    m = m_of(f, f_d, f_d_steps_s=[2.0])
    assert m["overshoot"] == pytest.approx(6.0)
    assert m["settling_time"] == pytest.approx(0.2, abs=DT / 2)  # measured from the step at 2 s
    # a step down (60 -> 40 at 3 s) undershooting to 36: the excursion in the step's direction is 4 N
    f_d = np.where(T < 3.0, 60.0, 40.0)
    f = f_d.copy()
    f[(T >= 3.0) & (T < 3.1)] = 36.0
    f[(T >= 1.0) & (T < 1.1)] = 62.0  # and 2 N above during the first segment
    m = m_of(f, f_d, f_d_steps_s=[3.0])
    assert m["overshoot"] == pytest.approx(4.0)
    # segment 1 settles 1.1 s after t = 0; segment 2 0.1 s after its step: the episode's is the largest
    assert m["settling_time"] == pytest.approx(1.1, abs=DT / 2)


def test_band_floor():
    f_d = np.full_like(T, 10.0)  # 2 % of 10 N = 0.2 N < the 0.5 N floor
    m = m_of(f_d - 0.4, f_d)
    assert BAND_MIN_N == 0.5 and m["settling_time"] == 0.0


def test_early_termination():
    t = T[T < 2.0]
    f = np.full_like(t, 50.0)
    m = episode_metrics(t, f, np.full_like(t, 50.0), np.zeros_like(t), np.zeros_like(t),
                        termination_reason="safety_limit")
    assert m["failed"] and m["safety_events"] == 1 and m["tracking_error"] == 0.0
    t = T[T < 0.8]  # ended before the transient allowance is over: no tracking window at all
    m = episode_metrics(t, np.full_like(t, 50.0), np.full_like(t, 50.0), np.zeros_like(t), np.zeros_like(t),
                        termination_reason="diverged")
    assert m["failed"] and m["tracking_error"] is None


def test_events_exclude_their_transient():
    f = FD.copy()
    f[(T >= 2.0) & (T < 2.5)] = 40.0  # a 10 N dip right after a k_e switch at 2 s is not tracking error
    assert m_of(f, disturbances_s=[2.0])["tracking_error"] == pytest.approx(0.0)
    n_window = np.count_nonzero(T >= TRANSIENT_S)
    assert m_of(f)["tracking_error"] == pytest.approx(10.0 * 250 / n_window)


def test_contact_loss_fraction_and_chatter_failure():
    f = FD.copy()
    f[(T >= 1.0) & (T < 2.0)] = 0.0  # 500 of 2001 samples lost
    m = m_of(f)
    assert m["contact_loss_fraction"] == pytest.approx(500 / N) and not m["failed"]
    f[T >= 1.0] = 0.0
    assert m_of(f)["failed"]  # no contact on 1500 of 2001 samples after first contact


def test_position_rmse():
    s_d = np.linspace(0, 0.4, N)
    m = episode_metrics(T, FD, FD, s_d + 0.001, s_d)
    assert m["position_rmse"] == pytest.approx(0.001)


def test_scenario_events():
    assert f_d_steps(load_scenario("paper/fig8")) == [] and disturbances(load_scenario("paper/fig8")) == [5.0]
    assert disturbances(load_scenario("paper/fig6")) == []
    cfg = load_scenario("paper/fig6").to_config()
    cfg["wall"]["profile"] = {"kind": "step", "height_m": 0.003, "position_m": 0.2}
    # the minimum-jerk move of 0.4 m over 0.5..9.5 s is symmetric: s_d = 0.2 m at its midpoint, t = 5 s
    (t_step,) = disturbances(load_scenario(cfg))
    assert t_step == pytest.approx(5.0, abs=DT)
