"""Why the paper's gains cannot run at 500 Hz: the sampled loop's stability limit.

The sampled loop on the ideal plant
-----------------------------------
:class:`baselines.lee_buss.LeeBuss` on :class:`fti_env.ideal_plant.IdealPlant`
(x = x_c = x_d - x_dc at every control instant, f = k_e (x - x_e)), one control
period T per step n. The controller sees observation n and sets x_dc for the
next period:

    w_n         = f_n - k0 (k_f e_n + k_v d_n)                       law (eqs. 6-9), never divides by x_dc
    [x, v]_n+1  = Phi [x, v]_n + Gamma w_n                           the filter m x'' + b x' = w (k = 0)
    f_n+1       = k_e (x_d - x_n+1 - x_e),  e_n+1 = f_d - f_n+1      the plant
    d_n+1       = (1 - a) d_n + (a/T) (e_n+1 - e_n),  a = 1 - exp(-2 pi f_c T)   the env's filtered de_f/dt

(x is the filter's x_dc, v its rate, d the filtered derivative, f_c =
``de_f_cutoff_hz``). In contact this is linear and time invariant. Its
equilibrium has w = 0, i.e. f = k0 k_f e: the same e_ss = f_d/(1 + k0 k_f) as in
continuous time. With K = (1 + k0 k_f) k_e, K_v = k0 k_v and c = a k_e / T the
deviation s_n = (x, v, d)_n - equilibrium obeys s_n+1 = M s_n,

    M = [[Phi00 - Gamma0 K,        Phi01,     -Gamma0 K_v          ],
         [Phi10 - Gamma1 K,        Phi11,     -Gamma1 K_v          ],
         [c (Phi00 - Gamma0 K - 1), c Phi01,   1 - a - c Gamma0 K_v ]]

(:func:`closed_loop_matrix`), stable iff its spectral radius is below 1. Phi and
Gamma are read off the actual :class:`baselines.impedance_filter.ImpedanceFilter`
update (:func:`filter_matrices`); with beta = b/m and E = exp(-beta T) they are

    ZOH:   Phi = [[1, (1 - E)/beta], [0, E]],          Gamma = [(T - (1 - E)/beta)/b, (1 - E)/b]
    Euler: Phi = [[1, T (1 - beta T)], [0, 1 - beta T]], Gamma = [T^2/m, T/m]

The limit in closed form (k_v = 0)
----------------------------------
With k_v = 0 the d row decouples (eigenvalue 1 - a) and the (x, v) block has
trace 1 + Phi11 - Gamma0 K and determinant Phi11 + K (Phi01 Gamma1 - Gamma0 Phi11).
Jury's conditions (det < 1, 1 - tr + det > 0, 1 + tr + det > 0) give
(:func:`k0kf_limit_formula`):

    ZOH:   K < b beta (e^{beta T} - 1)/(e^{beta T} - 1 - beta T)     (complex pair leaves the unit circle)
           K < 2 b / (T - (2/beta) tanh(beta T / 2))                (a real pole through -1)
    Euler: det = 1 - beta T (so unstable for any gain once b T/m >= 2), and
           K < m (4 - 2 beta T) / T^2                              (a real pole through -1)
           (K >= k_e, so already b T/m > 2 - k_e T^2/(2m), 1.98 for k_e = 1e4 and T = 2 ms,
           leaves no stable k0 k_f)

and k0 k_f < K_max/k_e - 1. For ZOH both bounds are 2b/T to leading order (the
first for beta T << 1, where it is (2b/T)(1 + beta T/6); the second for
beta T >> 1, where it is 2b/(T - 2m/b)), and K_max/(2b/T) stays within 1 .. 1.5
for every b, so

    k0 k_f  <~  2 b / (k_e T) - 1           (ZOH; :func:`k0kf_limit_large_b`)

In the large-b regime the dominant pole is real, lambda ~ 1 - (1 + k0 k_f) k_e (T - m/b)/b,
the sampled version of the continuous lag (1 + k0 k_f) k_e / b: the filter is a
pure integrator of gain 1/b and the loop goes unstable when one period's
correction overshoots the equilibrium by more than a factor two. The numbers
(m = 1, T = 2 ms, k_e = 1e4, k_v = 0): b = 100 gives k0 k_f < 9.3446 (ZOH) and
< 89 (Euler, exactly m (4 - 2 b T/m)/(k_e T^2) - 1); b = 3e4 gives 3102.4 (ZOH).
Raising b raises the ZOH limit in proportion; it *lowers* the Euler limit. The
paper's gains (K = 1e10 against a limit of about 1e5) give a spectral radius of
1.3e5 at 500 Hz: the force error is multiplied by about 1e5 in one step.

What a sampled loop can use: in continuous time k0 k_v de_f/dt = k0 k_v k_e x_dc' in
contact, a damping; put it in the filter instead, b' = b + k0 k_v k_e, k_v = 0
(:func:`sampled_equivalent_gains`): the paper's k_f then runs at 500 Hz (K = 1e10 <
2 b'/T = 2.6e11) with the continuous-time tau and e_ss at the nominal k_e.

Checked against the arm
-----------------------
:func:`sweep_k_e_on_arm` runs the law on ``FTI/ForceTracking-v0`` (a fig6 press
with k_e replaced, 2 s) and classifies each episode. The arm is not the ideal
plant: its inner loop (differential IK + computed torque, gains K_x = 60 1/s,
K_v = 240 1/s, :class:`fti_env.arm.InnerLoop`) follows x_c with a lag, torques are
held over the control period and limited. :func:`inner_loop_closed_loop_matrix`
adds a 1-DoF model of it (effective mass Lambda along the normal,
x'' = K_v (K_x (x_c - x) - x') - f/Lambda, the acceleration command held over T,
the wall acting continuously), which the sweep also reports. Findings and the
figure: ``docs/sampled_stability.md``; regenerate with
``python -m fti.studies.sampled_stability``.
"""

