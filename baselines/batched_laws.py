"""Classical laws for N sub-envs at once, bit for bit the scalar laws of :mod:`baselines`.

The decision vector env (:mod:`agents.decision_vector_env`) and the batched
evaluation (:mod:`fti.batched_rollout`) run one law per sub-env at every control
step; a Python object per sub-env costs more than the batched plant's step.
Every classical law has a batched form here: :class:`BatchedLeeBuss`
(:class:`baselines.lee_buss.LeeBuss`), :class:`BatchedSerajiColbaugh`
(:class:`baselines.seraji_colbaugh.SerajiColbaugh`), :class:`BatchedPureImpedance`
(:class:`baselines.pure_impedance.PureImpedance`), :class:`BatchedAdmittancePI`
(:class:`baselines.admittance_pi.AdmittancePI`), :class:`BatchedJungHsiaBonitz`
(:class:`baselines.jung_hsia_bonitz.JungHsiaBonitz`) and
:class:`BatchedDuanVariableDamping` (:class:`baselines.duan_variable_damping.DuanVariableDamping`),
ZOH filters only. Each holds its law's state as arrays over the sub-envs and does
the scalar law's arithmetic elementwise, in the scalar code's order, so each row
gets the same IEEE doubles (``tests/test_batched_laws.py`` and
``tests/test_decision_vector_env.py`` check them against the scalar laws), but
for the sign of a NaN (when both operands of ``+`` or ``*`` are NaN, CPython's
floats keep the second's, numpy's arrays the first's). Gains, filter
coefficients (the scalar :class:`baselines.impedance_filter.ImpedanceFilter`'s
``phi``/``gamma``: scipy's ``expm`` where k != 0) and the reset state come from a
scalar controller object (its ``set_gains``/``reset``), once per gain set and
period, not recomputed here. Branches of the scalar code are kept row by row
(the first step's start at the tool, :func:`damped_steps`' three cases). Where
the scalar code uses Python's ``min``/``max`` (NaN and ties resolve by argument
order, not as ``np.minimum``) :func:`py_min`/:func:`py_max` follow it; where it
uses ``math.expm1``, :func:`expm1` calls it per element (``np.expm1`` may differ
in the last bit); ``math.copysign`` is ``np.copysign`` (both copy a sign bit, an
exact operation); small matrix products use the same numpy (BLAS) kernels,
stacked.

Methods take ``ids`` (the sub-envs, an index array) and the rows of those
sub-envs: ``reset(ids, dt_s, x_dc_scale_m)``, ``act(ids, obs) -> float32 actions``
(sets ``x_dc[ids]``), ``trace(ids) -> {key: array}`` (the scalar ``trace()``'s
keys). :func:`batched_law` gives the batched form of a law or None (a non-ZOH
filter: the caller then keeps one scalar law per sub-env).
"""

from __future__ import annotations

import math

import numpy as np

from baselines.admittance_pi import AdmittancePI
from baselines.controller import Controller
from baselines.duan_variable_damping import DuanVariableDamping
from baselines.impedance_filter import ImpedanceFilter
from baselines.jung_hsia_bonitz import JungHsiaBonitz
from baselines.lee_buss import K_GUARD_M, LeeBuss, LeeBussGains
from baselines.pure_impedance import PureImpedance
from baselines.seraji_colbaugh import SerajiColbaugh
from fti_env.observation import IDX

_F, _FD, _E, _DE, _X, _XD = (IDX[k] for k in ("f_n", "f_d_n", "e_f_n", "de_f_dt_n_per_s", "x_m", "x_d_m"))


def py_max(a, b):
    """Python's ``max(a, b)`` elementwise: ``b`` where ``b > a``, else ``a`` (so NaN in ``a`` stays)."""
    return np.where(b > a, b, a)


def py_min(a, b):
    """Python's ``min(a, b)`` elementwise: ``b`` where ``b < a``, else ``a``."""
    return np.where(b < a, b, a)


