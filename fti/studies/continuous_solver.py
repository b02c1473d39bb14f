"""The continuous-time 1-DoF model of :mod:`fti.studies.paper_case`, solved exactly (and by Radau).

The integrated state: why (x_dc, z) and not (x_dc, x_dc')
---------------------------------------------------------
The K_v de_f/dt term differentiates the force. Where f jumps (the k_e switch of
Figs. 8 and 11) de_f/dt is a Dirac impulse and x_dc' jumps by K_v Delta e_f / m
(-6.5e5 m/s for Fig. 8). We integrate the momentum-like variable

    z = m x_dc' + K_v e_f,   z' = f - k x_dc - K_f e_f - b x_dc'   (from (*)),
    x_dc' = (z - K_v e_f)/m,

which is continuous across such jumps and needs no derivative of f. In either
contact mode (in contact: e_f = k_e x_dc + g, g = f_d - k_e (x_d - x_e(t));
free: e_f = f_d, i.e. the same with k_e = 0 and g = f_d) the system is linear:

    d/dt [x_dc, z] = A [x_dc, z] + B [g, f_d],
    A = [[-K_v k_e/m, 1/m], [-(k_e (1 + K_f - b K_v/m) + k), -b/m]],
    B = [[-K_v/m, 0], [-(1 + K_f - b K_v/m), 1]].

How the solution is computed (``method="exact"``, the default)
---------------------------------------------------------------
On a time grid (``sample_dt_s``, 0.5 ms, plus every k_e switch, every time the
motion reaches a kink of the profile, the motion's start and end, and
log-spaced nodes 1e-10 s .. 3e-4 s after each switch) the wall position x_e(t)
is linearly interpolated and the linear system is advanced with its exact
first-order-hold discretization (the matrix exponential of the augmented
system [[A h, B h, 0], [0, 0, I], [0, 0, 0]], scipy.linalg.expm). The solution
is exact at the nodes for a piecewise-linear x_e(t): exact for flat walls and
for every k_e switch; on the indent and burr only the quintic of the motion
between nodes is interpolated (error in x_e below 1e-9 m, in f below 1e-6 N).
A contact change inside a step is located by bisection and the step split
there. The steady error of Figs. 6-8 comes out as 4.99995e-5 N to 1e-8
relative (the fixed point of the discrete map equals the continuous
equilibrium). ``method="radau"`` integrates the same (x_dc, z) equations with
``scipy.integrate.solve_ivp(method="Radau")`` (rtol 1e-10, exact Jacobian,
integration split at every switch and kink) as an independent check.

Initial condition (the paper's "just contact", f = 0): x(0) = x_e(0), i.e.
x_dc(0) = x_d - x_e(0), and x_dc'(0) = 0. Note that this is not a rest state
of either law (for pure impedance the spring k x_dc(0) = 20 N is unbalanced),
so both start by pressing into the wall.
"""

from __future__ import annotations

import bisect
import dataclasses
import math

import numpy as np
from scipy.integrate import solve_ivp
from scipy.linalg import expm
from scipy.optimize import brentq

from baselines.lee_buss import K_GUARD_M
from fti.studies.paper_case import PaperCase
from fti_env.validation import ConfigError, choice
from fti_env.wall_stiffness import StiffnessSchedule

METHODS = ("exact", "radau")
_SWITCH_LOG_OFFSETS_S = 10.0 ** np.arange(-10.0, -3.4, 0.5)  # 1e-10 .. 3.2e-4 s after a k_e switch


@dataclasses.dataclass
class ContinuousResult:
    """Time series of one run (arrays over the output nodes; a k_e switch appears twice,
    left limit then right limit, at the same time)."""

    case: PaperCase
    method: str
    t_s: np.ndarray
    x_m: np.ndarray
    x_c_m: np.ndarray
    x_d_m: np.ndarray
    x_e_m: np.ndarray
    x_dc_m: np.ndarray
    v_dc_m_per_s: np.ndarray
    f_n: np.ndarray
    f_d_n: np.ndarray
    e_f_n: np.ndarray
    de_f_dt_n_per_s: np.ndarray
    k_e_n_per_m: np.ndarray
    k_x_dc_n: np.ndarray
    k_n_per_m: np.ndarray

    def at(self, t_s: float) -> int:
        """Index of the last output node at or before t_s (the right limit at a switch)."""
        return int(np.searchsorted(self.t_s, t_s, side="right") - 1)