from __future__ import annotations

import argparse
import copy
import math
from pathlib import Path

import numpy as np
from scipy.linalg import expm

from baselines.impedance_filter import DISCRETIZATIONS, ImpedanceFilter
from baselines.lee_buss import LeeBuss, LeeBussGains
from fti_env.ideal_plant import IdealPlant
from fti_env.observation import IDX
from fti_env.validation import ConfigError, choice, non_negative, positive


FIGURE_DIR = Path("docs") / "figures"  # under the working directory (the checkout's docs when run from its root)
DIVERGED_REASONS = ("diverged", "safety_limit", "joint_limit", "contact_lost")
K_V_VALUES_S = (0.0, 1.0e-4, 1.0e-3, 1.0e-2, 0.1)
OSCILLATION_RMS_N = 1.0  # RMS step-to-step force change over the last quarter above this: "oscillating"


def _gains(gains) -> LeeBussGains:
    if not isinstance(gains, LeeBussGains):
        raise ConfigError(f"gains: expected LeeBussGains, got {type(gains).__name__}")
    return gains


# ---------------------------------------------------------------------------- the filter
def filter_matrices(m_kg: float, b_n_s_per_m: float, dt_s: float, discretization: str = "zoh"):
    """(Phi, Gamma) of one step of the law's filter (k = 0), read off :class:`ImpedanceFilter`.

    The update is linear, so probing it with unit states and a unit input gives the
    exact matrices the controller uses: [x, v]_n+1 = Phi [x, v]_n + Gamma w_n.
    """
    flt = ImpedanceFilter(positive("m_kg", m_kg), positive("b_n_s_per_m", b_n_s_per_m), 0.0,
                          positive("dt_s", dt_s), choice("discretization", discretization, DISCRETIZATIONS))
    phi = np.zeros((2, 2))
    for j in range(2):
        state = [0.0, 0.0]
        state[j] = 1.0
        flt.reset(*state)
        flt.step(0.0)
        phi[:, j] = (flt.x, flt.v)
    flt.reset(0.0, 0.0)
    flt.step(1.0)
    return phi, np.array([flt.x, flt.v])


def filter_matrices_formula(m_kg: float, b_n_s_per_m: float, dt_s: float, discretization: str = "zoh"):
    """The same (Phi, Gamma) in closed form (module docstring)."""
    m, b, t = positive("m_kg", m_kg), positive("b_n_s_per_m", b_n_s_per_m), positive("dt_s", dt_s)
    beta = b / m
    if choice("discretization", discretization, DISCRETIZATIONS) == "zoh":
        one_minus_e = -math.expm1(-beta * t)
        phi = np.array([[1.0, one_minus_e / beta], [0.0, 1.0 - one_minus_e]])
        gamma = np.array([(t - one_minus_e / beta) / b, one_minus_e / b])
    else:
        phi = np.array([[1.0, t * (1.0 - beta * t)], [0.0, 1.0 - beta * t]])
        gamma = np.array([t * t / m, t / m])
    return phi, gamma


def _alpha(dt_s: float, de_f_cutoff_hz: float) -> float:
    return 1.0 - math.exp(-2.0 * math.pi * positive("de_f_cutoff_hz", de_f_cutoff_hz) * dt_s)