def unit_action(x_dc_m: np.ndarray, x_dc_scale_m: float) -> np.ndarray:
    """:meth:`baselines.controller.Controller.act`'s ``min(1.0, max(-1.0, x_dc / scale))`` as float32
    (NaN gives -1, as there)."""
    return py_min(1.0, py_max(-1.0, x_dc_m / x_dc_scale_m)).astype(np.float32)


def _obs64(obs: np.ndarray, idx: int) -> np.ndarray:
    """``obs_value``: one field of each row as float64."""
    return obs[:, idx].astype(np.float64)


class BatchedLeeBuss:
    """:class:`baselines.lee_buss.LeeBuss` (ZOH filter) over ``num_envs`` sub-envs, gains per sub-env.

    ``gains``: every sub-env's preset, or None (then ``reset`` and ``set_gains`` take one per sub-env). Each
    sub-env's filter coefficients are the ``phi``/``gamma`` of the scalar
    :class:`baselines.impedance_filter.ImpedanceFilter` that ``LeeBuss`` builds for its gains."""

    def __init__(self, num_envs: int, gains: LeeBussGains | None = None):
        n = num_envs
        self.gains = gains
        self.dt_s, self.x_dc_scale_m = math.nan, 0.2
        z = lambda: np.zeros(n)  # noqa: E731
        self.k0_n_per_m, self.k_f, self.k_v_s, self.b_n_s_per_m = z(), z(), z(), z()
        self.p00, self.p01, self.p10, self.p11, self.g0, self.g1 = z(), z(), z(), z(), z(), z()
        self.fx, self.fv = z(), z()  # the filter state
        self.x_dc, self.alpha = z(), z()
        self.k_t = np.full(n, math.nan)
        self.started = np.zeros(n, bool)

    def set_gains(self, ids: np.ndarray, gains: list[LeeBussGains]) -> None:
        """:meth:`LeeBuss.set_gains` of each sub-env in ``ids`` (its filter state kept)."""
        for g in gains:
            if g.discretization != "zoh":
                raise ValueError(f"gains.discretization: the batched law runs 'zoh' only, got {g.discretization!r}")
        cols = np.array([(g.m_kg, g.k0_n_per_m, g.k_f, g.k_v_s, g.b_n_s_per_m) for g in gains],
                        dtype=np.float64).reshape(len(gains), 5).T
        self.set_gain_values(ids, *cols)

    def set_gain_values(self, ids: np.ndarray, m_kg, k0_n_per_m, k_f, k_v_s, b_n_s_per_m) -> None:
        """:meth:`set_gains` from the gains' values (arrays over ``ids``, ZOH): each sub-env's filter is the
        :class:`baselines.impedance_filter.ImpedanceFilter` that ``LeeBuss.set_gains`` builds (k = 0)."""
        shape = np.zeros(len(ids))
        m, b = np.asarray(m_kg, np.float64) + shape, np.asarray(b_n_s_per_m, np.float64) + shape
        coef = []
        for m_i, b_i in zip(m, b):
            f = ImpedanceFilter(m_i, b_i, 0.0, self.dt_s, "zoh")
            coef.append((f.phi[0, 0], f.phi[0, 1], f.phi[1, 0], f.phi[1, 1], f.gamma[0], f.gamma[1]))
        cols = np.array(coef, dtype=np.float64).reshape(len(ids), 6).T
        self.k0_n_per_m[ids], self.k_f[ids], self.k_v_s[ids], self.b_n_s_per_m[ids] = k0_n_per_m, k_f, k_v_s, b
        self.p00[ids], self.p01[ids], self.p10[ids], self.p11[ids], self.g0[ids], self.g1[ids] = cols

    def reset(self, ids: np.ndarray, dt_s: float, x_dc_scale_m: float, gains: list[LeeBussGains] | None = None) -> None:
        """:meth:`Controller.reset` of the sub-envs ``ids`` with ``gains`` (one per sub-env; default the preset;
        [] leaves them to a ``set_gain_values`` call): the filter at rest at 0 until the first step puts it at the
        tool."""
        gains = [self.gains] * len(ids) if gains is None else list(gains)
        self.dt_s, self.x_dc_scale_m = float(dt_s), float(x_dc_scale_m)
        self.fx[ids] = self.fv[ids] = self.x_dc[ids] = self.alpha[ids] = 0.0
        self.k_t[ids] = math.nan
        self.started[ids] = False
        if gains:
            self.set_gains(ids, gains)

    def act(self, ids: np.ndarray, obs: np.ndarray) -> np.ndarray:
        """:meth:`LeeBuss.compute_x_dc` (sets ``x_dc``); returns :meth:`Controller.act`'s action."""
        first = ~self.started[ids]
        if first.any():  # _start_filter_at_tool
            j = ids[first]
            self.fx[j] = _obs64(obs[first], _XD) - _obs64(obs[first], _X)
            self.fv[j] = 0.0
            self.started[j] = True
        f = _obs64(obs, _F)
        alpha = self.k_f[ids] * _obs64(obs, _E) + self.k_v_s[ids] * _obs64(obs, _DE)
        k_x_dc = self.k0_n_per_m[ids] * alpha
        w = f - k_x_dc
        x, v = self.fx[ids], self.fv[ids]
        x_new = self.p00[ids] * x + self.p01[ids] * v + self.g0[ids] * w  # ImpedanceFilter.step, zoh
        self.fv[ids] = self.p10[ids] * x + self.p11[ids] * v + self.g1[ids] * w
        self.fx[ids] = x_new
        with np.errstate(divide="ignore", invalid="ignore"):
            self.k_t[ids] = np.where(np.abs(x_new) > K_GUARD_M, k_x_dc / x_new, math.nan)
        self.alpha[ids] = alpha
        self.x_dc[ids] = x_new
        return unit_action(x_new, self.x_dc_scale_m)

    def trace(self, ids: np.ndarray) -> dict[str, np.ndarray]:
        """:meth:`LeeBuss.trace`."""
        return {"x_dc_m": self.x_dc[ids], "k_t_n_per_m": self.k_t[ids], "alpha": self.alpha[ids]}


