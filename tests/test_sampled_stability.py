"""The sampled Lee & Buss loop: analytic stability limit vs simulation (ideal plant and arm).

Derivation in fti/studies/sampled_stability.py; the numbers asserted here:
ZOH, b = 100, k_e = 1e4, T = 2 ms, m = 1, k_v = 0: k0 k_f < k_e^-1 b beta (e^{bT} - 1)/(e^{bT} - 1 - bT) - 1 = 9.3446;
Euler: k0 k_f < m (4 - 2 b T/m)/(k_e T^2) - 1 = 89; ZOH large b: 2b/(T - 2m/b)/k_e - 1 (3102.4 at b = 3e4).
The rule 2b/(k_e T) against the limit on a dense sweep of beta T, built independently from scipy's expm.
"""

import math

import numpy as np
import pytest
from scipy.linalg import expm

from baselines.lee_buss import LeeBuss, LeeBussGains, sampled_equivalent_gains
from fti.studies.inner_loop_model import inner_loop_max_stable_k0kf
from fti.studies.sampled_loop import (closed_loop_matrix, dominant_pole_large_b, filter_matrices, k0kf_limit_formula,
                                      k0kf_limit_large_b, max_stable_k0kf, simulate_ideal, spectral_radius,
                                      steps_to_exceed, zoh_limit_ratio, zoh_limit_ratio_peak)
from fti.studies.sampled_stability import arm_scenario, classify_episode, run_arm_episode, sweep_k_e_on_arm
from fti_env.validation import ConfigError

T = 0.002
K_E = 1.0e4


def _gains(k0kf, b=100.0, disc="zoh", k_v_s=0.0):
    return LeeBussGains(b_n_s_per_m=b, k_f=k0kf / 1.0e3, k_v_s=k_v_s, discretization=disc)


def _expm_filter(m, b, t):
    """(Phi, Gamma) of m x'' + b x' = w over t with w held, from scipy's matrix exponential."""
    aug = np.zeros((3, 3))
    aug[0, 1], aug[1, 1], aug[1, 2] = 1.0, -b / m, 1.0 / m
    e = expm(aug * t)
    return e[:2, :2], e[:2, 2]


@pytest.mark.parametrize("b", [100.0, 1.0e3, 3.0e4])
def test_filter_matrices_probed_from_the_controller_are_expm(b):
    phi, gam = filter_matrices(1.0, b, T, "zoh")
    phi_x, gam_x = _expm_filter(1.0, b, T)
    np.testing.assert_allclose(phi, phi_x, rtol=1e-10, atol=1e-16)
    np.testing.assert_allclose(gam, gam_x, rtol=1e-10, atol=1e-18)


def _independent_limit_ratio(beta_t, m=1.0, t=T):
    """(1 + k0 k_f)_max k_e T / (2 b) from the eigenvalues of the (x_dc, x_dc') loop built here from expm.

    k_v = 0: w_n = f_n - k0 k_f e_n; in deviations from the equilibrium f = k_e (x_d - x_e - x_dc) gives
    w = -(1 + k0 k_f) k_e dx = -K dx, so s_n+1 = (Phi - Gamma K [1, 0]) s_n. K_max by bisection on the
    spectral radius (the stable set in K is an interval from 0, the loop at K -> 0 being the filter alone).
    """
    b = beta_t * m / t
    phi, gam = _expm_filter(m, b, t)

    def rho(big_k):
        return np.max(np.abs(np.linalg.eigvals(phi - np.outer(gam, [big_k, 0.0]))))

    lo, hi = 1e-9 * b / t, 1.0 * b / t
    while rho(hi) < 1.0:
        lo, hi = hi, 2.0 * hi
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if rho(mid) < 1.0 else (lo, mid)
    return lo / (2.0 * b / t)


