"""The agents' schedules for N sub-envs at once: what :mod:`agents.decision_vector_env` runs at every control step.

A schedule (:class:`agents.gain_schedule.GainScheduler`, its v1
:class:`agents.gain_tuning_v1.GainSchedulerV1`, :class:`agents.residual_v0.ResidualSchedule`)
is the law a policy acts through and the features it sees. The batched forms here
keep the same state as arrays over the sub-envs and do the scalar code's
arithmetic elementwise in its order, over the law itself built with one row per
sub-env (:class:`baselines.controller.Controller`), so sub-env i gets the scalar
schedule's numbers bit for bit (``tests/test_decision_vector_env.py``).
What runs once per decision per sub-env (the action's gains: ``10 ** x``,
``np.expm1``) goes through the scalar code itself.

Every batched schedule has the scalar one's methods over sub-envs ``ids`` (an
index array) and their rows: ``reset(ids, obs, dt_s, x_dc_scale_m) -> features``,
``decide(ids, actions)``, ``act(ids, obs) -> plant actions`` (float32, one per
sub-env), ``observe(ids, obs)``, ``features(ids)`` and ``trace(ids) -> {key: array}``;
and ``n``, ``observation_shape``, ``action_shape``. :class:`PerEnvSchedules` gives
that interface to N scalar schedules (a schedule kind without a batched form).
"""

from __future__ import annotations

import math
from typing import Callable

import numpy as np

from agents import gain_schedule as gs
from agents import gain_tuning_v1 as v1
from baselines.controller import Controller, unit_action
from baselines.lee_buss import LeeBuss
from fti_env.observation import IDX, SIZE

_F, _FD, _E = IDX["f_n"], IDX["f_d_n"], IDX["e_f_n"]


class BatchedFeatures:
    """:class:`agents.gain_schedule.GainScheduleFeatures` over ``num_envs`` sub-envs; a window holds up to
    ``capacity`` control steps."""

    def __init__(self, num_envs: int, n_actions: int, capacity: int):
        n = num_envs
        self.n_actions = n_actions
        self.size = 14 + n_actions
        self._f = np.zeros((n, capacity))
        self._e = np.zeros((n, capacity))
        self._count = np.zeros(n, np.int64)
        self._history = np.zeros((n, gs.HISTORY))  # oldest first, as the deque
        self._prev_action = np.zeros((n, n_actions), np.float32)
        self._last = np.zeros((n, SIZE), np.float32)

    def reset(self, ids: np.ndarray, obs: np.ndarray) -> None:
        self._history[ids] = 0.0
        self._prev_action[ids] = 0.0
        self._count[ids] = 0
        self._last[ids] = obs

    def add(self, ids: np.ndarray, obs: np.ndarray) -> None:
        f_d = np.maximum(obs[:, _FD].astype(np.float64), 1e-6)
        c = self._count[ids]
        self._f[ids, c] = obs[:, _F].astype(np.float64) / f_d
        self._e[ids, c] = obs[:, _E].astype(np.float64) / f_d
        self._count[ids] = c + 1
        self._last[ids] = obs

    def features(self, ids: np.ndarray, actions: np.ndarray | None) -> np.ndarray:
        """Close the windows of ``ids`` (``actions``: each one's action applied during it, NaN rows where
        none was, i.e. right after reset) and return their features."""
        obs = self._last[ids]
        f_d = np.maximum(obs[:, _FD].astype(np.float64), 1e-6)
        # the scalar code divides float32 by a Python float, which numpy does in float32
        o = np.empty((len(ids), self.size), np.float32)
        o[:, 0] = obs[:, _F] / f_d.astype(np.float32)
        o[:, 1] = obs[:, _E] / f_d.astype(np.float32)
        o[:, 2] = obs[:, IDX["de_f_dt_n_per_s"]] / (100.0 * f_d).astype(np.float32)
        o[:, 3] = (obs[:, IDX["x_m"]] - obs[:, IDX["x_d_m"]]) * 100.0
        o[:, 4] = obs[:, IDX["xdot_m_per_s"]] * 10.0
        o[:, 5] = obs[:, IDX["x_dc_m"]] * 100.0
        o[:, 6] = obs[:, IDX["phase"]]
        counts = self._count[ids]
        means = np.zeros(len(ids))
        for c in np.unique(counts):  # one group per window length (shorter only where an episode ended)
            rows = np.flatnonzero(counts == c)
            if c == 0:
                o[rows, 7] = o[rows, 1]
                o[rows, 8] = o[rows, 9] = 0.0
                continue
            f = self._f[ids[rows], :c]
            e = self._e[ids[rows], :c]
            means[rows] = e.mean(axis=1)
            o[rows, 7] = means[rows]
            o[rows, 8] = f.std(axis=1)
            o[rows, 9] = np.abs(np.diff(f, axis=1)).max(axis=1) if c > 1 else 0.0
        o[:, 10:14] = self._history[ids]
        if actions is not None:
            acted = ~np.isnan(actions[:, 0])
            self._prev_action[ids[acted]] = np.clip(actions[acted].astype(np.float32), -1.0, 1.0)
        o[:, 14:] = self._prev_action[ids]
        had = counts > 0
        h = ids[had]
        self._history[h, :-1] = self._history[h, 1:]
        self._history[h, -1] = means[had]
        self._count[ids] = 0
        np.nan_to_num(o, copy=False, nan=0.0, posinf=1e6, neginf=-1e6)
        return np.clip(o, -1e6, 1e6)