def _system_matrices(case: PaperCase, k_e: float) -> tuple[np.ndarray, np.ndarray]:
    """A, B of d/dt [x_dc, z] = A [x_dc, z] + B [g, f_d] (module docstring); k_e = 0 off the wall.

    Used for the Jacobian of the Radau check; the exact integrator uses :func:`_contact_matrices`
    and :func:`_free_matrices`.
    """
    m, b, kf, kv, k = case.m_kg, case.b_n_s_per_m, case.big_k_f, case.big_k_v_s, case.k_fixed_n_per_m
    c = 1.0 + kf - b * kv / m
    a = np.array([[-kv * k_e / m, 1.0 / m], [-(k_e * c + k), -b / m]])
    bm = np.array([[-kv / m, 0.0], [-c, 1.0]])
    return a, bm


def _contact_matrices(case: PaperCase, k_e: float) -> tuple[np.ndarray, np.ndarray]:
    """In contact, state [e_f, z], input [x_e'(t), x_e(t), 1]:

        e_f' = k_e (x_dc' + x_e') = (k_e/m) z - (k_e K_v/m) e_f + k_e x_e'
        z'   = -(1 + k/k_e + K_f - b K_v/m) e_f - (b/m) z + k x_e + f_d (1 + k/k_e) - k x_d
    """
    m, b, kf, kv, k = case.m_kg, case.b_n_s_per_m, case.big_k_f, case.big_k_v_s, case.k_fixed_n_per_m
    a = np.array([[-k_e * kv / m, k_e / m], [-(1.0 + k / k_e + kf - b * kv / m), -b / m]])
    bm = np.array([[k_e, 0.0, 0.0], [0.0, k, case.f_d_n * (1.0 + k / k_e) - k * case.x_d_m]])
    return a, bm


def _free_matrices(case: PaperCase) -> tuple[np.ndarray, np.ndarray]:
    """Off the wall (f = 0, e_f = f_d), state [x_dc, z], input [x_e'(t), x_e(t), 1]:

        x_dc' = (z - K_v f_d)/m,   z' = -k x_dc - (b/m) z + (b K_v/m - K_f) f_d
    """
    m, b, kf, kv, k, f_d = case.m_kg, case.b_n_s_per_m, case.big_k_f, case.big_k_v_s, case.k_fixed_n_per_m, case.f_d_n
    a = np.array([[0.0, 1.0 / m], [-k, -b / m]])
    bm = np.array([[0.0, 0.0, -kv * f_d / m], [0.0, 0.0, (b * kv / m - kf) * f_d]])
    return a, bm