def test_rule_of_thumb_ratio_on_a_dense_beta_t_sweep_through_its_worst_point():
    """The docs' claim: (1 + k0 k_f)_max = R(beta T) * 2b/(k_e T) with 1 <= R <= 2.0496, worst at beta T = 3.7208.

    Hand check of the worst point: at x = 3.72, e^x = 41.26, the complex-pair bound x (e^x - 1)/(2 (e^x - 1 - x))
    = 3.72 * 40.26 / 73.08 = 2.049 and the real-pole bound 1/(1 - 2 tanh(1.86)/3.72) = 1/(1 - 0.5123) = 2.050.
    """
    x_star, r_star = zoh_limit_ratio_peak()
    assert x_star == pytest.approx(3.72, abs=0.01) and r_star == pytest.approx(2.05, abs=0.002)
    xs = np.unique(np.concatenate([np.geomspace(0.02, 200.0, 90), np.linspace(3.5, 3.95, 46), [x_star]]))
    ratios = np.array([_independent_limit_ratio(x) for x in xs])
    np.testing.assert_allclose([zoh_limit_ratio(x) for x in xs], ratios, rtol=1e-7)
    assert np.all(ratios >= 1.0) and np.all(ratios <= r_star * (1.0 + 1e-8))  # the rule is safe everywhere
    assert xs[np.argmax(ratios)] == pytest.approx(x_star, abs=0.01)  # grid step near the peak: 0.01
    assert ratios.max() == pytest.approx(r_star, rel=1e-4)
    # the two ends: 1 + x/6 for small x, 1 + 2/x for large x (series of the two closed forms)
    assert ratios[0] == pytest.approx(1.0 + 0.02 / 6.0, rel=1e-4)
    assert ratios[-1] == pytest.approx(1.0 + 2.0 / 200.0, rel=1e-3)
    # off by more than 1.5 between beta T = 2.149 and 5.969 (docs), e.g. b = 1860 N s/m at 2 ms
    inside = (xs > 2.16) & (xs < 5.96)
    assert np.all(ratios[inside] > 1.5) and np.all(ratios[(xs < 2.14) | (xs > 5.98)] < 1.5)
    b = x_star / T  # 1860 N s/m; in k0 k_f at k_e = 1e4: the exact limit 380 against the rule's 185
    expected = r_star * 2.0 * b / (K_E * T) - 1.0  # 2.0496 * 2 * 1860.4 / 20 - 1 = 380.3
    assert k0kf_limit_formula(b, K_E, T) == pytest.approx(expected, rel=1e-8)
    assert max_stable_k0kf(b, K_E, T) == pytest.approx(expected, rel=1e-8)
    assert k0kf_limit_large_b(b, K_E, T) == pytest.approx(2.0 * b / (K_E * T) - 1.0, rel=1e-12)  # 185.0


def test_design_limits_at_b_100():
    zoh = max_stable_k0kf(100.0, K_E, T, "zoh")
    euler = max_stable_k0kf(100.0, K_E, T, "euler")
    assert zoh == pytest.approx(9.3446, rel=1e-4)  # DESIGN.md: "about 9"
    assert zoh == pytest.approx(K_E**-1 * 100.0 * 100.0 * math.expm1(0.2) / (math.expm1(0.2) - 0.2) - 1.0, rel=1e-8)
    assert euler == pytest.approx(89.0, rel=1e-8)  # DESIGN.md: "about 90"
    assert k0kf_limit_formula(100.0, K_E, T, "zoh") == pytest.approx(zoh, rel=1e-8)
    assert k0kf_limit_formula(100.0, K_E, T, "euler") == pytest.approx(euler, rel=1e-8)
    assert spectral_radius(_gains(0.99 * zoh), K_E, T) < 1.0 < spectral_radius(_gains(1.01 * zoh), K_E, T)


def test_euler_filter_alone_unstable_once_bT_over_m_reaches_2():
    assert math.isnan(max_stable_k0kf(1000.0, K_E, T, "euler"))  # b T/m = 2: the filter alone
    # with the plant even k0 k_f = 0 (K = k_e) fails once m (4 - 2 b T/m)/T^2 < k_e, i.e. b T/m > 1.98
    assert math.isnan(max_stable_k0kf(995.0, K_E, T, "euler"))
    assert math.isnan(k0kf_limit_formula(995.0, K_E, T, "euler"))
    assert max_stable_k0kf(900.0, K_E, T, "euler") == pytest.approx(9.0, rel=1e-8)
    # and raising b lowers its limit: m (4 - 2 b T/m)/(k_e T^2) - 1
    assert max_stable_k0kf(500.0, K_E, T, "euler") == pytest.approx((4.0 - 2.0) / (K_E * T * T) - 1.0, rel=1e-8)


def test_large_b_closed_form_and_dominant_pole():
    b = 3.0e4
    lim = max_stable_k0kf(b, K_E, T, "zoh")
    assert lim == pytest.approx(2.0 * b / (T - 2.0 / b) / K_E - 1.0, rel=1e-6)  # 3102.4
    assert lim == pytest.approx(k0kf_limit_large_b(b, K_E, T), rel=0.04)  # 2999
    g = _gains(100.0, b=b)
    eig = np.linalg.eigvals(closed_loop_matrix(g, K_E, T))
    slow = eig[np.argmax(eig.real)]  # the largest is the slow real pole (the d filter's is 1 - a = 0.53)
    assert abs(slow.imag) < 1e-12
    assert slow.real == pytest.approx(dominant_pole_large_b(g, K_E, T), rel=5e-3)  # 0.933
    assert slow.real == pytest.approx(1.0 - (1 + 100.0) * K_E * T / b, rel=1e-2)