class BatchedSerajiColbaugh:
    """:class:`baselines.seraji_colbaugh.SerajiColbaugh` (ZOH filter) over ``num_envs`` sub-envs, one gain set.

    The RLS's ``P @ phi`` runs as numpy's stacked ``matmul`` (the same BLAS matrix-vector kernel per
    sub-env as the scalar 2x2 product), ``phi @ v`` likewise stacked."""

    def __init__(self, num_envs: int, gains):
        n = num_envs
        self.gains = gains
        self._template = SerajiColbaugh(gains)  # its reset state is every sub-env's
        self.dt_s, self.x_dc_scale_m = math.nan, 0.2
        self.sigma_f2 = gains.sigma_f_n**2
        self.P = np.zeros((n, 2, 2))
        self.theta = np.zeros((n, 2))
        self.x0 = np.full(n, math.nan)
        self.x_r = np.full(n, math.nan)
        self.fx, self.fv = np.zeros(n), np.zeros(n)
        self.x_dc = np.zeros(n)

    def reset(self, ids: np.ndarray, dt_s: float, x_dc_scale_m: float) -> None:
        t = self._template
        if float(dt_s) != self.dt_s:
            t.reset(dt_s, x_dc_scale_m)
            self.p0_diag, self.Q, self.phi, self.gamma = t.p0_diag, t.Q, t.filter.phi, t.filter.gamma
        self.dt_s, self.x_dc_scale_m = float(dt_s), float(x_dc_scale_m)
        self.P[ids] = t.P
        self.theta[ids] = t.theta
        self.x0[ids], self.x_r[ids] = t.x0, t.x_r
        self.fx[ids], self.fv[ids] = t.filter.x, t.filter.v
        self.x_dc[ids] = 0.0

    def _rls_update(self, ids: np.ndarray, x: np.ndarray, f: np.ndarray) -> None:
        g = self.gains
        phi = np.stack([x - self.x0[ids], np.ones(len(ids))], axis=1)
        P = self.P[ids]
        p_phi = np.matmul(P, phi[:, :, None])[:, :, 0]
        gain = p_phi / (self.sigma_f2 + np.matmul(phi[:, None, :], p_phi[:, :, None])[:, 0, 0])[:, None]
        theta = self.theta[ids]
        theta = theta + gain * (f - np.matmul(phi[:, None, :], theta[:, :, None])[:, 0, 0])[:, None]
        P = P - gain[:, :, None] * p_phi[:, None, :] + self.Q
        scale = np.max(np.diagonal(P, axis1=1, axis2=2) / self.p0_diag, axis=1)
        big = scale > 1.0
        P[big] /= scale[big, None, None]
        theta[:, 0] = py_max(theta[:, 0], g.k_e_min_n_per_m)
        self.P[ids], self.theta[ids] = P, theta

    def act(self, ids: np.ndarray, obs: np.ndarray) -> np.ndarray:
        """:meth:`SerajiColbaugh.compute_x_dc` (sets ``x_dc``); returns :meth:`Controller.act`'s action."""
        g = self.gains
        x, f = _obs64(obs, _X), _obs64(obs, _F)
        first = np.isnan(self.x0[ids])
        if first.any():
            j = ids[first]
            self.x0[j] = x[first]
            self.theta[j, 1] = f[first]
        later = ~first
        rls = later & (f > g.f_contact_n)
        if rls.any():
            self._rls_update(ids[rls], x[rls], f[rls])
        free = later & ~rls
        if free.any():
            j = ids[free]
            th = self.theta[j]
            out = x[free] > self.x0[j] - th[:, 1] / th[:, 0]
            if out.any():
                jj = j[out]
                self.theta[jj, 1] = self.theta[jj, 0] * (self.x0[jj] - x[free][out])
        th = self.theta[ids]
        x_r = (self.x0[ids] - th[:, 1] / th[:, 0]) + _obs64(obs, _FD) / th[:, 0]
        self.x_r[ids] = x_r
        p, gm = self.phi, self.gamma
        w = _obs64(obs, _E)
        ex, ev = self.fx[ids], self.fv[ids]
        e = p[0, 0] * ex + p[0, 1] * ev + gm[0] * w  # ImpedanceFilter.step, zoh
        self.fv[ids] = p[1, 0] * ex + p[1, 1] * ev + gm[1] * w
        self.fx[ids] = e
        x_dc = _obs64(obs, _XD) - (x_r + e)
        self.x_dc[ids] = x_dc
        return unit_action(x_dc, self.x_dc_scale_m)

    def trace(self, ids: np.ndarray) -> dict[str, np.ndarray]:
        """:meth:`SerajiColbaugh.trace`."""
        th = self.theta[ids]
        return {"x_dc_m": self.x_dc[ids], "k_e_hat_n_per_m": th[:, 0], "x_e_hat_m": self.x0[ids] - th[:, 1] / th[:, 0],
                "x_r_m": self.x_r[ids], "e_m": self.fx[ids]}