# ---------------------------------------------------------------------------- the ideal plant
def closed_loop_matrix(gains: LeeBussGains, k_e_n_per_m: float, dt_s: float, de_f_cutoff_hz: float = 50.0):
    """M of s_n+1 = M s_n, s = (x_dc, x_dc', d) deviations: LeeBuss on IdealPlant in contact."""
    g = _gains(gains)
    k_e, t = positive("k_e_n_per_m", k_e_n_per_m), positive("dt_s", dt_s)
    phi, gam = filter_matrices(g.m_kg, g.b_n_s_per_m, t, g.discretization)
    big_k = (1.0 + g.k0_n_per_m * g.k_f) * k_e
    big_kv = g.k0_n_per_m * g.k_v_s
    a = _alpha(t, de_f_cutoff_hz)
    c = a * k_e / t
    r0 = [phi[0, 0] - gam[0] * big_k, phi[0, 1], -gam[0] * big_kv]
    r1 = [phi[1, 0] - gam[1] * big_k, phi[1, 1], -gam[1] * big_kv]
    r2 = [c * (r0[0] - 1.0), c * r0[1], 1.0 - a + c * r0[2]]
    return np.array([r0, r1, r2])


def spectral_radius(gains: LeeBussGains, k_e_n_per_m: float, dt_s: float, de_f_cutoff_hz: float = 50.0) -> float:
    """max |eig(M)| of :func:`closed_loop_matrix`: < 1 stable, > 1 the force error grows by it per step."""
    return float(np.max(np.abs(np.linalg.eigvals(closed_loop_matrix(gains, k_e_n_per_m, dt_s, de_f_cutoff_hz)))))


def _largest_stable(rho_of_k0kf, rel_tol: float = 1e-10, upper: float = 1e12) -> float:
    """Largest x >= 0 with rho(x) < 1, assuming the stable set is [0, limit): a geometric scan
    for the first unstable value, then bisection. NaN if x = 0 is unstable, inf if none below upper."""
    if rho_of_k0kf(0.0) >= 1.0:
        return math.nan
    lo, x = 0.0, 1e-3
    while rho_of_k0kf(x) < 1.0:
        lo, x = x, x * 2.0
        if x > upper:
            return math.inf
    hi = x
    while hi - lo > rel_tol * hi:
        mid = 0.5 * (lo + hi)
        if rho_of_k0kf(mid) < 1.0:
            lo = mid
        else:
            hi = mid
    return lo


def max_stable_k0kf(b_n_s_per_m: float, k_e_n_per_m: float, dt_s: float, discretization: str = "zoh",
                    k_v_s: float = 0.0, m_kg: float = 1.0, k0_n_per_m: float = 1.0e3,
                    de_f_cutoff_hz: float = 50.0) -> float:
    """Largest stable k0 k_f of the sampled loop on the ideal plant (bisection on :func:`spectral_radius`).

    k_v_s is the paper's k_v (s), so K_v = k0 k_v. NaN if even k0 k_f = 0 is unstable
    (Euler with b T/m >= 2).
    """
    k0 = positive("k0_n_per_m", k0_n_per_m)
    base = LeeBussGains(m_kg=m_kg, b_n_s_per_m=b_n_s_per_m, k0_n_per_m=k0, k_f=0.0,
                        k_v_s=non_negative("k_v_s", k_v_s), discretization=discretization)
    return _largest_stable(lambda k0kf: spectral_radius(base.replace(k_f=k0kf / k0), k_e_n_per_m, dt_s,
                                                        de_f_cutoff_hz))


def k0kf_limit_formula(b_n_s_per_m: float, k_e_n_per_m: float, dt_s: float, discretization: str = "zoh",
                       m_kg: float = 1.0) -> float:
    """The exact k_v = 0 limit from Jury's conditions (module docstring); NaN if even k0 k_f = 0 is unstable."""
    b, k_e, t, m = (positive("b_n_s_per_m", b_n_s_per_m), positive("k_e_n_per_m", k_e_n_per_m),
                    positive("dt_s", dt_s), positive("m_kg", m_kg))
    beta = b / m
    x = beta * t
    if choice("discretization", discretization, DISCRETIZATIONS) == "zoh":
        k_det = b * beta * math.expm1(x) / (math.expm1(x) - x)
        k_flip = 2.0 * b / (t - (2.0 / beta) * math.tanh(0.5 * x))
        k_max = min(k_det, k_flip)
    else:
        k_max = m * (4.0 - 2.0 * x) / (t * t)
    limit = k_max / k_e - 1.0
    return limit if limit >= 0.0 else math.nan  # < 0: even k0 k_f = 0 is unstable


def k0kf_limit_large_b(b_n_s_per_m: float, k_e_n_per_m: float, dt_s: float) -> float:
    """The ZOH rule of thumb k0 k_f < 2 b/(k_e T) - 1 (within a factor 1.5 for every b)."""
    return 2.0 * positive("b_n_s_per_m", b_n_s_per_m) / (positive("k_e_n_per_m", k_e_n_per_m)
                                                        * positive("dt_s", dt_s)) - 1.0