def _foh(a: np.ndarray, bm: np.ndarray, h: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Exact discretization over h for an input linear in time: xi(h) = P xi0 + G0 u0 + G1 (u1 - u0).

    expm of [[A h, B h, 0], [0, 0, I], [0, 0, 0]] acting on [xi0, u0, u1 - u0].
    """
    n, p = bm.shape
    aug = np.zeros((n + 2 * p, n + 2 * p))
    aug[:n, :n] = a * h
    aug[:n, n:n + p] = bm * h
    aug[n:n + p, n + p:] = np.eye(p)
    e = expm(aug)
    return e[:n, :n], e[:n, n:n + p], e[:n, n + p:]


def _segment_index(schedule: StiffnessSchedule, t_s: float, left: bool = False) -> int:
    times = schedule.switch_times_s
    return bisect.bisect_left(times, t_s) if left else bisect.bisect_right(times, t_s)


def _break_times(case: PaperCase) -> list[float]:
    """Times where x_e(t) or k_e(t) is not smooth: switches, profile kinks reached, motion start/end."""
    mo = case.motion
    out = [t for t in case.k_e.switch_times_s if 0.0 < t < case.duration_s]
    out += [t for t in (mo.start_s, mo.end_s) if 0.0 < t < case.duration_s]
    for s_k in case.profile.kinks():
        if 0.0 < s_k < mo.length_m:
            t_k = brentq(lambda t: mo(t)[0] - s_k, mo.start_s, mo.end_s, xtol=1e-14, rtol=4 * np.finfo(float).eps)
            if 0.0 < t_k < case.duration_s:
                out.append(t_k)
    return sorted(out)


def _nodes(case: PaperCase) -> np.ndarray:
    n = max(1, int(round(case.duration_s / case.sample_dt_s)))
    t = [np.linspace(0.0, case.duration_s, n + 1), np.array(_break_times(case))]
    for t_sw in case.k_e.switch_times_s:
        if 0.0 < t_sw < case.duration_s:
            t.append(t_sw + _SWITCH_LOG_OFFSETS_S)
    t = np.unique(np.concatenate(t))
    t = t[t <= case.duration_s]
    keep = np.concatenate([[True], np.diff(t) > 1e-12 * max(1.0, case.duration_s)])
    return t[keep]


class _ExactIntegrator:
    """Advances the state exactly between nodes (module docstring).

    The state is (contact, x_dc, e_f, z). In contact [e_f, z] is integrated and x_dc
    follows from the force, x_dc = x_d - x_e(t) - (f_d - e_f)/k_e; off the wall
    [x_dc, z] is integrated and e_f = f_d. Integrating e_f itself (not x_dc) keeps the
    force error at full relative precision: e_f = f_d - k_e (x_d - x_e - x_dc) would
    cancel 150 N against 150 N to leave 5e-5 N, and k(t) x_dc = K_f e_f + K_v de_f/dt
    multiplies the error of e_f by K_v^2 k_e/m = 6.8e12.
    """

    MAX_MODE_CHANGES = 8

    def __init__(self, case: PaperCase):
        self.case = case
        self._free = _free_matrices(case)
        self._cache: dict[tuple[bool, float, float], tuple[np.ndarray, np.ndarray, np.ndarray]] = {}

    def _matrices(self, contact: bool, k_e: float, h: float, cache: bool):
        key = (contact, k_e, h)
        if key in self._cache:
            return self._cache[key]
        mats = _foh(*(_contact_matrices(self.case, k_e) if contact else self._free), h)
        if cache:
            self._cache[key] = mats
        return mats

    def inputs(self, t0: float, t1: float) -> tuple[np.ndarray, np.ndarray]:
        """[x_e', x_e, 1] at both ends of (t0, t1), x_e' one-sided from inside the interval."""
        c = self.case
        s0, v0, _ = c.motion(t0)
        s1, v1, _ = c.motion(t1)
        s_mid = c.motion(0.5 * (t0 + t1))[0]
        nudge = 1e-6
        u0 = np.array([c.profile.slope(s0 + nudge * (s_mid - s0)) * v0, c.x_e_at(t0), 1.0])
        u1 = np.array([c.profile.slope(s1 + nudge * (s_mid - s1)) * v1, c.x_e_at(t1), 1.0])
        return u0, u1

    def _advance(self, contact, k_e, xi2, h, u0, u1, cache=True):
        p, g0, g1 = self._matrices(contact, k_e, h, cache)
        return p @ xi2 + g0 @ u0 + g1 @ (u1 - u0)

    def _indicator(self, contact: bool, xi2: np.ndarray, x_e: float) -> float:
        """> 0 in contact: the force f = f_d - e_f (contact state) or the penetration (free state)."""
        c = self.case
        return c.f_d_n - xi2[0] if contact else c.x_d_m - xi2[0] - x_e

    def _to_mode(self, contact: bool, xi2: np.ndarray, k_e: float, x_e: float) -> np.ndarray:
        """Convert [e_f, z] <-> [x_dc, z] at a contact change (z is continuous)."""
        c = self.case
        if contact:  # from free: e_f = f_d - k_e * penetration
            return np.array([c.f_d_n - k_e * (c.x_d_m - xi2[0] - x_e), xi2[1]])
        return np.array([c.x_d_m - x_e - (c.f_d_n - xi2[0]) / k_e, xi2[1]])

    def step(self, contact: bool, xi2: np.ndarray, t0: float, t1: float, k_e: float):
        """(contact, state) at t1 from (contact, state) at t0, with k_e constant on (t0, t1)."""
        c = self.case
        u0, u1 = self.inputs(t0, t1)
        for _ in range(self.MAX_MODE_CHANGES):
            h = t1 - t0
            if self._indicator(contact, xi2, u0[1]) == 0.0:  # touching: contact if a contact step stays in
                trial = self._advance(True, k_e, self._to_mode(True, xi2, k_e, u0[1]) if not contact else xi2,
                                      h, u0, u1)
                if self._indicator(True, trial, u1[1]) > 0.0:
                    if not contact:
                        xi2, contact = self._to_mode(True, xi2, k_e, u0[1]), True
                    return contact, trial
                if contact:
                    xi2, contact = self._to_mode(False, xi2, k_e, u0[1]), False
            out = self._advance(contact, k_e, xi2, h, u0, u1)
            if (self._indicator(contact, out, u1[1]) > 0.0) == contact or self._indicator(contact, out, u1[1]) == 0.0:
                return contact, out
            # the contact state changes inside the step: locate the crossing by bisection, split the step there
            lo, hi = 0.0, 1.0
            for _ in range(60):
                mid = 0.5 * (lo + hi)
                u_mid = u0 + mid * (u1 - u0)
                trial = self._advance(contact, k_e, xi2, mid * h, u0, u_mid, cache=False)
                if (self._indicator(contact, trial, u_mid[1]) > 0.0) == contact:
                    lo = mid
                else:
                    hi = mid
            u_x = u0 + hi * (u1 - u0)
            xi2 = self._advance(contact, k_e, xi2, hi * h, u0, u_x, cache=False)
            xi2[0] = c.f_d_n if contact else c.x_d_m - u_x[1]  # exactly on the surface
            xi2 = self._to_mode(not contact, xi2, k_e, u_x[1])
            contact, t0, u0 = not contact, t0 + hi * h, u_x
        raise RuntimeError(f"{c.name}: more than {self.MAX_MODE_CHANGES} contact changes in one step "
                           f"at t = {t0:.6f} s; reduce sample_dt_s")


def _rows_from(case: PaperCase, t: float, k_e: float, contact: bool, xi2: np.ndarray, x_e_rate: float) -> tuple:
    """(t, k_e, contact, x_dc, e_f, z, x_e') from a mode state."""
    c = case
    if contact:
        e_f = float(xi2[0])
        x_dc = c.x_d_m - c.x_e_at(t) - (c.f_d_n - e_f) / k_e
    else:
        x_dc, e_f = float(xi2[0]), c.f_d_n
    return (t, k_e, float(contact), x_dc, e_f, float(xi2[1]), x_e_rate)


def _integrate_exact(case: PaperCase, nodes: np.ndarray, x_dc0: float, z0: float) -> np.ndarray:
    """Rows (t, k_e, contact, x_dc, e_f, z, x_e'); a k_e switch node twice (left then right limit).

    x_e' at a node is the one the step arriving there used (left-sided at a profile kink):
    the nanosecond transient a kink starts in de_f/dt and k(t) is not resolved by the grid.
    """
    c = case
    integ = _ExactIntegrator(c)
    k_e = c.k_e(0.0)
    x_e0 = c.x_e_at(0.0)
    contact = c.x_d_m - x_dc0 - x_e0 > 0.0
    xi2 = np.array([c.f_d_n - k_e * (c.x_d_m - x_dc0 - x_e0), z0]) if contact else np.array([x_dc0, z0])
    rate = integ.inputs(0.0, float(nodes[1]))[0][0]
    rows = [_rows_from(c, 0.0, k_e, contact, xi2, rate)]
    for i in range(len(nodes) - 1):
        t0, t1 = float(nodes[i]), float(nodes[i + 1])
        k_new = c.k_e(0.5 * (t0 + t1))
        if k_new != k_e:  # a switch at t0: the force jumps with k_e (x_dc and z are continuous)
            if contact:
                xi2 = np.array([c.f_d_n - (k_new / k_e) * (c.f_d_n - xi2[0]), xi2[1]])
            k_e = k_new
            rows.append(_rows_from(c, t0, k_e, contact, xi2, rate))
        contact, xi2 = integ.step(contact, xi2, t0, t1, k_e)
        rate = integ.inputs(t0, t1)[1][0]
        rows.append(_rows_from(c, t1, k_e, contact, xi2, rate))
    return np.array(rows)


def _integrate_radau(case: PaperCase, nodes: np.ndarray, x_dc0: float, z0: float, rtol: float = 1e-10) -> np.ndarray:
    """The same law integrated by Radau in [x_dc, z] with f = k_e max(0, x - x_e(t)), split at break times."""
    c = case

    def e_f_and_k(t, x_dc, k_e):
        pen = c.x_d_m - x_dc - c.x_e_at(t)
        return (c.f_d_n - k_e * pen, k_e) if pen > 0.0 else (c.f_d_n, 0.0)

    def rhs(t, y, k_e):
        e_f, _ = e_f_and_k(t, y[0], k_e)
        v = (y[1] - c.big_k_v_s * e_f) / c.m_kg
        return [v, c.f_d_n - e_f - c.k_fixed_n_per_m * y[0] - c.big_k_f * e_f - c.b_n_s_per_m * v]

    def jac(t, y, k_e):
        return _system_matrices(c, e_f_and_k(t, y[0], k_e)[1])[0]

    def row(t, k_e, y):
        e_f, k_eff = e_f_and_k(t, y[0], k_e)
        return (t, k_e, float(k_eff > 0.0), y[0], e_f, y[1], c.x_e_rate_at(t))

    edges = [0.0, *_break_times(c), c.duration_s]
    y = np.array([x_dc0, z0])
    rows = [row(0.0, c.k_e(0.0), y)]
    for t0, t1 in zip(edges[:-1], edges[1:]):
        k_e = c.k_e(0.5 * (t0 + t1))
        if t0 > 0.0 and k_e != rows[-1][1]:
            rows.append(row(t0, k_e, y))
        sel = nodes[(nodes > t0) & (nodes <= t1)]
        sol = solve_ivp(rhs, (t0, t1), y, method="Radau", t_eval=sel, args=(k_e,), jac=jac,
                        rtol=rtol, atol=[1e-15, 1e-10], first_step=1e-10)
        if not sol.success:
            raise RuntimeError(f"{c.name}: Radau failed on [{t0}, {t1}]: {sol.message}")
        rows += [row(float(t), k_e, yy) for t, yy in zip(sol.t, sol.y.T)]
        y = sol.y[:, -1].copy()  # every segment end is a node (break times and the end are nodes)
    return np.array(rows)


def simulate(case: PaperCase, method: str = "exact") -> ContinuousResult:
    """Integrate the case over [0, duration] (``method``: ``"exact"`` or ``"radau"``, module docstring)."""
    if not isinstance(case, PaperCase):
        raise ConfigError(f"case: expected a PaperCase, got {type(case).__name__}")
    method = choice("method", method, METHODS)
    c = case
    nodes = _nodes(c)
    x_dc0 = c.initial_x_dc_m()
    pen0 = c.x_d_m - x_dc0 - c.x_e_at(0.0)
    e_f0 = c.f_d_n - c.k_e(0.0) * pen0 if pen0 > 0.0 else c.f_d_n
    z0 = c.m_kg * c.v_dc0_m_per_s + c.big_k_v_s * e_f0
    rows = (_integrate_exact if method == "exact" else _integrate_radau)(c, nodes, x_dc0, z0)

    t, k_e, contact, x_dc, e_f, z, x_e_rate = rows.T
    contact = contact > 0.5
    x_e = np.array([c.x_e_at(ti) for ti in t])
    f = np.where(contact, c.f_d_n - e_f, 0.0)
    v = (z - c.big_k_v_s * e_f) / c.m_kg
    de_f = np.where(contact, k_e * (v + x_e_rate), 0.0)  # -df/dt in contact (f_d, k_e constant between nodes)
    if c.law == "lee_buss":
        k_x = c.big_k_f * e_f + c.big_k_v_s * de_f  # k(t) x_dc = k0 (k_f e_f + k_v de_f/dt)
        with np.errstate(divide="ignore", invalid="ignore"):
            k_t = np.where(np.abs(x_dc) >= K_GUARD_M, k_x / x_dc, math.nan)
    else:
        k_x = c.k_n_per_m * x_dc
        k_t = np.full_like(t, c.k_n_per_m)
    x = c.x_d_m - x_dc
    return ContinuousResult(case=c, method=method, t_s=t, x_m=x, x_c_m=x.copy(), x_d_m=np.full_like(x, c.x_d_m),
                            x_e_m=x_e, x_dc_m=x_dc, v_dc_m_per_s=v, f_n=f, f_d_n=np.full_like(x, c.f_d_n),
                            e_f_n=e_f, de_f_dt_n_per_s=de_f, k_e_n_per_m=k_e, k_x_dc_n=k_x, k_n_per_m=k_t)