class BatchedGainScheduler:
    """:class:`agents.gain_schedule.GainScheduler` (v0's action map) over ``num_envs`` sub-envs."""

    observation_shape = gs.GainScheduler.observation_shape
    action_shape = gs.GainScheduler.action_shape

    def __init__(self, num_envs: int, control_steps_per_decision: int):
        self.scalar = self._scalar(control_steps_per_decision)  # validates; its gains_for maps the actions
        self.n = self.scalar.n
        self.num_envs = num_envs
        self.law = LeeBuss(gs.PAPER_GAINS, num_envs)  # gains per sub-env, by the map
        self.window = BatchedFeatures(num_envs, self.action_shape[0], self.n + 1)
        self._action = np.full((num_envs, self.action_shape[0]), math.nan)
        self.gains: list = [None] * num_envs  # each sub-env's LeeBussGains in force
        self.dt_s = math.nan

    @staticmethod
    def _scalar(control_steps_per_decision: int):
        return gs.GainScheduler(control_steps_per_decision)

    def _set_gains(self, ids: np.ndarray, actions: np.ndarray) -> None:
        """The law's gains for each action row, by the scalar schedule's own map (kept per sub-env)."""
        g = [self.scalar.gains_for(a) for a in actions]
        for i, x in zip(ids.tolist(), g):
            self.gains[i] = x
        cols = np.array([(x.m_kg, x.k0_n_per_m, x.k_f, x.k_v_s, x.b_n_s_per_m) for x in g]).reshape(len(g), 5).T
        self.law.set_gain_values(ids, *cols)

    def reset(self, ids: np.ndarray, obs: np.ndarray, dt_s: float, x_dc_scale_m: float) -> np.ndarray:
        self.dt_s = self.scalar.dt_s = float(dt_s)
        self.law.reset_rows(ids, dt_s, x_dc_scale_m)
        self._set_gains(ids, np.zeros((len(ids), *self.action_shape)))
        self._action[ids] = math.nan
        self.window.reset(ids, obs)
        self.observe(ids, obs)
        return self.features(ids)

    def decide(self, ids: np.ndarray, actions: np.ndarray) -> None:
        self._action[ids] = actions
        self._set_gains(ids, actions)

    def act(self, ids: np.ndarray, obs: np.ndarray) -> np.ndarray:
        return self.law.act_rows(ids, obs)

    def observe(self, ids: np.ndarray, obs: np.ndarray) -> None:
        self.window.add(ids, obs)

    def features(self, ids: np.ndarray) -> np.ndarray:
        return self.window.features(ids, self._action[ids])

    def trace(self, ids: np.ndarray) -> dict[str, np.ndarray]:
        law = self.law
        return {**law.trace_rows(ids), "k_f": law.k_f[ids], "k_v_s": law.k_v_s[ids], "b_n_s_per_m": law.b_n_s_per_m[ids]}