def expm1(x: np.ndarray) -> np.ndarray:
    """Python's ``math.expm1`` elementwise (libm's; ``np.expm1`` may differ in the last bit)."""
    return np.fromiter(map(math.expm1, x.tolist()), np.float64, len(x))


def zoh_step(phi: np.ndarray, gamma: np.ndarray, x: np.ndarray, v: np.ndarray, w: np.ndarray):
    """:meth:`baselines.impedance_filter.ImpedanceFilter.step` (ZOH) of every row: the new (x, v)."""
    return (phi[0, 0] * x + phi[0, 1] * v + gamma[0] * w,
            phi[1, 0] * x + phi[1, 1] * v + gamma[1] * w)


def damped_steps(x: np.ndarray, v: np.ndarray, w: np.ndarray, m_kg: float, b_n_s_per_m: np.ndarray,
                 dt_s: float):
    """:func:`baselines.impedance_filter.damped_step` of every row (its three branches row by row): the new
    (x, v)."""
    a = b_n_s_per_m / m_kg
    small = np.abs(a * dt_s) < 1e-9
    big = ~small & (-a * dt_s > 700.0)
    x_new, v_new = np.empty(len(x)), np.empty(len(x))
    if small.any():
        xs, vs, ws = x[small], v[small], w[small]
        x_new[small] = xs + vs * dt_s + ws * dt_s * dt_s / (2.0 * m_kg)
        v_new[small] = vs + ws * dt_s / m_kg
    if big.any():  # copysign(inf, v or w): Python's ``or`` takes w where v is 0.0 or -0.0 (NaN is true)
        vb = v[big]
        x_new[big] = v_new[big] = np.copysign(math.inf, np.where(vb == 0.0, w[big], vb))
    rest = ~(small | big)
    if rest.any():
        xr, vr, wr, ar, br = x[rest], v[rest], w[rest], a[rest], b_n_s_per_m[rest]
        q = -expm1(-ar * dt_s)
        x_new[rest] = xr + vr * q / ar + wr * (dt_s - q / ar) / br
        v_new[rest] = vr * (1.0 - q) + wr * q / br
    return x_new, v_new


