"""A 1-DoF model of the arm's inner loop under the sampled Lee & Buss law.

The arm is not the ideal plant: its inner loop (differential IK + computed torque,
gains K_x, K_v of :class:`fti_env.arm.InnerLoop`) follows x_c with a lag, and the
torques are held over the control period. Along the wall normal the model is the
effective mass Lambda = 1/(J_x M^-1 J_x^T) (:func:`fti.plant_checks.arm_normal_mass_kg`) under

    x'' = K_v (K_x (x_c - x) - x') - f/Lambda,   f = k_e (x - x_e),

the acceleration command held over T, the wall acting continuously, and the law of
:mod:`fti.studies.sampled_loop` mapping observation n to x_c,n+1
(:func:`inner_loop_closed_loop_matrix`, state (x, x', x_dc, x_dc', d)). Its
predictions against the arm: :mod:`fti.studies.sampled_stability`.
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import expm

from baselines.lee_buss import LeeBussGains
from fti.studies.sampled_loop import _alpha, _gains, _largest_stable, filter_matrices
from fti_env.validation import positive


def inner_loop_closed_loop_matrix(gains: LeeBussGains, k_e_n_per_m: float, dt_s: float, lambda_kg: float,
                                  k_x_per_s: float = 60.0, k_v_per_s: float = 240.0,
                                  de_f_cutoff_hz: float = 50.0) -> np.ndarray:
    """M of the sampled loop with a 1-DoF model of the arm's inner loop, state (x, x', x_dc, x_dc', d).

    Per step: the law maps obs n to x_dc,n+1 (as for the ideal plant, with f = k_e (x - x_e)),
    the inner loop commands a_n = K_v (K_x (x_d - x_dc,n+1 - x_n) - x'_n), held over T, and
    the tool obeys x'' = a_n - (k_e/Lambda)(x - x_e) exactly over the period.
    """
    g = _gains(gains)
    k_e, t, lam = positive("k_e_n_per_m", k_e_n_per_m), positive("dt_s", dt_s), positive("lambda_kg", lambda_kg)
    kx, kv = positive("k_x_per_s", k_x_per_s), positive("k_v_per_s", k_v_per_s)
    phi_f, gam_f = filter_matrices(g.m_kg, g.b_n_s_per_m, t, g.discretization)
    aug = np.zeros((3, 3))
    aug[:2, :2] = [[0.0, t], [-k_e / lam * t, 0.0]]
    aug[1, 2] = t
    e = expm(aug)
    phi_a, gam_a = e[:2, :2], e[:2, 2]
    a = _alpha(t, de_f_cutoff_hz)
    unit = np.eye(5)
    w_row = (1.0 + g.k0_n_per_m * g.k_f) * k_e * unit[0] - g.k0_n_per_m * g.k_v_s * unit[4]
    filt = np.zeros((2, 5))
    filt[:, 2:4] = phi_f
    filt += np.outer(gam_f, w_row)
    acc_row = kv * (-kx * filt[0] - kx * unit[0] - unit[1])
    arm = np.zeros((2, 5))
    arm[:, 0:2] = phi_a
    arm += np.outer(gam_a, acc_row)
    d_row = (1.0 - a) * unit[4] - (a * k_e / t) * (arm[0] - unit[0])
    return np.vstack([arm, filt, d_row])


def inner_loop_spectral_radius(gains: LeeBussGains, k_e_n_per_m: float, dt_s: float, lambda_kg: float,
                               **inner) -> float:
    return float(np.max(np.abs(np.linalg.eigvals(
        inner_loop_closed_loop_matrix(gains, k_e_n_per_m, dt_s, lambda_kg, **inner)))))


def inner_loop_max_stable_k0kf(gains: LeeBussGains, k_e_n_per_m: float, dt_s: float, lambda_kg: float,
                               **inner) -> float:
    """Largest stable k0 k_f of :func:`inner_loop_closed_loop_matrix` (the other gains from ``gains``)."""
    g = _gains(gains)
    return _largest_stable(lambda k0kf: inner_loop_spectral_radius(g.replace(k_f=k0kf / g.k0_n_per_m),
                                                                   k_e_n_per_m, dt_s, lambda_kg, **inner))