class BatchedStiffnessEstimate:
    """:class:`agents.gain_tuning_v1.StiffnessEstimate` over ``num_envs`` sub-envs."""

    def __init__(self, num_envs: int):
        self.w, self.sx, self.sf, self.sxx, self.sxf = (np.zeros(num_envs) for _ in range(5))

    def reset(self, ids: np.ndarray) -> None:
        for a in (self.w, self.sx, self.sf, self.sxx, self.sxf):
            a[ids] = 0.0

    def add(self, ids: np.ndarray, x_m: np.ndarray, f_n: np.ndarray) -> None:
        lam = v1.FORGETTING
        w, sx, sf = lam * self.w[ids], lam * self.sx[ids], lam * self.sf[ids]
        sxx, sxf = lam * self.sxx[ids], lam * self.sxf[ids]
        c = f_n > 0
        self.w[ids] = np.where(c, w + 1.0, w)
        self.sx[ids] = np.where(c, sx + x_m, sx)
        self.sf[ids] = np.where(c, sf + f_n, sf)
        self.sxx[ids] = np.where(c, sxx + x_m * x_m, sxx)
        self.sxf[ids] = np.where(c, sxf + x_m * f_n, sxf)

    def var_x_m2(self, ids: np.ndarray) -> np.ndarray:
        w = self.w[ids]
        with np.errstate(divide="ignore", invalid="ignore"):
            mx = self.sx[ids] / w
            var = np.maximum(self.sxx[ids] / w - mx * mx, 0.0)
        return np.where(w < 2, 0.0, var)

    def k_e_n_per_m(self, ids: np.ndarray) -> np.ndarray:
        w = self.w[ids]
        with np.errstate(divide="ignore", invalid="ignore"):
            mx, mf = self.sx[ids] / w, self.sf[ids] / w
            cov = self.sxf[ids] / w - mx * mf
            k = (cov + v1.VAR_PRIOR_M2 * v1.K_E_PRIOR_N_PER_M) / (self.var_x_m2(ids) + v1.VAR_PRIOR_M2)
        lo, hi = v1.K_E_RANGE_N_PER_M
        return np.where(w < 2, v1.K_E_PRIOR_N_PER_M, np.minimum(np.maximum(k, lo), hi))


class BatchedGainSchedulerV1(BatchedGainScheduler):
    """:class:`agents.gain_tuning_v1.GainSchedulerV1` over ``num_envs`` sub-envs."""

    observation_shape = v1.GainSchedulerV1.observation_shape
    action_shape = v1.GainSchedulerV1.action_shape

    def __init__(self, num_envs: int, control_steps_per_decision: int):
        super().__init__(num_envs, control_steps_per_decision)
        self.k_e = BatchedStiffnessEstimate(num_envs)

    @staticmethod
    def _scalar(control_steps_per_decision: int):
        return v1.GainSchedulerV1(control_steps_per_decision)

    def _set_gains(self, ids, actions):
        """v1's map (:func:`agents.gain_tuning_v1.gain_values`, what its ``gains_for`` runs) over the rows."""
        k_f, k_v_s, b = v1.gain_values(actions, self.dt_s)
        self.law.set_gain_values(ids, gs.PAPER_GAINS.m_kg, v1.K0_N_PER_M, k_f, k_v_s, b)

    def reset(self, ids, obs, dt_s, x_dc_scale_m):
        self.k_e.reset(ids)
        return super().reset(ids, obs, dt_s, x_dc_scale_m)

    def observe(self, ids, obs):
        super().observe(ids, obs)
        self.k_e.add(ids, obs[:, IDX["x_m"]].astype(np.float64), obs[:, _F].astype(np.float64))

    def rho(self, ids: np.ndarray, k_e: np.ndarray) -> np.ndarray:
        law = self.law
        return (1.0 + law.k0_n_per_m[ids] * law.k_f[ids]) * k_e * self.dt_s / (2.0 * law.b_n_s_per_m[ids])

    def features(self, ids):
        o = np.empty((len(ids), v1.N_FEATURES), np.float32)
        o[:, :14 + v1.N_ACTIONS] = super().features(ids)
        k_e = self.k_e.k_e_n_per_m(ids)
        log10 = math.log10  # per element, as the scalar code (numpy's log10 may take another route)
        o[:, -3] = [log10(k / v1.K_E_PRIOR_N_PER_M) for k in k_e.tolist()]
        o[:, -2] = [log10(1.0 + v / v1.VAR_PRIOR_M2) for v in self.k_e.var_x_m2(ids).tolist()]
        o[:, -1] = [log10(r) for r in np.maximum(self.rho(ids, k_e), 1e-12).tolist()]
        return o

    def trace(self, ids):
        k_e = self.k_e.k_e_n_per_m(ids)
        return {**super().trace(ids), "k_e_hat_n_per_m": k_e, "rho": self.rho(ids, k_e)}