class _FilterLaw:
    """State shared by the laws built on one :class:`baselines.impedance_filter.ImpedanceFilter`: its (x, v) per
    sub-env, started at the tool on each episode's first step (``Controller._start_filter_at_tool``), and the
    ZOH coefficients of the scalar law's own filter (a template controller reset with the period)."""

    def __init__(self, num_envs: int, controller: Controller):
        n = num_envs
        self.gains = controller.gains
        self._template = type(controller)(controller.gains)
        self.dt_s, self.x_dc_scale_m = math.nan, 0.2
        self.fx, self.fv, self.x_dc = np.zeros(n), np.zeros(n), np.zeros(n)
        self.started = np.zeros(n, bool)

    def reset(self, ids: np.ndarray, dt_s: float, x_dc_scale_m: float) -> None:
        """:meth:`Controller.reset` of the sub-envs ``ids``."""
        t = self._template
        if float(dt_s) != self.dt_s:
            t.reset(dt_s, x_dc_scale_m)
            self.phi, self.gamma = t.filter.phi, t.filter.gamma
        self.dt_s, self.x_dc_scale_m = float(dt_s), float(x_dc_scale_m)
        self.fx[ids] = self.fv[ids] = self.x_dc[ids] = 0.0
        self.started[ids] = False

    def _start(self, ids: np.ndarray, obs: np.ndarray) -> np.ndarray:
        """``_start_filter_at_tool`` of each row; the rows (a mask) for which this was the first step."""
        first = ~self.started[ids]
        if first.any():
            j = ids[first]
            self.fx[j] = _obs64(obs[first], _XD) - _obs64(obs[first], _X)
            self.fv[j] = 0.0
            self.started[j] = True
        return first

    def trace(self, ids: np.ndarray) -> dict[str, np.ndarray]:
        return {"x_dc_m": self.x_dc[ids]}


class BatchedPureImpedance(_FilterLaw):
    """:class:`baselines.pure_impedance.PureImpedance` over ``num_envs`` sub-envs, one gain set (its filter's
    ``phi``/``gamma``: scipy's ``expm``, as the scalar filter's)."""

    def act(self, ids: np.ndarray, obs: np.ndarray) -> np.ndarray:
        """:meth:`PureImpedance.compute_x_dc` (sets ``x_dc``); returns :meth:`Controller.act`'s action."""
        self._start(ids, obs)
        with np.errstate(all="ignore"):
            x, v = zoh_step(self.phi, self.gamma, self.fx[ids], self.fv[ids], _obs64(obs, _F))
        self.fx[ids], self.fv[ids], self.x_dc[ids] = x, v, x
        return unit_action(x, self.x_dc_scale_m)


