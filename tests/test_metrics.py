"""Metrics on synthetic force traces whose answers are known by hand."""

import math

import numpy as np
import pytest

from fti.metrics import episode_metrics

DT = 0.002
T = np.arange(0, 4.0 + DT / 2, DT)
FD = np.full_like(T, 50.0)
ZERO = np.zeros_like(T)


def test_perfect_tracking():
    m = episode_metrics(T, FD, FD, ZERO, ZERO)
    assert m["force_rmse"] == 0 and m["steady_state_error"] == 0 and m["overshoot"] == 0
    assert m["settling_time"] == 0 and m["contact_loss_fraction"] == 0 and not m["failed"]
    assert m["peak_force"] == 50 and m["safety_events"] == 0 and m["position_rmse"] == 0


def test_constant_offset():
    f = FD - 3.0  # 3 N short everywhere: rmse = sse = 3, never in the 1 N band, no overshoot
    m = episode_metrics(T, f, FD, ZERO, ZERO)
    assert m["force_rmse"] == pytest.approx(3.0)
    assert m["steady_state_error"] == pytest.approx(3.0)
    assert m["overshoot"] == 0.0
    assert m["settling_time"] == pytest.approx(4.0)  # never settles: the duration


def test_first_order_rise_settling_time_and_overshoot():
    tau = 0.1
    f = 50.0 * (1 - np.exp(-T / tau))
    m = episode_metrics(T, f, FD, ZERO, ZERO)
    # band = max(2% of 50, 0.5) = 1 N: enters when 50 exp(-t/tau) <= 1, t = tau ln 50
    assert m["settling_time"] == pytest.approx(tau * math.log(50), abs=2 * DT)
    assert m["overshoot"] == 0.0
    # contact starts at the second sample (f(0) = 0)
    e = 50.0 * np.exp(-T[1:] / tau)
    assert m["force_rmse"] == pytest.approx(np.sqrt(np.mean(e**2)), rel=1e-12)
    assert m["steady_state_error"] == pytest.approx(0.0, abs=1e-3)


def test_overshoot_peak_and_safety_events():
    f = FD.copy()
    f[(T > 1.0) & (T < 1.1)] = 80.0  # one excursion above 1.5 f_d = 75 N
    f[(T > 2.0) & (T < 2.1)] = 90.0  # a second one
    m = episode_metrics(T, f, FD, ZERO, ZERO)
    assert m["peak_force"] == 90.0 and m["overshoot"] == pytest.approx(40.0) and m["safety_events"] == 2
    m = episode_metrics(T, f, FD, ZERO, ZERO, termination_reason="safety_limit")
    assert m["safety_events"] == 3 and m["failed"]


def test_contact_loss_fraction_and_failure():
    f = FD.copy()
    f[(T >= 1.0) & (T < 2.0)] = 0.0  # 500 of 2001 samples lost
    m = episode_metrics(T, f, FD, ZERO, ZERO)
    assert m["contact_loss_fraction"] == pytest.approx(500 / 2001)
    assert not m["failed"]
    f[T >= 1.0] = 0.0
    assert episode_metrics(T, f, FD, ZERO, ZERO)["failed"]  # lost for 3 of 4 s


def test_never_in_contact_fails():
    m = episode_metrics(T, ZERO, FD, ZERO, ZERO)
    assert m["failed"] and m["contact_loss_fraction"] == 1.0 and math.isnan(m["steady_state_error"])
    assert m["force_rmse"] == pytest.approx(50.0)


def test_settled_windows_skip_events():
    f = FD.copy()
    f[(T >= 2.0) & (T < 2.5)] = 40.0  # a 10 N dip right after an event at 2 s is not steady state
    m = episode_metrics(T, f, FD, ZERO, ZERO, events_s=[2.0])
    assert m["steady_state_error"] == pytest.approx(0.0)
    m = episode_metrics(T, f, FD, ZERO, ZERO)
    n_settled = np.count_nonzero(T >= 1.0)
    assert m["steady_state_error"] == pytest.approx(10.0 * 250 / n_settled)


def test_position_rmse():
    s_d = np.linspace(0, 0.4, T.size)
    m = episode_metrics(T, FD, FD, s_d + 0.001, s_d)
    assert m["position_rmse"] == pytest.approx(0.001)