class BatchedResidual:
    """:class:`agents.residual_v0.ResidualSchedule` over ``num_envs`` sub-envs; its base law with one row per
    sub-env."""

    def __init__(self, num_envs: int, scalar, base_law):
        self.scalar = scalar
        self.n = scalar.n
        self.observation_shape, self.action_shape = scalar.observation_shape, scalar.action_shape
        self.max_correction_m = scalar.max_correction_m
        self.base = base_law
        self.window = BatchedFeatures(num_envs, self.action_shape[0], self.n + 1)
        self._action = np.full((num_envs, self.action_shape[0]), math.nan)
        self.correction_m = np.zeros(num_envs)
        self.x_dc = np.zeros(num_envs)
        self.x_dc_scale_m = 0.2

    def reset(self, ids, obs, dt_s, x_dc_scale_m):
        self.base.reset_rows(ids, dt_s, x_dc_scale_m)
        self.x_dc_scale_m = float(x_dc_scale_m)
        self._action[ids] = math.nan
        self.correction_m[ids] = 0.0
        self.window.reset(ids, obs)
        self.window.add(ids, obs)
        return self.features(ids)

    def decide(self, ids, actions):
        self._action[ids] = actions
        self.correction_m[ids] = np.clip(actions[:, 0], -1.0, 1.0) * self.max_correction_m

    def act(self, ids, obs):
        self.base.act_rows(ids, obs)
        x_dc = self.base.x_dc[ids] + self.correction_m[ids]
        self.x_dc[ids] = x_dc
        return unit_action(x_dc, self.x_dc_scale_m)

    def observe(self, ids, obs):
        self.window.add(ids, obs)

    def features(self, ids):
        return self.window.features(ids, self._action[ids])

    def trace(self, ids):
        return {"x_dc_m": self.x_dc[ids], "x_dc_base_m": self.base.x_dc[ids], "correction_m": self.correction_m[ids]}


class PerEnvSchedules:
    """N scalar schedules behind the batched interface (one Python object per sub-env)."""

    def __init__(self, num_envs: int, make_schedule: Callable[[], object]):
        self.schedules = [make_schedule() for _ in range(num_envs)]
        s0 = self.scalar = self.schedules[0]  # its shapes and observation bounds are every sub-env's
        self.n, self.observation_shape, self.action_shape = s0.n, s0.observation_shape, s0.action_shape

    def reset(self, ids, obs, dt_s, x_dc_scale_m):
        return np.stack([self.schedules[i].reset(o, dt_s, x_dc_scale_m) for i, o in zip(ids, obs)])

    def decide(self, ids, actions):
        for i, a in zip(ids, actions):
            self.schedules[i].decide(a)

    def act(self, ids, obs):
        return np.array([self.schedules[i].act(o)[0] for i, o in zip(ids, obs)], np.float32)

    def observe(self, ids, obs):
        for i, o in zip(ids, obs):
            self.schedules[i].observe(o)

    def features(self, ids):
        return np.stack([self.schedules[i].features() for i in ids])

    @property
    def deciding(self) -> np.ndarray:
        """Each schedule's ``deciding`` (True where it has none: it decides every ``n`` control steps)."""
        return np.array([getattr(s, "deciding", True) for s in self.schedules])

    def trace(self, ids):
        rows = [self.schedules[i].trace() for i in ids]
        return {key: np.array([r[key] for r in rows]) for key in rows[0]} if rows else {}