def dominant_pole_large_b(gains: LeeBussGains, k_e_n_per_m: float, dt_s: float) -> float:
    """lambda ~ 1 - (1 + k0 k_f) k_e (T - m/b)/b: the slow real pole for ZOH, b T/m >> 1, k_v = 0."""
    g = _gains(gains)
    return 1.0 - (1.0 + g.k0_n_per_m * g.k_f) * k_e_n_per_m * (dt_s - g.m_kg / g.b_n_s_per_m) / g.b_n_s_per_m


def sampled_equivalent_gains(gains: LeeBussGains, k_e_nominal_n_per_m: float) -> LeeBussGains:
    """The paper's law with its derivative term moved into the damping: b' = b + k0 k_v k_e, k_v = 0.

    In continuous time and in contact, de_f/dt = k_e x_dc' (flat wall, constant f_d), so
    k0 k_v de_f/dt = k0 k_v k_e x_dc' is a damping term: the closed loop of (6)-(9) is that of
    the filter m x'' + (b + k0 k_v k_e) x' = f - k0 k_f e_f (same poles, same e_ss, same
    tau = 26 ms for the paper's gains). Sampled, that damping sits inside the exactly
    discretized filter instead of acting through a measured, filtered, delayed derivative,
    and the ZOH limit K < 2 b'/T becomes 1e10 < 2.6e11 at 500 Hz: stable. Exact only at
    k_e = k_e_nominal (the wall's k_e is unknown); elsewhere tau scales with k_e,nominal/k_e.
    """
    g = _gains(gains)
    k_e = positive("k_e_nominal_n_per_m", k_e_nominal_n_per_m)
    return g.replace(b_n_s_per_m=g.b_n_s_per_m + g.k0_n_per_m * g.k_v_s * k_e, k_v_s=0.0)


def simulate_ideal(gains: LeeBussGains, k_e_n_per_m: float, dt_s: float, x_d_m: float, f_d_n: float,
                   n_steps: int, x_e_m: float = 0.4, de_f_cutoff_hz: float = 50.0,
                   x0_m: float | None = None) -> dict[str, np.ndarray]:
    """Run LeeBuss on IdealPlant for n_steps; arrays over steps 0..n (obs) and the filter state.

    LeeBuss starts its filter at the tool, x_dc(0) = x_d - x0. ``x0_m`` defaults to x_d
    (x_dc(0) = 0, f(0) = k_e (x_d - x_e): in contact from the first step, so the linear
    model applies from step 0); IdealPlant's own default x0 = x_e is the just-contact start.
    """
    plant = IdealPlant(k_e_n_per_m, f_d_n, x_d_m, x_e_m=x_e_m, control_hz=1.0 / positive("dt_s", dt_s),
                       de_f_cutoff_hz=de_f_cutoff_hz, x0_m=x_d_m if x0_m is None else x0_m)
    ctrl = LeeBuss(_gains(gains))
    obs = plant.reset()
    ctrl.reset(plant.dt, plant.x_dc_scale_m)
    rows = [(obs[IDX["f_n"]], obs[IDX["e_f_n"]], obs[IDX["de_f_dt_n_per_s"]], obs[IDX["x_dc_m"]], 0.0, 0.0)]
    for _ in range(int(n_steps)):
        obs = plant.step(ctrl.act(obs))
        rows.append((obs[IDX["f_n"]], obs[IDX["e_f_n"]], obs[IDX["de_f_dt_n_per_s"]], obs[IDX["x_dc_m"]],
                     ctrl.filter.x, ctrl.filter.v))
    a = np.array(rows, dtype=np.float64)
    return {"f_n": a[:, 0], "e_f_n": a[:, 1], "de_f_dt_n_per_s": a[:, 2], "x_dc_m": a[:, 3],
            "filter_x_m": a[:, 4], "filter_v_m_per_s": a[:, 5]}


def steps_to_exceed(gains: LeeBussGains, k_e_n_per_m: float, dt_s: float, force_limit_n: float = 300.0,
                    x_d_m: float = 0.42, f_d_n: float = 50.0, max_steps: int = 1000) -> int:
    """Steps until |f| exceeds force_limit_n on the ideal plant from the paper's just-contact start
    (IdealPlant's default x0 = x_e); -1 if it never does within max_steps."""
    plant = IdealPlant(k_e_n_per_m, f_d_n, x_d_m, control_hz=1.0 / positive("dt_s", dt_s))
    ctrl = LeeBuss(_gains(gains))
    obs = plant.reset()
    ctrl.reset(plant.dt, plant.x_dc_scale_m)
    for n in range(1, max_steps + 1):
        obs = plant.step(ctrl.act(obs))
        if abs(obs[IDX["f_n"]]) > force_limit_n:
            return n
    return -1