class BatchedJungHsiaBonitz(_FilterLaw):
    """:class:`baselines.jung_hsia_bonitz.JungHsiaBonitz` (ZOH filter) over ``num_envs`` sub-envs, one gain
    set."""

    def __init__(self, num_envs: int, controller: Controller):
        super().__init__(num_envs, controller)
        self.phi_m_per_s, self.e_f_prev = np.zeros(num_envs), np.zeros(num_envs)

    def reset(self, ids: np.ndarray, dt_s: float, x_dc_scale_m: float) -> None:
        super().reset(ids, dt_s, x_dc_scale_m)
        self.phi_m_per_s[ids] = self.e_f_prev[ids] = 0.0

    def act(self, ids: np.ndarray, obs: np.ndarray) -> np.ndarray:
        """:meth:`JungHsiaBonitz.compute_x_dc` (sets ``x_dc``); returns :meth:`Controller.act`'s action."""
        g = self.gains
        e_f = _obs64(obs, _E)
        later = ~self._start(ids, obs)
        phi = self.phi_m_per_s[ids]
        with np.errstate(all="ignore"):
            if later.any():
                phi[later] = phi[later] + g.eta * self.e_f_prev[ids[later]] / g.b_n_s_per_m
                self.phi_m_per_s[ids] = phi
            x, v = zoh_step(self.phi, self.gamma, self.fx[ids], self.fv[ids], -e_f - g.b_n_s_per_m * phi)
        self.e_f_prev[ids] = e_f
        self.fx[ids], self.fv[ids], self.x_dc[ids] = x, v, x
        return unit_action(x, self.x_dc_scale_m)

    def trace(self, ids: np.ndarray) -> dict[str, np.ndarray]:
        """:meth:`JungHsiaBonitz.trace`."""
        return {"x_dc_m": self.x_dc[ids], "phi_m_per_s": self.phi_m_per_s[ids], "x_dc_rate_m_per_s": self.fv[ids]}


class BatchedDuanVariableDamping(_FilterLaw):
    """:class:`baselines.duan_variable_damping.DuanVariableDamping` (ZOH) over ``num_envs`` sub-envs, one gain
    set: each period the filter with its held damping b_t goes through :func:`damped_steps`. The scalar
    ``math.copysign`` is ``np.copysign`` (both copy the sign bit, an exact operation, NaN's included)."""

    def __init__(self, num_envs: int, controller: Controller):
        super().__init__(num_envs, controller)
        self.phi_m_per_s, self.e_f_prev = np.zeros(num_envs), np.zeros(num_envs)
        self.b_t = np.zeros(num_envs)

    def reset(self, ids: np.ndarray, dt_s: float, x_dc_scale_m: float) -> None:
        super().reset(ids, dt_s, x_dc_scale_m)
        self.phi_m_per_s[ids] = self.e_f_prev[ids] = 0.0
        self.b_t[ids] = self.gains.b_n_s_per_m

    def act(self, ids: np.ndarray, obs: np.ndarray) -> np.ndarray:
        """:meth:`DuanVariableDamping.compute_x_dc` (sets ``x_dc``); returns :meth:`Controller.act`'s action."""
        g = self.gains
        e_f = _obs64(obs, _E)
        later = ~self._start(ids, obs)
        phi = self.phi_m_per_s[ids]
        x, v = self.fx[ids], self.fv[ids]
        with np.errstate(all="ignore"):  # a diverging filter overflows, as the scalar one does
            if later.any():
                phi[later] = phi[later] + g.sigma * self.e_f_prev[ids[later]] / g.b_n_s_per_m
                self.phi_m_per_s[ids] = phi
            b_t = g.b_n_s_per_m + g.b_n_s_per_m * phi / (v + np.copysign(g.eps_m_per_s, v))
            x, v = damped_steps(x, v, -e_f, g.m_kg, b_t, self.dt_s)
        self.e_f_prev[ids] = e_f
        self.b_t[ids] = b_t
        self.fx[ids], self.fv[ids], self.x_dc[ids] = x, v, x
        return unit_action(x, self.x_dc_scale_m)

    def trace(self, ids: np.ndarray) -> dict[str, np.ndarray]:
        """:meth:`DuanVariableDamping.trace`."""
        return {"x_dc_m": self.x_dc[ids], "phi_m_per_s": self.phi_m_per_s[ids], "b_t_n_s_per_m": self.b_t[ids]}