def _rows_of(law: Controller, num_envs: int) -> Controller:
    """The classical law ``law`` (same class and gains) with ``num_envs`` rows."""
    return type(law)(law.gains, num_envs=num_envs)


def residual(num_envs: int, make_scalar: Callable[[], object]) -> BatchedResidual:
    """The batched residual schedule of ``make_scalar()``'s kind and base law."""
    scalar = make_scalar()
    return BatchedResidual(num_envs, scalar, _rows_of(scalar.base, num_envs))


class BatchedDirect:
    """:class:`agents.direct.DirectSchedule` (the policy sets x_dc itself) over ``num_envs`` sub-envs."""

    def __init__(self, num_envs: int, scalar):
        self.normalize_obs = scalar.normalize_obs
        self.n, self.observation_shape, self.action_shape = scalar.n, scalar.observation_shape, scalar.action_shape
        self.a = np.zeros(num_envs)
        self._last = np.zeros((num_envs, SIZE), np.float32)
        self.x_dc_scale_m = 0.2

    def reset(self, ids, obs, dt_s, x_dc_scale_m):
        self.x_dc_scale_m = float(x_dc_scale_m)
        self.a[ids] = 0.0
        self._last[ids] = obs
        return self.features(ids)

    def decide(self, ids, actions):
        self.a[ids] = np.clip(actions[:, 0], -1.0, 1.0)

    def act(self, ids, obs):
        return self.a[ids].astype(np.float32)

    def observe(self, ids, obs):
        self._last[ids] = obs

    def features(self, ids):
        from fti_env.observation import normalize

        return normalize(self._last[ids], self.x_dc_scale_m) if self.normalize_obs else self._last[ids]

    def trace(self, ids):
        return {"x_dc_m": self.a[ids] * self.x_dc_scale_m}


