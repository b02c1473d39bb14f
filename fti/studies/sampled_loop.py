"""The sampled Lee & Buss loop on the ideal plant: its matrix, its stability limit, the rule of thumb.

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

and k0 k_f < K_max/k_e - 1.

The rule of thumb and how far it is off
---------------------------------------
Divided by 2b/T both ZOH bounds depend on x = beta T = b T/m alone
(:func:`zoh_limit_ratio`):

    r_det(x)  = x / (2 (1 - x/(e^x - 1)))   = 1 + x/6 + O(x^2)      (x -> 0)
    r_flip(x) = 1 / (1 - (2/x) tanh(x/2))   = 1 + 2/x + O(1/x^2)    (x -> inf)
    R(x) = K_max / (2b/T) = min(r_det, r_flip)

R is 1 at both ends and peaks where the two bounds cross, at x* = 3.7208 with
R(x*) = 2.0496 (:func:`zoh_limit_ratio_peak`; b = 1860 N s/m at m = 1 kg, T = 2 ms).
It is at least 1 everywhere, so

    (1 + k0 k_f) < 2 b / (k_e T)            (ZOH; :func:`k0kf_limit_large_b`)

is a safe (sufficient) bound at every b, conservative by the factor R(beta T):
within 1.5 only for beta T < 2.149 or beta T > 5.969 (at T = 2 ms, m = 1 kg: b
below 1075 or above 2985 N s/m); between, the true limit is up to 2.05 times the
rule's (b = 1860, k_e = 1e4: k0 k_f < 380 against the rule's 185). Figure:
``docs/figures/sampled_limit_ratio.png`` (:func:`plot_limit_ratio`).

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
(:func:`baselines.lee_buss.sampled_equivalent_gains`): the paper's k_f then runs at 500 Hz (K = 1e10 <
2 b'/T = 2.6e11) with the continuous-time tau and e_ss at the nominal k_e.

The arm (7-DoF, inner loop) against these predictions: :mod:`fti.studies.sampled_stability`;
a 1-DoF model of the inner loop: :mod:`fti.studies.inner_loop_model`.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from scipy.optimize import brentq

from baselines.impedance_filter import DISCRETIZATIONS, ImpedanceFilter
from baselines.lee_buss import LeeBuss, LeeBussGains
from fti.studies import new_figure
from fti_env.ideal_plant import IdealPlant
from fti_env.observation import IDX
from fti_env.validation import ConfigError, choice, non_negative, positive


def paper_dt_s() -> float:
    """The control period of the paper's scenarios (``configs/scenarios/paper/fig6.yaml``: 500 Hz)."""
    from fti_env.scenario_catalog import load_scenario

    return 1.0 / load_scenario("paper/fig6").control_hz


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
    flt = ImpedanceFilter(1, choice("discretization", discretization, DISCRETIZATIONS))
    row = np.zeros(1, np.int64)
    flt.set_params(row, positive("m_kg", m_kg), positive("b_n_s_per_m", b_n_s_per_m), 0.0, positive("dt_s", dt_s))
    phi = np.zeros((2, 2))
    for j in range(2):
        state = [0.0, 0.0]
        state[j] = 1.0
        flt.reset(row, *state)
        flt.step(row, np.zeros(1))
        phi[:, j] = (flt.x[0], flt.v[0])
    flt.reset(row, 0.0, 0.0)
    flt.step(row, np.ones(1))
    return phi, np.array([flt.x[0], flt.v[0]])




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
        k_det = b * beta / (1.0 - x / math.expm1(x)) if x < 700.0 else b * beta
        k_flip = 2.0 * b / (t - (2.0 / beta) * math.tanh(0.5 * x))
        k_max = min(k_det, k_flip)
    else:
        k_max = m * (4.0 - 2.0 * x) / (t * t)
    limit = k_max / k_e - 1.0
    return limit if limit >= 0.0 else math.nan  # < 0: even k0 k_f = 0 is unstable


def k0kf_limit_large_b(b_n_s_per_m: float, k_e_n_per_m: float, dt_s: float) -> float:
    """The ZOH rule of thumb k0 k_f < 2 b/(k_e T) - 1: safe at every b, the true (1 + k0 k_f) limit is
    :func:`zoh_limit_ratio` (1 .. 2.05) times the rule's."""
    return 2.0 * positive("b_n_s_per_m", b_n_s_per_m) / (positive("k_e_n_per_m", k_e_n_per_m)
                                                        * positive("dt_s", dt_s)) - 1.0


