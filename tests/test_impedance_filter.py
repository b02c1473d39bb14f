"""The impedance filter on rows: its exact (ZOH) update against scipy's discretization and an ODE solver, its
Euler step against a hand computation, and the held-damping step of every branch against the ODE it solves."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.signal import cont2discrete

from baselines.impedance_filter import ImpedanceFilter, damped_step, zoh_matrices

DT_S = 0.002
ROWS = [(1.0, 100.0, 0.0), (1.0, 7.6e3, 0.0), (1.0, 1e6, 0.0), (2.0, 0.5, 0.0), (1.0, 100.0, 1e3), (0.3, 40.0, 2e4)]


def _cont2discrete(m, b, k, dt):
    a = np.array([[0.0, 1.0], [-k / m, -b / m]])
    ad, bd, *_ = cont2discrete((a, np.array([[0.0], [1.0 / m]]), np.eye(2), np.zeros((2, 1))), dt, method="zoh")
    return ad, bd[:, 0]


@pytest.mark.parametrize("m, b, k", ROWS)
def test_zoh_matrices_are_scipys_zoh_discretization(m, b, k):
    phi, gamma = zoh_matrices(m, b, k, DT_S)
    ad, bd = _cont2discrete(m, b, k, DT_S)
    np.testing.assert_allclose(phi, ad, rtol=1e-10, atol=1e-15)
    np.testing.assert_allclose(gamma, bd, rtol=1e-10, atol=1e-18)


def test_each_row_steps_with_its_own_coefficients():
    """Six rows of different m, b, k: one step from a state with both x and v and an input is Ad s + Bd w."""
    n = len(ROWS)
    flt = ImpedanceFilter(n)
    ids = np.arange(n)
    m, b, k = np.array(ROWS).T
    flt.set_params(ids, m, b, k, DT_S)
    x0, v0, w = np.linspace(-0.01, 0.02, n), np.linspace(0.3, -0.1, n), np.linspace(-50.0, 80.0, n)
    flt.reset(ids, x0, v0)
    flt.step(ids, w)
    for i, row in enumerate(ROWS):
        ad, bd = _cont2discrete(*row, DT_S)
        want = ad @ [x0[i], v0[i]] + bd * w[i]
        np.testing.assert_allclose([flt.x[i], flt.v[i]], want, rtol=1e-9, atol=1e-15)


def test_step_response_matches_the_ode_and_the_static_gain():
    """m x'' + b x' + k x = w for a held w = 18.18 N: x -> w / k, sampled exactly at every period."""
    m, b, k, w = 1.0, 100.0, 1e3, 18.18
    flt = ImpedanceFilter(1)
    row = np.zeros(1, np.int64)
    flt.set_params(row, m, b, k, DT_S)
    xs = [flt.step(row, np.array([w]))[0] for _ in range(1500)]
    sol = solve_ivp(lambda t, y: [y[1], (w - k * y[0] - b * y[1]) / m], (0, 3.0), [0.0, 0.0],
                    t_eval=DT_S * np.arange(1, 1501), rtol=1e-11, atol=1e-14, method="Radau")
    np.testing.assert_allclose(xs, sol.y[0], rtol=1e-6, atol=1e-12)
    assert xs[-1] == pytest.approx(w / k, rel=1e-6)


def test_euler_step_by_hand():
    """Semi-implicit Euler, x = 0.01 m, v = 0, w = 1 N, (m, b, k) = (1, 100, 1e3), T = 2 ms:
    v = 0.002 (1 - 10) = -0.018 m/s, x = 0.01 - 0.002 * 0.018 = 0.009964 m; a second row at rest stays put."""
    flt = ImpedanceFilter(2, "euler")
    ids = np.arange(2)
    flt.set_params(ids, 1.0, 100.0, 1e3, DT_S)
    flt.reset(ids, [0.01, 0.0], 0.0)
    flt.step(ids, np.array([1.0, 0.0]))
    assert flt.v[0] == pytest.approx(-0.018, rel=1e-12) and flt.x[0] == pytest.approx(0.009964, rel=1e-12)
    assert flt.x[1] == 0.0 and flt.v[1] == 0.0


def test_damped_step_solves_the_held_damping_ode_in_every_branch():
    """m v' + b v = w over one period for b > 0, b < 0, |b T / m| < 1e-9 (the b = 0 limit) and b = 0 exactly,
    against solve_ivp; -b T / m > 700 overflows to inf of v's sign (of w's where v = 0)."""
    m = np.full(6, 2.0)
    b = np.array([560.0, -400.0, 1e-8, 0.0, -1e6, -1e6])
    x0, v0 = np.full(6, 0.01), np.array([4e-3, 4e-3, -2e-3, 1e-3, -1e-3, 0.0])
    w = np.array([-50.0, 3.0, 7.0, -2.0, 5.0, 5.0])
    x, v = damped_step(x0, v0, w, m, b, DT_S)
    for i in range(4):
        sol = solve_ivp(lambda t, y: [y[1], (w[i] - b[i] * y[1]) / m[i]], (0.0, DT_S), [x0[i], v0[i]],
                        rtol=1e-12, atol=1e-15)
        assert x[i] == pytest.approx(sol.y[0, -1], rel=1e-9) and v[i] == pytest.approx(sol.y[1, -1], rel=1e-9), i
    assert (x[4], v[4]) == (-math.inf, -math.inf) and (x[5], v[5]) == (math.inf, math.inf)