def test_zoh_limit_grows_in_proportion_with_b():
    # R(beta T) -> 1 for large beta T, so the limit grows like 2b/(k_e T): from b = 1e4 to 1e5 by about 10
    assert max_stable_k0kf(1e5, K_E, T) / max_stable_k0kf(1e4, K_E, T) == pytest.approx(10.0, rel=0.1)


def test_paper_gains_unstable_at_500_hz_and_1_khz():
    paper = LeeBuss.PRESETS["paper"]
    for dt in (0.002, 0.001):
        for disc in ("zoh", "euler"):
            assert spectral_radius(paper.replace(discretization=disc), K_E, dt) > 1e4
        assert steps_to_exceed(paper, K_E, dt, force_limit_n=300.0) == 1  # "diverges in one step"
    # against the loop's 3x3 matrix built here from its definition (expm filter, the env's filtered derivative)
    for disc_dt in (0.002, 0.001):
        assert spectral_radius(paper, K_E, disc_dt) == pytest.approx(_independent_radius(paper, K_E, disc_dt), rel=1e-9)


def _independent_radius(g, k_e, t, cutoff_hz=50.0):
    """max |eig| of s_n+1 = M s_n, s = (x_dc, x_dc', d) deviations, from the recursions of the module docstring:
    w = -(1 + k0 k_f) k_e x - k0 k_v d; [x, v]+ = Phi [x, v] + Gamma w; d+ = (1 - a) d + (a/T)(e+ - e),
    e = k_e x (deviation of e_f = f_d - k_e (x_d - x_dc - x_e)), a = 1 - exp(-2 pi f_c T)."""
    phi, gam = _expm_filter(g.m_kg, g.b_n_s_per_m, t)
    a = 1.0 - math.exp(-2.0 * math.pi * cutoff_hz * t)
    w = np.array([-(1.0 + g.k0_n_per_m * g.k_f) * k_e, 0.0, -g.k0_n_per_m * g.k_v_s])
    xv = np.hstack([phi, np.zeros((2, 1))]) + np.outer(gam, w)  # rows of x+ and v+ in terms of (x, v, d)
    d_row = (1.0 - a) * np.array([0.0, 0.0, 1.0]) + (a / t) * k_e * (xv[0] - np.array([1.0, 0.0, 0.0]))
    return float(np.max(np.abs(np.linalg.eigvals(np.vstack([xv, d_row])))))


@pytest.mark.parametrize("b, k0kf, k_v_s", [(100.0, 5.0, 0.0), (3.0e4, 2000.0, 1e-3), (100.0, 3.0, 2.0e-5)])
def test_closed_loop_matrix_radius_against_an_independent_build(b, k0kf, k_v_s):
    g = _gains(k0kf, b=b, k_v_s=k_v_s)
    assert spectral_radius(g, K_E, T) == pytest.approx(_independent_radius(g, K_E, T), rel=1e-9)


@pytest.mark.parametrize("disc,k0kf,k_v_s", [("zoh", 5.0, 0.0), ("euler", 60.0, 0.0), ("zoh", 3.0, 2.0e-5)])
def test_matrix_reproduces_the_ideal_plant_step_by_step(disc, k0kf, k_v_s):
    g = _gains(k0kf, disc=disc, k_v_s=k_v_s)
    x_d, f_d = 0.4046, 50.0
    n = 60
    sim = simulate_ideal(g, K_E, T, x_d, f_d, n)
    f_ss = f_d * k0kf / (1.0 + k0kf)
    x_dc_ss = x_d - 0.4 - f_ss / K_E
    s = np.array([0.0 - x_dc_ss, 0.0, 0.0])  # start: x_dc = 0, at rest, d = 0
    m = closed_loop_matrix(g, K_E, T)
    pred = []
    for _ in range(n + 1):
        pred.append(f_ss - K_E * s[0])
        s = m @ s
    assert np.all(sim["f_n"] > 0.0)  # stayed in contact: the linear model applies
    np.testing.assert_allclose(sim["f_n"], pred, atol=2e-3)


@pytest.mark.parametrize("disc", ["zoh", "euler"])
def test_force_converges_below_the_limit_and_diverges_above(disc):
    lim = max_stable_k0kf(100.0, K_E, T, disc)
    for factor, stable in ((0.8, True), (1.2, False)):
        k0kf = factor * lim
        f_ss = 50.0 * k0kf / (1.0 + k0kf)
        x_d = 0.4 + f_ss / K_E + 2e-4  # 2 N from the equilibrium
        sim = simulate_ideal(_gains(k0kf, disc=disc), K_E, T, x_d, 50.0, 3000)
        dev = np.abs(sim["f_n"] - f_ss)
        rho = spectral_radius(_gains(k0kf, disc=disc), K_E, T)
        assert (rho < 1.0) == stable
        if stable:
            assert dev[-100:].max() < 1e-3 * dev[0]
            assert 50.0 - sim["f_n"][-1] == pytest.approx(50.0 / (1.0 + k0kf), rel=1e-3)
        else:
            assert dev[-100:].max() > 10.0 * dev[0]