def dominant_pole_large_b(gains: LeeBussGains, k_e_n_per_m: float, dt_s: float) -> float:
    """lambda ~ 1 - (1 + k0 k_f) k_e (T - m/b)/b: the slow real pole for ZOH, b T/m >> 1, k_v = 0."""
    g = _gains(gains)
    return 1.0 - (1.0 + g.k0_n_per_m * g.k_f) * k_e_n_per_m * (dt_s - g.m_kg / g.b_n_s_per_m) / g.b_n_s_per_m




def zoh_limit_ratio(beta_t: float) -> float:
    """R(x) = K_max/(2b/T) of the ZOH loop (k_v = 0) as a function of x = beta T = b T/m alone (docstring)."""
    x = positive("beta_t", beta_t)
    r_det = x / (2.0 * (1.0 - x / math.expm1(x))) if x < 700.0 else 0.5 * x
    r_flip = 1.0 / (1.0 - (2.0 / x) * math.tanh(0.5 * x))
    return min(r_det, r_flip)


def zoh_limit_ratio_peak() -> tuple[float, float]:
    """(x*, R(x*)): where the two ZOH bounds cross, the worst case of the rule 2b/(k_e T) (3.7208, 2.0496)."""
    def gap(x):
        return x / (2.0 * (1.0 - x / math.expm1(x))) - 1.0 / (1.0 - (2.0 / x) * math.tanh(0.5 * x))

    x_star = brentq(gap, 1.0, 10.0, xtol=1e-14)
    return x_star, zoh_limit_ratio(x_star)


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
                     ctrl.filter.x[0], ctrl.filter.v[0]))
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


def plot_limit_ratio(path, x_range=(1.0e-2, 1.0e3), m_kg: float = 1.0, dt_s: float | None = None) -> Path:
    """R(beta T) = K_max/(2b/T) with its two bounds, the bisection on the loop's matrix as markers,
    and a top axis in b (N s/m) for m and the paper's period."""
    from fti.plots import save_figure

    t = paper_dt_s() if dt_s is None else positive("dt_s", dt_s)
    m = positive("m_kg", m_kg)
    x = np.geomspace(x_range[0], x_range[1], 600)
    r_det = x / (2.0 * (1.0 - x / np.expm1(np.minimum(x, 700.0))))
    r_flip = 1.0 / (1.0 - (2.0 / x) * np.tanh(0.5 * x))
    r = np.minimum(r_det, r_flip)
    x_star, r_star = zoh_limit_ratio_peak()
    k_e = 1.0e4
    x_mark = np.geomspace(x_range[0], 300.0, 25)
    r_mark = [(1.0 + max_stable_k0kf(xi * m / t, k_e, t, "zoh", m_kg=m)) * k_e * t / (2.0 * xi * m / t)
              for xi in x_mark]
    fig = new_figure((7.5, 4.6))
    ax = fig.add_subplot(1, 1, 1)
    ax.plot(x, r_det, color="C0", lw=0.9, ls="--", label="complex pair on the unit circle (det = 1)")
    ax.plot(x, r_flip, color="C1", lw=0.9, ls="--", label="real pole through -1")
    ax.plot(x, r, color="k", lw=2.0, label="R = K_max / (2b/T), the exact limit")
    ax.scatter(x_mark, r_mark, s=18, color="C3", zorder=3, label="bisection on the loop's spectral radius")
    ax.axhline(1.0, color="0.5", lw=0.8)
    ax.axhline(1.5, color="0.5", lw=0.8, ls=":")
    ax.annotate(f"peak {r_star:.4f} at beta T = {x_star:.4f}", (x_star, r_star), (x_star * 4, r_star + 0.15),
                arrowprops={"arrowstyle": "->", "lw": 0.8}, fontsize=8)
    ax.set_xscale("log")
    ax.set_ylim(0.9, 2.6)
    ax.set(xlabel="beta T = b T / m", ylabel="(1 + k0 k_f)_max  /  (2 b / (k_e T))",
           title="ZOH Lee & Buss loop on the ideal plant, k_v = 0: the rule 2b/(k_e T) is safe, "
                 "off by up to 2.05", )
    ax.title.set_fontsize(9)
    sec = ax.secondary_xaxis("top", functions=(lambda xx: xx * m / t, lambda bb: bb * t / m))
    sec.set_xlabel(f"b [N s/m] at m = {m:g} kg, T = {t * 1e3:g} ms")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, loc="upper right")
    return save_figure(fig, path)