# ---------------------------------------------------------------------------- a 1-DoF inner loop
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


# ---------------------------------------------------------------------------- the 7-DoF arm
def arm_scenario(k_e_n_per_m: float, control_hz: int, duration_s: float = 2.0, physics_hz: int = 2000,
                 base: str = "paper/fig6") -> dict:
    """``base`` as a dict with a constant k_e, a shorter duration and the given rates."""
    from fti_env.scenario_catalog import load_scenario

    cfg = copy.deepcopy(load_scenario(base).to_config())
    cfg["wall"]["stiffness"] = {"kind": "constant", "k_e_n_per_m": positive("k_e_n_per_m", k_e_n_per_m)}
    cfg.update(duration_s=duration_s, control_hz=control_hz, physics_hz=physics_hz)
    return cfg


def arm_normal_mass_kg(env) -> float:
    """Lambda = 1/(J_x M^-1 J_x^T): the arm's effective mass along the wall normal at its current pose."""
    import mujoco

    m, d = env.unwrapped.model, env.unwrapped.data
    mujoco.mj_forward(m, d)
    jac = np.zeros((3, m.nv))
    mujoco.mj_jacSite(m, d, jac, None, m.site("tool_tip").id)
    jx = jac[0].copy().reshape(1, -1)
    minv_jx = np.zeros_like(jx)
    mujoco.mj_solveM(m, d, minv_jx, jx)
    return float(1.0 / (jx @ minv_jx.T).item())


def _make_env(scenario_cfg: dict):
    import gymnasium as gym

    import fti_env

    gym.register_envs(fti_env)
    return gym.make("FTI/ForceTracking-v0", scenario=scenario_cfg)


def run_arm_episode(gains: LeeBussGains, scenario_cfg: dict, seed: int = 0, env=None) -> dict:
    """One episode of LeeBuss on ``FTI/ForceTracking-v0``; returns steps, termination and the force trace.

    The controller contract of :mod:`baselines.controller` (``reset`` then ``act`` per
    step; LeeBuss starts its filter at the tool, x_c(0) = x(0) = x_e, the just-contact
    start). ``env``: an env to reuse (reset with ``options={"scenario": scenario_cfg}``);
    by default a new one. ``first_saturated_step``: the first step whose x_dc reached the
    action limit ``x_dc_scale_m`` (None if none).
    """
    own = env is None
    if own:
        env = _make_env(scenario_cfg)
    try:
        obs, info = env.reset(seed=seed, options={"scenario": scenario_cfg})
        u = env.unwrapped
        ctrl = LeeBuss(_gains(gains))
        ctrl.reset(u.dt, u.x_dc_scale_m)
        forces, reason, steps, first_clip = [], None, 0, None
        while True:
            obs, _, terminated, truncated, info = env.step(ctrl.act(obs))
            steps += 1
            forces.append(info["f_true_n"])
            if first_clip is None and abs(ctrl.x_dc) >= u.x_dc_scale_m:
                first_clip = steps
            if terminated:
                reason = info["termination_reason"]
                break
            if truncated:
                break
        return {"steps": steps, "n_steps_max": u.scenario.n_control_steps, "terminated": reason is not None,
                "reason": reason, "f_n": np.array(forces), "first_saturated_step": first_clip}
    finally:
        if own:
            env.close()