class BatchedAdmittancePI:
    """:class:`baselines.admittance_pi.AdmittancePI` over ``num_envs`` sub-envs, one gain set."""

    def __init__(self, num_envs: int, gains):
        n = num_envs
        self.gains = gains
        self.dt_s, self.x_dc_scale_m = math.nan, 0.2
        self.x_c0, self.x_c = np.full(n, math.nan), np.full(n, math.nan)
        self.integral, self.x_dc = np.zeros(n), np.zeros(n)

    def reset(self, ids: np.ndarray, dt_s: float, x_dc_scale_m: float) -> None:
        """:meth:`Controller.reset` of the sub-envs ``ids``."""
        self.dt_s, self.x_dc_scale_m = float(dt_s), float(x_dc_scale_m)
        self.x_c0[ids] = self.x_c[ids] = math.nan
        self.integral[ids] = self.x_dc[ids] = 0.0

    def act(self, ids: np.ndarray, obs: np.ndarray) -> np.ndarray:
        """:meth:`AdmittancePI.compute_x_dc` (sets ``x_dc``); returns :meth:`Controller.act`'s action."""
        g = self.gains
        first = np.isnan(self.x_c0[ids])
        if first.any():
            self.x_c0[ids[first]] = _obs64(obs[first], _X)
        e_f = _obs64(obs, _E)
        with np.errstate(all="ignore"):
            integral = self.integral[ids] + self.dt_s * e_f
            x_c = self.x_c0[ids] + g.k_p_m_per_n * e_f + g.k_i_m_per_n_s * integral
            x_dc = _obs64(obs, _XD) - x_c
        self.integral[ids], self.x_c[ids], self.x_dc[ids] = integral, x_c, x_dc
        return unit_action(x_dc, self.x_dc_scale_m)

    def trace(self, ids: np.ndarray) -> dict[str, np.ndarray]:
        """:meth:`AdmittancePI.trace`."""
        return {"x_dc_m": self.x_dc[ids], "x_c_m": self.x_c[ids], "integral_e_f_n_s": self.integral[ids]}


def batched_law(controller, num_envs: int):
    """The batched form of a law with its gains (``BatchedLeeBuss``, ``BatchedSerajiColbaugh``,
    ``BatchedPureImpedance``, ``BatchedAdmittancePI``, ``BatchedJungHsiaBonitz``,
    ``BatchedDuanVariableDamping``), or None where there is none (any other controller, a learned policy, or a
    non-ZOH filter): the caller then runs one scalar law per sub-env."""
    law = type(controller)
    if law is PureImpedance:  # its filter is always ZOH
        return BatchedPureImpedance(num_envs, controller)
    if law is AdmittancePI:  # no filter
        return BatchedAdmittancePI(num_envs, controller.gains)
    if law not in (LeeBuss, SerajiColbaugh, JungHsiaBonitz, DuanVariableDamping):
        return None
    g = controller.gains
    if g.discretization != "zoh":
        return None
    if law is LeeBuss:
        return BatchedLeeBuss(num_envs, g)
    if law is SerajiColbaugh:
        return BatchedSerajiColbaugh(num_envs, g)
    if law is JungHsiaBonitz:
        return BatchedJungHsiaBonitz(num_envs, controller)
    return BatchedDuanVariableDamping(num_envs, controller)