class BatchedBoost:
    """:class:`agents.residual_v1.BoostSchedule` (Seraji & Colbaugh with the approach boost) over ``num_envs``
    sub-envs, its law with one row per sub-env (``base_law``: :class:`baselines.seraji_colbaugh.SerajiColbaugh`).
    ``deciding[i]``: sub-env i's boost is still on (the scalar schedule's ``deciding``)."""

    def __init__(self, num_envs: int, scalar, base_law):
        from agents import residual_v1 as rv1

        self._rv1 = rv1
        self.n, self.observation_shape, self.action_shape = scalar.n, scalar.observation_shape, scalar.action_shape
        self.boost_enabled, self.max_boost_s = scalar.boost_enabled, scalar.max_boost_s
        self.base = base_law
        n = num_envs
        self.k = np.zeros(n, np.int64)
        self.boost_on = np.zeros(n, bool)
        self.deciding = np.zeros(n, bool)
        self.B, self.phi = np.zeros(n), np.zeros(n)
        self._action = np.zeros((n, rv1.N_ACTIONS))
        self.x_dc = np.zeros(n)
        self._obs = np.zeros((n, SIZE), np.float32)
        self.dt_s, self.x_dc_scale_m = math.nan, 0.2

    def _set_action(self, ids, actions):
        """:func:`agents.residual_v1.boost_parameters` row by row (clipped actions kept for the features)."""
        rv1 = self._rv1
        a = np.clip(actions, -1.0, 1.0)
        self._action[ids] = a
        self.B[ids] = rv1.B_CENTRE + rv1.B_HALF_RANGE * a[:, 0]
        self.phi[ids] = rv1.PHI_CENTRE + rv1.PHI_HALF_RANGE * a[:, 1]

    def reset(self, ids, obs, dt_s, x_dc_scale_m):
        self.base.reset_rows(ids, dt_s, x_dc_scale_m)
        self.dt_s, self.x_dc_scale_m = float(dt_s), float(x_dc_scale_m)
        self.k[ids] = 0
        self.boost_on[ids] = self.deciding[ids] = self.boost_enabled
        self._set_action(ids, np.zeros((len(ids), self._rv1.N_ACTIONS)))
        self.x_dc[ids] = 0.0
        self._obs[ids] = obs
        return self.features(ids)

    def decide(self, ids, actions):
        on = self.deciding[ids]
        if on.any():
            self._set_action(ids[on], np.asarray(actions, dtype=np.float64)[on])

    def act(self, ids, obs):
        out = self.base.act_rows(ids, obs)  # the law's state advances at every step, its output used once the boost ends
        self.x_dc[ids] = self.base.x_dc[ids]
        t_s = self.k[ids] * self.dt_s
        self.k[ids] += 1
        on = self.boost_on[ids]
        if on.any():
            j = ids[on]
            f, f_d = obs[on, _F].astype(np.float64), obs[on, _FD].astype(np.float64)
            stop = (f >= self.phi[j] * f_d) | (t_s[on] >= self.max_boost_s)
            self.boost_on[j[stop]] = self.deciding[j[stop]] = False
            push = ~stop
            if push.any():
                jj = j[push]
                x_c = self.base.x0[jj] + self.B[jj] * f_d[push] / self.base.theta[jj, 0]
                x_dc = obs[on][push, IDX["x_d_m"]].astype(np.float64) - x_c
                self.x_dc[jj] = x_dc
                rows = np.flatnonzero(on)[push]
                out[rows] = unit_action(x_dc, self.x_dc_scale_m)
        return out

    def observe(self, ids, obs):
        self._obs[ids] = obs

    def features(self, ids):
        rv1 = self._rv1
        obs = self._obs[ids].astype(np.float64)
        f_d, f, x = obs[:, _FD], obs[:, _F], obs[:, IDX["x_m"]]
        x0 = self.base.x0[ids]
        x0 = np.where(np.isnan(x0), x, x0)
        k_e = self.base.theta[ids, 0]
        o = np.empty((len(ids), rv1.N_FEATURES), np.float32)
        o[:, 0] = f_d / rv1.F_SCALE_N
        o[:, 1] = [math.log10(k / rv1.K_REF_N_PER_M) for k in k_e.tolist()]  # per element, as the scalar code
        o[:, 2] = f_d / k_e / rv1.DEPTH_SCALE_M
        with np.errstate(divide="ignore", invalid="ignore"):
            o[:, 3] = np.where(f_d > 0, f / f_d, 0.0)
        o[:, 4] = (x - x0) / rv1.DEPTH_SCALE_M
        o[:, 5] = obs[:, IDX["xdot_m_per_s"]] / rv1.SPEED_SCALE_M_PER_S
        o[:, 6] = self.k[ids] * self.dt_s / self.max_boost_s
        o[:, 7:] = self._action[ids]
        return o

    def trace(self, ids):
        return {**self.base.trace_rows(ids), "x_dc_m": self.x_dc[ids], "x_dc_base_m": self.base.x_dc[ids],
                "boost_on": self.boost_on[ids].astype(np.float64), "push_factor": self.B[ids],
                "stop_fraction": self.phi[ids]}


def for_schedule(num_envs: int, scalar, make_scalar: Callable[[], object]):
    """The batched form of scalar schedule ``scalar``'s kind and parameters over ``num_envs`` sub-envs; N scalar
    ones (``make_scalar()`` each) where there is none (an unknown kind)."""
    from agents.direct import DirectSchedule
    from agents.residual_v0 import ResidualSchedule
    from agents.residual_v1 import BoostSchedule

    kind = type(scalar)
    if kind is gs.GainScheduler:
        return BatchedGainScheduler(num_envs, scalar.n)
    if kind is v1.GainSchedulerV1:
        return BatchedGainSchedulerV1(num_envs, scalar.n)
    if kind is DirectSchedule:
        return BatchedDirect(num_envs, scalar)
    if kind is ResidualSchedule:
        return residual(num_envs, make_scalar)
    if kind is BoostSchedule:
        return BatchedBoost(num_envs, scalar, _rows_of(scalar.base, num_envs))
    return PerEnvSchedules(num_envs, make_scalar)