def classify_episode(ep: dict) -> str:
    """``diverged`` (terminated: diverged, safety_limit, joint_limit, contact_lost), ``oscillating``
    (RMS step-to-step force change over the last quarter above OSCILLATION_RMS_N), else ``stable``."""
    if ep["terminated"]:
        return "diverged"
    f = ep["f_n"]
    tail = f[-max(4, len(f) // 4):]
    return "oscillating" if float(np.sqrt(np.mean(np.diff(tail) ** 2))) > OSCILLATION_RMS_N else "stable"


def sweep_k_e_on_arm(gains: LeeBussGains, k_e_values, control_hz: int, duration_s: float = 2.0,
                     physics_hz: int = 2000, lambda_kg: float | None = None) -> list[dict]:
    """Run ``gains`` on the arm for each k_e; each record holds the outcome next to the predictions.

    ``predicted_stable_ideal``: spectral radius of the ideal-plant loop < 1;
    ``predicted_stable_inner``: the same with the 1-DoF inner-loop model (Lambda measured at
    the start pose unless ``lambda_kg`` is given; K_x, K_v from the env's inner loop).
    """
    g = _gains(gains)
    dt = 1.0 / positive("control_hz", control_hz)
    k_e_values = [positive("k_e_values[]", k) for k in k_e_values]
    env = _make_env(arm_scenario(k_e_values[0], control_hz, duration_s, physics_hz))
    try:
        env.reset(seed=0)
        lam = arm_normal_mass_kg(env) if lambda_kg is None else positive("lambda_kg", lambda_kg)
        inner = {"k_x_per_s": env.unwrapped.inner.k_x, "k_v_per_s": env.unwrapped.inner.k_v}
        out = []
        for k_e in k_e_values:
            ep = run_arm_episode(g, arm_scenario(k_e, control_hz, duration_s, physics_hz), env=env)
            f = ep["f_n"]
            rho_ideal = spectral_radius(g, k_e, dt)
            rho_inner = inner_loop_spectral_radius(g, k_e, dt, lam, **inner)
            out.append({"k_e_n_per_m": float(k_e), "k0_k_f": g.k0_n_per_m * g.k_f, "b_n_s_per_m": g.b_n_s_per_m,
                        "control_hz": control_hz, "steps": ep["steps"], "n_steps_max": ep["n_steps_max"],
                        "reason": ep["reason"], "outcome": classify_episode(ep),
                        "final_f_n": float(f[-1]) if len(f) else math.nan,
                        "rho_ideal": rho_ideal, "predicted_stable_ideal": rho_ideal < 1.0,
                        "rho_inner": rho_inner, "predicted_stable_inner": rho_inner < 1.0, "lambda_kg": lam,
                        **inner})
        return out
    finally:
        env.close()


def arm_grid(b_n_s_per_m: float, k0kf_values, k_e_values, control_hz_values=(500, 1000),
             duration_s: float = 2.0, m_kg: float = 1.0, k0_n_per_m: float = 1.0e3) -> list[dict]:
    """:func:`sweep_k_e_on_arm` over a grid of k0 k_f (k_v = 0, ZOH) and control rates."""
    records = []
    for hz in control_hz_values:
        for k0kf in k0kf_values:
            g = LeeBussGains(m_kg=m_kg, b_n_s_per_m=b_n_s_per_m, k0_n_per_m=k0_n_per_m, k_f=k0kf / k0_n_per_m,
                             k_v_s=0.0)
            records += sweep_k_e_on_arm(g, k_e_values, hz, duration_s)
    return records


def paper_gains_on_arm(control_hz_values=(500, 1000), k_e_n_per_m: float = 1.0e4) -> list[dict]:
    """The paper's gains on the arm (fig6 press with k_e): steps until termination, and on the ideal plant."""
    g = LeeBuss.PRESETS["paper"]
    out = []
    for hz in control_hz_values:
        ep = run_arm_episode(g, arm_scenario(k_e_n_per_m, hz))
        out.append({"control_hz": hz, "steps": ep["steps"], "reason": ep["reason"],
                    "time_s": ep["steps"] / hz, "max_f_n": float(np.max(ep["f_n"])),
                    "first_saturated_step": ep["first_saturated_step"],
                    "rho_ideal": spectral_radius(g, k_e_n_per_m, 1.0 / hz),
                    "ideal_steps_to_300_n": steps_to_exceed(g, k_e_n_per_m, 1.0 / hz)})
    return out


def gains_report(gains: LeeBussGains, k_e_values=(1.0e3, 1.0e4, 1.0e5), control_hz: int = 500,
                 duration_s: float = 2.0) -> list[dict]:
    """For one set of gains: ideal-plant and inner-loop spectral radii and the arm's outcome per k_e."""
    recs = sweep_k_e_on_arm(gains, k_e_values, control_hz, duration_s)
    for r in recs:
        r["final_e_f_n"] = 50.0 - r["final_f_n"]  # the fig6 press: f_d = 50 N
    return recs


# ---------------------------------------------------------------------------- figure and report
def plot_stability_sweep(records: list[dict], path, b_n_s_per_m: float, k_e_range=(1.0e3, 1.0e5),
                         m_kg: float = 1.0, lambda_kg: float | None = None) -> Path:
    """k_e (log) against k0 k_f (log): the ideal-plant boundary for 500 Hz and 1 kHz, the
    inner-loop model's boundary, and the arm's outcomes, one panel per control rate."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    rates = sorted({r["control_hz"] for r in records})
    k_grid = np.logspace(math.log10(k_e_range[0]), math.log10(k_e_range[1]), 40)
    fig = Figure(figsize=(6.0 * len(rates), 5.0), layout="constrained")
    FigureCanvasAgg(fig)
    axes = [fig.add_subplot(1, len(rates), i + 1) for i in range(len(rates))]
    lam = lambda_kg if lambda_kg is not None else next((r["lambda_kg"] for r in records if r.get("lambda_kg")), None)
    style = {"stable": ("o", "C2"), "oscillating": ("^", "C1"), "diverged": ("x", "C3")}
    for ax, hz in zip(axes, rates):
        for other in (500, 1000):
            lim = [k0kf_limit_formula(b_n_s_per_m, k, 1.0 / other, "zoh", m_kg) for k in k_grid]
            ax.plot(k_grid, lim, color="k", lw=2.0 if other == hz else 0.8, ls="-" if other == hz else ":",
                    label=f"ideal plant, {other} Hz" + (" (this panel)" if other == hz else ""))
        if lam is not None:
            g = LeeBussGains(m_kg=m_kg, b_n_s_per_m=b_n_s_per_m, k_f=0.0, k_v_s=0.0)
            lim = [inner_loop_max_stable_k0kf(g, k, 1.0 / hz, lam) for k in k_grid]
            ax.plot(k_grid, lim, color="C0", lw=1.6, ls="--", label=f"1-DoF inner-loop model, {hz} Hz")
        for outcome, (marker, color) in style.items():
            sel = [r for r in records if r["control_hz"] == hz and r["outcome"] == outcome]
            if sel:
                ax.scatter([r["k_e_n_per_m"] for r in sel], [r["k0_k_f"] for r in sel], marker=marker, c=color,
                           s=36, label=f"arm: {outcome}", zorder=3)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ks = [r["k0_k_f"] for r in records]
        ax.set_ylim(0.7 * min(ks), 1.5 * max(ks))
        ax.set(xlabel="wall stiffness k_e [N/m]", ylabel="k0 k_f",
               title=f"{hz} Hz control: b = {b_n_s_per_m:g} N s/m, m = {m_kg:g} kg, k_v = 0, ZOH")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=3)
    fig.suptitle("Sampled Lee & Buss loop: stable below the lines (analytic), arm episodes of 2 s (markers)",
                 fontsize=10)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    return path


def limits_table(b_values=(1e2, 1e3, 1e4, 3e4), k_e_n_per_m: float = 1.0e4, rates_hz=(500, 1000)) -> list[dict]:
    """Largest stable k0 k_f (k_v = 0) on the ideal plant: bisection, exact formula, rule of thumb."""
    rows = []
    for hz in rates_hz:
        t = 1.0 / hz
        for b in b_values:
            rows.append({"control_hz": hz, "b_n_s_per_m": b,
                         "zoh": max_stable_k0kf(b, k_e_n_per_m, t, "zoh"),
                         "zoh_formula": k0kf_limit_formula(b, k_e_n_per_m, t, "zoh"),
                         "rule_2b_over_keT": k0kf_limit_large_b(b, k_e_n_per_m, t),
                         "euler": max_stable_k0kf(b, k_e_n_per_m, t, "euler"),
                         "euler_formula": k0kf_limit_formula(b, k_e_n_per_m, t, "euler")})
    return rows


def main(argv=None) -> dict:
    parser = argparse.ArgumentParser(description="Stability limit of the sampled Lee & Buss loop; arm sweep.")
    parser.add_argument("--out", default=str(FIGURE_DIR / "stability_sweep.png"), help="sweep figure path")
    parser.add_argument("--b", type=float, default=3.0e4, help="target damping b of the arm sweep [N s/m]")
    args = parser.parse_args(argv)
    print("Largest stable k0 k_f on the ideal plant, k_e = 1e4 N/m, m = 1 kg, k_v = 0:")
    print("| rate [Hz] | b [N s/m] | ZOH (bisection) | ZOH (formula) | 2b/(k_e T) - 1 | Euler (bisection) "
          "| Euler (formula) |")
    print("|---|---|---|---|---|---|---|")
    table = limits_table()
    for r in table:
        print(f"| {r['control_hz']} | {r['b_n_s_per_m']:g} | {r['zoh']:.6g} | {r['zoh_formula']:.6g} "
              f"| {r['rule_2b_over_keT']:.6g} | {r['euler']:.6g} | {r['euler_formula']:.6g} |")
    print("\nLargest stable k0 k_f with the filtered derivative, 500 Hz, k_e = 1e4 N/m (nan: none):")
    print("| b [N s/m] | " + " | ".join(f"k_v = {kv:g} s" for kv in K_V_VALUES_S) + " |")
    print("|---|" + "---|" * len(K_V_VALUES_S))
    for b in (1.0e2, 3.0e4):
        lims = [max_stable_k0kf(b, 1.0e4, 0.002, "zoh", k_v_s=kv) for kv in K_V_VALUES_S]
        print(f"| {b:g} | " + " | ".join(f"{v:.4g}" for v in lims) + " |")
    paper = LeeBuss.PRESETS["paper"]
    print("\nThe paper's gains (m, b, k0, k_f, k_v) = (1, 100, 1e3, 1e3, 26), k_e = 1e4 N/m:")
    print("| rate [Hz] | spectral radius ZOH | spectral radius Euler | ideal plant: steps to |f| > 300 N "
          "| arm: steps to termination | arm: reason | arm: max f [N] |")
    print("|---|---|---|---|---|---|---|")
    on_arm = paper_gains_on_arm()
    for r in on_arm:
        rho_e = spectral_radius(paper.replace(discretization="euler"), 1e4, 1.0 / r["control_hz"])
        print(f"| {r['control_hz']} | {r['rho_ideal']:.4g} | {rho_e:.4g} | {r['ideal_steps_to_300_n']} "
              f"| {r['steps']} | {r['reason']} | {r['max_f_n']:.4g} |")
    print("\nGains a 500 Hz loop can use (arm: fig6 press, 2 s, k_e constant):")
    print("| gains | k_e [N/m] | spectral radius, ideal plant | spectral radius, inner-loop model | arm outcome "
          "| arm e_f at 2 s [N] |")
    print("|---|---|---|---|---|---|")
    candidates = {"paper, derivative moved into b (b' = b + k0 k_v 1e4)": sampled_equivalent_gains(paper, 1.0e4),
                  "k0 k_f = 1e3, b = 2.6e5, k_v = 0 (same (1 + k0 k_f)/b)":
                      LeeBussGains(b_n_s_per_m=2.6e5, k_f=1.0, k_v_s=0.0)}
    tuned = LeeBuss.presets().get("tuned") if hasattr(LeeBuss, "presets") else None
    if tuned is not None:
        candidates["tuned (configs/tuned/lee_buss.yaml)"] = tuned
    reports = {}
    for label, g in candidates.items():
        reports[label] = gains_report(g)
        for r in reports[label]:
            print(f"| {label} | {r['k_e_n_per_m']:g} | {r['rho_ideal']:.4f} | {r['rho_inner']:.4f} "
                  f"| {r['outcome']} {r['reason'] or ''} | {r['final_e_f_n']:.3g} |")
    k_e_values = np.logspace(3.0, 5.0, 9)
    k0kf_values = np.round(np.logspace(1.0, 4.5, 15), 1)
    records = arm_grid(args.b, k0kf_values, k_e_values)
    path = plot_stability_sweep(records, args.out, args.b)
    print(f"\nArm sweep at b = {args.b:g} N s/m ({len(records)} episodes of 2 s), wrote {path}")
    for hz in sorted({r["control_hz"] for r in records}):
        sel = [r for r in records if r["control_hz"] == hz]
        agree_ideal = sum((r["outcome"] == "stable") == r["predicted_stable_ideal"] for r in sel)
        agree_inner = sum((r["outcome"] == "stable") == r["predicted_stable_inner"] for r in sel)
        unstable_but_ideal_ok = sum(r["outcome"] != "stable" and r["predicted_stable_ideal"] for r in sel)
        stable_but_ideal_not = sum(r["outcome"] == "stable" and not r["predicted_stable_ideal"] for r in sel)
        print(f"{hz} Hz: {agree_ideal}/{len(sel)} agree with the ideal-plant prediction "
              f"({unstable_but_ideal_ok} unstable on the arm though predicted stable, {stable_but_ideal_not} "
              f"stable though predicted unstable); {agree_inner}/{len(sel)} with the inner-loop model")
        print("| k_e [N/m] | largest stable k0 k_f on the arm (grid) | smallest unstable | ideal-plant limit "
              "| inner-loop model limit |")
        print("|---|---|---|---|---|")
        lam = sel[0]["lambda_kg"]
        for k_e in k_e_values:
            rs = sorted((r for r in sel if r["k_e_n_per_m"] == k_e), key=lambda r: r["k0_k_f"])
            st = [r["k0_k_f"] for r in rs if r["outcome"] == "stable"]
            un = [r["k0_k_f"] for r in rs if r["outcome"] != "stable"]
            g = LeeBussGains(b_n_s_per_m=args.b, k_f=0.0, k_v_s=0.0)
            print(f"| {k_e:.4g} | {max(st) if st else '-'} | {min(un) if un else '-'} "
                  f"| {k0kf_limit_formula(args.b, k_e, 1.0 / hz):.4g} "
                  f"| {inner_loop_max_stable_k0kf(g, k_e, 1.0 / hz, lam):.4g} |")
    return {"limits": table, "paper_on_arm": on_arm, "candidates": reports, "sweep": records}


if __name__ == "__main__":
    main()