def test_derivative_gain_through_the_filtered_derivative_only_hurts():
    assert max_stable_k0kf(3.0e4, K_E, T, k_v_s=1e-3) < max_stable_k0kf(3.0e4, K_E, T)
    assert math.isnan(max_stable_k0kf(100.0, K_E, T, k_v_s=1e-3))  # k0 k_v = 1 s: unstable at any k_f


def test_arm_agrees_where_far_from_the_boundary_and_is_less_stable_near_it():
    b = 3.0e4  # ideal-plant limit at k_e = 1e4, 500 Hz: 3102; 1-DoF inner-loop model: ~990
    cfg = arm_scenario(K_E, 500)
    stable = run_arm_episode(_gains(100.0, b=b), cfg)
    assert classify_episode(stable) == "stable" and stable["steps"] == 1000
    assert 50.0 - stable["f_n"][-1] == pytest.approx(50.0 / 101.0, abs=0.05)
    assert classify_episode(run_arm_episode(_gains(1.0e4, b=b), cfg)) == "diverged"
    # predicted stable on the ideal plant, unstable on the arm (the inner loop's lag sets the limit)
    assert spectral_radius(_gains(2000.0, b=b), K_E, T) < 1.0
    assert classify_episode(run_arm_episode(_gains(2000.0, b=b), cfg)) != "stable"
    assert inner_loop_max_stable_k0kf(_gains(0.0, b=b), K_E, T, lambda_kg=4.76) < 2000.0


def test_paper_gains_on_the_arm_terminate_within_a_fraction_of_a_second():
    for hz in (500, 1000):
        ep = run_arm_episode(LeeBuss.PRESETS["paper"], arm_scenario(K_E, hz))
        assert ep["reason"] in ("safety_limit", "diverged")
        assert ep["first_saturated_step"] == 1  # the first action already hits the x_dc limit
        assert ep["steps"] < 0.3 * hz


def test_derivative_moved_into_b_makes_the_paper_gains_work_at_500_hz():
    # b' = b + k0 k_v k_e = 100 + 2.6e4 * 1e4 = 2.6e8, k_v = 0: K = 1e10 < 2 b'/T = 2.6e11
    g = sampled_equivalent_gains(LeeBuss.PRESETS["paper"], K_E)
    assert g.b_n_s_per_m == pytest.approx(2.6e8 + 100.0) and g.k_v_s == 0.0 and g.k_f == 1.0e3
    assert spectral_radius(g, K_E, T) == pytest.approx(1.0 - (1.0 + 1e6) * K_E * T / g.b_n_s_per_m, rel=1e-3)
    sim = simulate_ideal(g, K_E, T, 0.42, 50.0, 500, x0_m=0.4)  # the paper's just-contact start
    f = sim["f_n"]
    t63 = np.argmax(f >= (1.0 - math.exp(-1.0)) * f[-1]) * T
    assert t63 == pytest.approx(0.026, abs=T)  # the continuous-time tau, within one sample
    # e_ss = 5e-5 N is at the float32 action's resolution (0.2 m * 2^-27 * k_e = 1.5e-5 N here)
    assert abs(50.0 - f[-1]) < 2e-4
    ep = run_arm_episode(g, arm_scenario(K_E, 500))
    assert classify_episode(ep) == "stable" and abs(50.0 - ep["f_n"][-1]) < 0.05


def test_sweep_records():
    recs = sweep_k_e_on_arm(_gains(100.0, b=3.0e4), [1.0e3, 1.0e5], 500, duration_s=0.5)
    assert [r["k_e_n_per_m"] for r in recs] == [1.0e3, 1.0e5]
    assert all(r["outcome"] == "stable" and r["predicted_stable_ideal"] and r["predicted_stable_inner"]
               for r in recs)
    # Lambda against fti_env.feasibility's inverse mass J_p M^-1 J_p^T at the start pose (its own MjData)
    from fti_env.arm import load_model, solve_start_pose
    from fti_env.feasibility import tool_inverse_mass

    model = load_model()
    q0 = solve_start_pose(model, np.array([0.4, 0.0, 0.3]))  # fig6's start: x_e = 0.4 m, z_start = 0.3 m
    assert recs[0]["lambda_kg"] == pytest.approx(1.0 / tool_inverse_mass(model, q0)[0, 0], rel=1e-6)
    with pytest.raises(ConfigError, match="gains"):
        spectral_radius({"k_f": 1.0}, K_E, T)
