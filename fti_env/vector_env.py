"""``FTI/ForceTracking-v0`` as a native Gymnasium ``VectorEnv``: N arms stepped in one process.

``gymnasium.make_vec("FTI/ForceTracking-v0", num_envs=N, vectorization_mode="vector_entry_point",
scenario=...)`` builds :class:`ForceTrackingVectorEnv`. Sub-env i is the single env
(:class:`fti_env.force_tracking_v0.ForceTrackingEnv`) with the same arguments,
bit for bit (``tests/test_vector_env.py``): the same observation, reward,
termination, truncation and info values in the same order, for the same seed and
scenario. The plant is :mod:`fti_env.batched_plant` (its state layout is
documented there); what this module adds is the env's logic on arrays: the action
to the compliant trajectory x_c, the wall under the tool, the force error and
its derivative, the observation, the reward and the episode end.

- **Seeding** as Gymnasium's vector envs: ``reset(seed=s)`` seeds sub-env i with
  ``s + i`` (a list gives one seed each); each sub-env owns its generator, which
  draws its scenario (a family draws per sub-env) and its sensor noise.
- **Scenarios**: ``scenario`` is one spec for all sub-envs or a list of N specs;
  ``reset(options={"scenario": ...})`` swaps them (one or N) for the next episodes.
  All sub-envs share the control and physics rates (the batch steps together).
- **Autoreset**: ``AutoresetMode.NEXT_STEP`` (Gymnasium 1.x's default): the step
  after a sub-env ends resets it, returning its first observation with reward 0,
  ``terminated = truncated = False`` and its reset info; its action is ignored.
- ``info`` is a dict of arrays with Gymnasium's ``_key`` masks; ``termination_reason``
  is set (an object array) where a sub-env terminated.

Only the ``spring`` contact model is batched (the ``mujoco`` one reads its force
from each data's contact list); render is not offered (render one sub-env with
the single env and its seed).

Arguments: those of the single env but its render ones (``scenario``, ``x_dc_scale_m``,
``de_f_cutoff_hz``, ``smooth_weight``, ``termination_penalty``, ``inner_loop``), ``num_envs``, and
``nthread`` (default 1), the threads MuJoCo's batch engine steps on.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from gymnasium import spaces
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from fti_env import observation as obs_layout
from fti_env.arm import N_JOINTS, InnerLoopGains, solve_start_pose
from fti_env.batched_plant import BatchedInnerLoop, CpuPhysics, SensorBank
from fti_env.contact import SpringWallContact
from fti_env.force_sensor import ForceSensor
from fti_env import force_tracking_v1 as v1
from fti_env.force_tracking_v0 import MAX_JOINT_SPEED_RAD_S
from fti_env.mj_batched import object_velocity
from fti_env.scenario import Scenario
from fti_env.scenario_catalog import load_scenario
from fti_env.scenario_family import ScenarioFamily
from fti_env.validation import ConfigError, as_int, non_negative, positive

_INFO_KEYS = ("t_s", "f_true_n", "f_measured_n", "f_d_n", "k_e_n_per_m", "x_e_m", "penetration_m", "x_m", "s_m",
              "x_c_m", "x_dc_m", "reward_force", "reward_smooth", "reward_terminal", "action_clipped")


def sub_env_seeds(seed: int | list | None, n: int) -> list:
    """The seeds of n sub-envs as Gymnasium's vector envs give them: s + i for an int s, a list as is."""
    if seed is None:
        return [None] * n
    if isinstance(seed, (int, np.integer)) and not isinstance(seed, bool):
        return [int(seed) + i for i in range(n)]
    if isinstance(seed, (list, tuple)) and len(seed) == n:
        return list(seed)
    raise ConfigError(f"seed: expected None, an int or a list of {n} seeds, got {seed!r}")


class ForceTrackingVectorEnv(VectorEnv):
    """N ``FTI/ForceTracking-v0`` sub-envs on one batched plant; see the module docstring."""

    metadata = {"render_modes": [], "autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(self, num_envs: int, scenario: Any = "paper/fig6", x_dc_scale_m: float = 0.2,
                 de_f_cutoff_hz: float = 50.0, smooth_weight: float = 1.0, termination_penalty: float = 100.0,
                 nthread: int = 1, render_mode: str | None = None, inner_loop: Any = None):
        n = self.num_envs = as_int("num_envs", num_envs, low=1)
        self.x_dc_scale_m = positive("x_dc_scale_m", x_dc_scale_m)
        self.de_f_cutoff_hz = positive("de_f_cutoff_hz", de_f_cutoff_hz)
        self.smooth_weight = non_negative("smooth_weight", smooth_weight)
        self.termination_penalty = non_negative("termination_penalty", termination_penalty)
        self.nthread = as_int("nthread", nthread, low=1)
        if render_mode is not None:
            raise ConfigError(f"render_mode: the vector env does not render, got {render_mode!r} "
                              "(render one sub-env with gymnasium.make and its seed)")
        self.render_mode = None
        self.sources = self._load_sources(scenario)
        first = [self._check(src.sample(np.random.default_rng(0)) if isinstance(src, ScenarioFamily) else src,
                             f"scenario[{i}]", None) for i, src in enumerate(self.sources)]
        self.control_hz, self.physics_hz = first[0].control_hz, first[0].physics_hz
        for i, sc in enumerate(first):
            self._check(sc, f"scenario[{i}]", (self.control_hz, self.physics_hz))
        self.period_s = 1.0 / self.control_hz
        self.substeps = self.physics_hz // self.control_hz
        self._t_tol = 0.5 / self.physics_hz
        self._de_alpha = 1.0 - math.exp(-2.0 * math.pi * self.de_f_cutoff_hz * self.period_s)

        self.physics = CpuPhysics(n, self.physics_hz, self.nthread)
        self.inner = BatchedInnerLoop(self.physics.model, InnerLoopGains.from_config(inner_loop))
        self.inner.gains.check_rate(self.period_s)
        self.sensor = SensorBank(n)
        self.single_action_space = spaces.Box(-1.0, 1.0, shape=(1,), dtype=np.float32)
        self.single_observation_space = spaces.Box(-np.inf, np.inf, shape=(obs_layout.SIZE,), dtype=np.float32)
        self.action_space = batch_space(self.single_action_space, n)
        self.observation_space = batch_space(self.single_observation_space, n)

        self.scenarios: list[Scenario | None] = [None] * n
        self._rngs: list[np.random.Generator | None] = [None] * n
        self._seeds: list[int | None] = [None] * n
        self._start_pose_cache: dict[tuple[float, float], np.ndarray] = {}
        self._motion_cache: dict = {}
        f = lambda: np.zeros(n)  # noqa: E731
        self.q_posture = np.zeros((n, N_JOINTS))
        self.k = np.zeros(n, np.int64)
        self.n_steps = np.zeros(n, np.int64)
        self.x_d, self.z0, self.x_e0, self.duration = f(), f(), f(), f()
        self.safety_n, self.loss_limit_s = f(), f()
        self.flat = np.ones(n, bool)
        self._surface_fn: list = [None] * n  # each sub-env's x_e(s) and x_e'(s) (its scenario's objects)
        self._slope_fn: list = [None] * n
        self.x_dc, self.last_action, self.e_f, self.de_f = f(), f(), f(), f()
        self.had_contact = np.zeros(n, bool)
        self.no_contact_s = f()
        # the wall state and the sample of the last instant (info)
        self.ws_x, self.ws_s, self.ws_xe, self.ws_ke, self.ws_p = f(), f(), f(), f(), f()
        self.f_true, self.f_meas, self.f_d = f(), f(), f()
        self._tables = np.zeros((3, n, 1))  # f_d, s_d, v_s on the control grid t_k = k T, (3, N, steps + 1)
        self._k_e = np.zeros((n, 1))  # k_e on the substep grid t_k + j h, index k * substeps + j
        self._k_e_holds = np.zeros((n, 1), bool)  # k_e the same at every substep of period k
        self._obs = np.zeros((n, obs_layout.SIZE), np.float32)
        self._autoreset = np.zeros(n, bool)
        self._started = False

    # ------------------------------------------------------------------ scenarios
    def _load_sources(self, spec) -> list:
        n = self.num_envs
        if isinstance(spec, (list, tuple)):
            if len(spec) != n:
                raise ConfigError(f"scenario: a list needs one entry per sub-env ({n}), got {len(spec)}")
            return [load_scenario(s) for s in spec]
        src = load_scenario(spec)
        return [src] * n

    @staticmethod
    def _check(sc: Scenario, field: str, rates: tuple[int, int] | None) -> Scenario:
        if sc.wall.contact != "spring":
            raise ConfigError(f"{field}.wall.contact: the vector env batches only 'spring' walls, got "
                              f"{sc.wall.contact!r} (use gymnasium.make for the 'mujoco' contact model)")
        if rates is not None and (sc.control_hz, sc.physics_hz) != rates:
            raise ConfigError(f"{field}: all sub-envs of one batch step at one rate: control_hz/physics_hz "
                              f"{rates[0]}/{rates[1]}, got {sc.control_hz}/{sc.physics_hz}")
        return sc

    def _start_pose(self, x: float, z: float) -> np.ndarray:
        key = (round(x, 9), round(z, 9))
        if key not in self._start_pose_cache:
            self._start_pose_cache[key] = solve_start_pose(self.physics.model, np.array([x, 0.0, z]))
        return self._start_pose_cache[key]

    def _motion_table(self, sc: Scenario) -> tuple[np.ndarray, np.ndarray]:
        n = sc.n_control_steps
        key = (sc.motion, self.period_s, n)
        if key not in self._motion_cache:
            sv = [sc.motion(k * self.period_s)[:2] for k in range(n + 1)]
            self._motion_cache[key] = (np.array([s for s, _ in sv]), np.array([v for _, v in sv]))
        return self._motion_cache[key]

    def _begin_episode(self, i: int, sc: Scenario) -> np.ndarray:
        """Per-episode setup of sub-env i (its scenario's tables and constants); its start pose."""
        self.scenarios[i] = sc
        n = sc.n_control_steps
        S = self.substeps
        if n + 1 > self._tables.shape[2]:
            grown = np.zeros((3, self.num_envs, n + 1))
            grown[:, :, : self._tables.shape[2]] = self._tables
            self._tables = grown
            k_e = np.zeros((self.num_envs, (n + 1) * S))
            k_e[:, : self._k_e.shape[1]] = self._k_e
            self._k_e = k_e
            holds = np.zeros((self.num_envs, n + 1), bool)
            holds[:, : self._k_e_holds.shape[1]] = self._k_e_holds
            self._k_e_holds = holds
        T, h = self.period_s, 1.0 / self.physics_hz
        tab = self._tables
        tab[0, i, : n + 1] = [sc.force(k * T) for k in range(n + 1)]
        tab[1, i, : n + 1], tab[2, i, : n + 1] = self._motion_table(sc)
        stiffness = sc.wall.stiffness
        if len(stiffness.switch_times_s) == 0:
            self._k_e[i, : (n + 1) * S] = stiffness(0.0)
        else:  # t0 + j h as the single env's substeps form it
            self._k_e[i, : (n + 1) * S] = [stiffness(k * T + j * h) for k in range(n + 1) for j in range(S)]
        per_period = self._k_e[i, : (n + 1) * S].reshape(n + 1, S)
        self._k_e_holds[i, : n + 1] = (per_period == per_period[:, :1]).all(axis=1)
        self.n_steps[i] = n
        self.x_d[i], self.z0[i], self.x_e0[i] = sc.x_d_m, sc.motion.z_start_m, sc.wall.x_e_m
        self.duration[i], self.safety_n[i], self.loss_limit_s[i] = sc.duration_s, sc.safety_force_n, \
            sc.contact_loss_limit_s
        self.flat[i] = sc.wall.profile.kind == "flat"
        self._surface_fn[i], self._slope_fn[i] = sc.wall.surface_m, sc.wall.profile.slope
        self.sensor.configure(i, ForceSensor(sc.sensor, T))
        self.k[i] = 0
        self.x_dc[i] = self.last_action[i] = self.de_f[i] = self.no_contact_s[i] = 0.0
        self.had_contact[i] = False
        return self._start_pose(sc.wall.surface_m(0.0) - sc.gap_m, sc.motion.z_start_m)

    # ------------------------------------------------------------------ the wall and the force
    def _surface(self, ids: np.ndarray, s: np.ndarray, slopes: bool) -> tuple[np.ndarray, np.ndarray | None]:
        """x_e(s) (and x_e'(s)) under each tool: flat walls in numpy, shaped ones by their own profile
        object (one call each; their kinds and parameters differ per sub-env)."""
        x_e = self.x_e0[ids] + 0.0
        slope = np.zeros(len(ids)) if slopes else None
        shaped = np.flatnonzero(~self.flat[ids])
        if len(shaped):
            envs = ids[shaped].tolist()
            at = s[shaped].tolist()
            x_e[shaped] = [self._surface_fn[i](x) for i, x in zip(envs, at)]
            if slopes:
                slope[shaped] = [self._slope_fn[i](x) for i, x in zip(envs, at)]
        return x_e, slope

    def _update_wall(self, ids: np.ndarray, sub: np.ndarray, s: np.ndarray | None = None) -> None:
        """The spring wall's tangent at distance s along the wall (default: the tool's) and k_e at substep
        ``sub`` (``k * substeps + j``), for the physics that follows
        (:meth:`fti_env.wall.PhysicalWall.update`, :meth:`fti_env.contact.SpringWallContact.update`)."""
        if s is None:
            s = self.physics.site_xpos[ids, self.physics.site, 2] - self.z0[ids]
        x_e, slope = self._surface(ids, s, slopes=True)
        self.physics.set_wall(ids, *SpringWallContact.tangent(self._k_e[ids, sub], x_e, slope, self.z0[ids] + s))

    def _measure(self, ids: np.ndarray, k: np.ndarray) -> None:
        """Wall state, true and measured force at the current state of sub-envs ``ids`` (sample k); the wall is
        refreshed there first, as the single env's ``_measure``."""
        pos = self.physics.site_xpos[ids, self.physics.site]
        x, s = pos[:, 0], pos[:, 2] - self.z0[ids]
        x_e, _ = self._surface(ids, s, slopes=False)
        k_e = self._k_e[ids, k * self.substeps]
        self._update_wall(ids, k * self.substeps, s)
        p = x - x_e
        f_true = np.where(p > 0.0, k_e * p, 0.0)
        self.ws_x[ids], self.ws_s[ids], self.ws_xe[ids], self.ws_ke[ids], self.ws_p[ids] = x, s, x_e, k_e, p
        self.f_true[ids] = f_true
        self.f_meas[ids] = self.sensor.measure(ids, f_true, self._rngs)

    def _write_obs(self, ids: np.ndarray) -> None:
        ph = self.physics
        pos = ph.site_xpos[ids, ph.site]
        vel = object_velocity(ph.cvel[ids, ph.body], pos, ph.subtree_com[ids, ph.root])
        o = self._obs
        o[ids, 0] = self.f_meas[ids]
        o[ids, 1] = self.f_d[ids]
        o[ids, 2] = self.e_f[ids]
        o[ids, 3] = self.de_f[ids]
        o[ids, 4] = pos[:, 0]
        o[ids, 5] = vel[:, 3]
        o[ids, 6] = pos[:, 2] - self.z0[ids]
        o[ids, 7] = vel[:, 5]
        o[ids, 8] = self.x_d[ids]
        o[ids, 9] = self.x_dc[ids]
        o[ids, 10] = np.minimum(1.0, self.k[ids] * self.period_s / self.duration[ids])

    # ------------------------------------------------------------------ API
    def reset(self, *, seed: int | list | None = None, options: dict | None = None):
        n = self.num_envs
        seeds = sub_env_seeds(seed, n)
        mask = np.ones(n, bool)
        if options is not None:
            if not isinstance(options, dict) or set(options) - {"scenario", "reset_mask"}:
                raise ConfigError(f"options: allowed keys are ['reset_mask', 'scenario'], got {options!r}")
            if "reset_mask" in options:
                mask = np.asarray(options["reset_mask"])
                if mask.shape != (n,) or mask.dtype != np.bool_ or not mask.any():
                    raise ConfigError(f"options.reset_mask: expected a bool array of shape ({n},) with a True, "
                                      f"got {options['reset_mask']!r}")
            if "scenario" in options:  # checked whole before any sub-env is touched
                sources = self._load_sources(options["scenario"])
                for i, src in enumerate(sources):
                    self._check(src.sample(np.random.default_rng(0)) if isinstance(src, ScenarioFamily) else src,
                                f"options.scenario[{i}]", (self.control_hz, self.physics_hz))
                self.sources = sources
        ids = np.flatnonzero(mask)
        self._reset_ids(ids, [seeds[i] for i in ids])
        self._autoreset[ids] = False
        self._started = True
        zero = np.zeros(n)
        return self._observations(), self._infos(ids, zero, zero, zero, np.zeros(n, bool), None)

    def _reset_ids(self, ids: np.ndarray, seeds: list) -> None:
        q0 = np.zeros((len(ids), N_JOINTS))
        for j, i in enumerate(ids):
            if seeds[j] is not None:
                self._rngs[i], self._seeds[i] = seeding.np_random(int(seeds[j]))
            elif self._rngs[i] is None:
                self._rngs[i], self._seeds[i] = seeding.np_random()
            src = self.sources[i]
            sc = src.sample(self._rngs[i]) if isinstance(src, ScenarioFamily) else src
            self._check(sc, f"scenario[{i}]", (self.control_hz, self.physics_hz))
            q0[j] = self._begin_episode(i, sc)
        ph = self.physics
        ph.reset(ids, q0)
        self.q_posture[ids] = q0
        k = self.k[ids]
        ph.forward(ids)  # mj_step1
        self.f_d[ids] = self._tables[0, ids, k]
        self._measure(ids, k)
        self.e_f[ids] = self.f_d[ids] - self.f_meas[ids]
        self.de_f[ids] = 0.0
        self._write_obs(ids)

    def _check_actions(self, actions) -> np.ndarray:
        if not self._started:
            raise RuntimeError("step() called before reset()")
        n = self.num_envs
        a_raw = np.asarray(actions, dtype=np.float64)
        if a_raw.shape != (n, 1):
            raise ValueError(f"actions: expected shape ({n}, 1), got {np.shape(actions)}")
        a_raw = a_raw[:, 0]
        if not np.all(np.isfinite(a_raw)):
            raise ValueError(f"actions: must be finite, got {a_raw[~np.isfinite(a_raw)].tolist()} "
                             f"for sub-envs {np.flatnonzero(~np.isfinite(a_raw)).tolist()}")
        return a_raw

    def step_some(self, actions, mask: np.ndarray):
        """Step only the sub-envs where ``mask`` (bool, (N,)) is True, without autoreset: the others keep
        their state, and the caller resets ended ones with ``reset(options={"reset_mask": ...})``. For an
        env that runs several control steps per decision (:mod:`agents.decision_vector_env`). Returns
        step's tuple; rewards and flags are 0 / False and info unset for the sub-envs not stepped."""
        a_raw = self._check_actions(actions)
        mask = np.asarray(mask)
        if mask.shape != (self.num_envs,) or mask.dtype != np.bool_:
            raise ValueError(f"mask: expected a bool array of shape ({self.num_envs},), got {mask!r}")
        n = self.num_envs
        out = (np.zeros(n), np.zeros(n, bool), np.zeros(n, bool), np.zeros(n), np.zeros(n), np.zeros(n),
               np.zeros(n, bool), np.full(n, None, dtype=object))
        rewards, terminated, truncated, r_force, r_smooth, r_term, clipped, reasons = out
        ids = np.flatnonzero(mask)
        if len(ids):
            self._step_ids(ids, a_raw[ids], *out)
        self._autoreset[ids] = (terminated | truncated)[ids]
        return (self._observations(), rewards, terminated, truncated,
                self._infos(ids, r_force, r_smooth, r_term, clipped, reasons))

    def step(self, actions):
        a_raw = self._check_actions(actions)
        n = self.num_envs
        rewards = np.zeros(n)
        terminated = np.zeros(n, bool)
        truncated = np.zeros(n, bool)
        r_force, r_smooth, r_term = np.zeros(n), np.zeros(n), np.zeros(n)
        clipped = np.zeros(n, bool)
        reasons = np.full(n, None, dtype=object)
        resetting = np.flatnonzero(self._autoreset)
        ids = np.flatnonzero(~self._autoreset)
        if len(resetting):
            self._reset_ids(resetting, [None] * len(resetting))
        if len(ids):
            self._step_ids(ids, a_raw[ids], rewards, terminated, truncated, r_force, r_smooth, r_term, clipped,
                           reasons)
        self._autoreset = terminated | truncated
        all_ids = np.arange(n)
        return (self._observations(), rewards, terminated, truncated,
                self._infos(all_ids, r_force, r_smooth, r_term, clipped, reasons))

    def _step_ids(self, ids, a_raw, rewards, terminated, truncated, r_force, r_smooth, r_term, clipped, reasons):
        ph = self.physics
        T = self.period_s
        a = np.clip(a_raw, -1.0, 1.0)
        k = self.k[ids]
        # before the physics: x_c = x_d - x_dc along the normal, the motion along the wall, the wall
        x_dc = a * self.x_dc_scale_m
        self.x_dc[ids] = x_dc
        p_c = np.zeros((len(ids), 3))
        p_c[:, 0] = self.x_d[ids] - x_dc
        p_c[:, 2] = self.z0[ids] + self._tables[1, ids, k]
        v_ff = np.zeros((len(ids), 3))
        v_ff[:, 2] = self._tables[2, ids, k]
        ph.ctrl[ids, :N_JOINTS] = self.inner.torques(ph, ids, p_c, v_ff, self.q_posture[ids])
        # the substeps, torques held; the wall refreshed before each at its time and the tool's s
        # (the first substep's at the last sample). A flat wall whose k_e holds over the period gets the
        # same values at every refresh, so its substeps run in one call (bit for bit the same).
        S = self.substeps
        static = self.flat[ids] & self._k_e_holds[ids, k]
        if static.any():
            ph.step(ids[static], S)
        moving = ids[~static]
        if len(moving):
            for j in range(S):
                if j:
                    self._update_wall(moving, k[~static] * S + j)
                ph.step(moving, 1)
        # after: the clock, the force, the force error
        k = k + 1
        self.k[ids] = k
        t = k * T
        f_d = self._tables[0, ids, k]
        self.f_d[ids] = f_d
        qv = ph.qvel[ids]
        speed2 = np.einsum("ij,ij->i", qv, qv)
        diverged = ~(speed2 < MAX_JOINT_SPEED_RAD_S**2) | (ph.time[ids] < t - self._t_tol)
        ok = ids[~diverged]
        f_true = np.zeros(len(ids))
        if len(ok):
            k_ok = self.k[ok]
            self._measure(ok, k_ok)
            e_f = self.f_d[ok] - self.f_meas[ok]
            self.de_f[ok] += self._de_alpha * ((e_f - self.e_f[ok]) / T - self.de_f[ok])
            self.e_f[ok] = e_f
            self._write_obs(ok)
            f_true[~diverged] = self.f_true[ok]
        bad = ids[diverged]
        self.f_true[bad] = self.f_meas[bad] = 0.0
        # the episode end, in the single env's order
        reason = np.full(len(ids), None, dtype=object)
        reason[diverged] = "diverged"
        live = ~diverged
        safety = live & (f_true > self.safety_n[ids])
        reason[safety] = "safety_limit"
        live &= ~safety
        touching = live & (f_true > 0.0)
        self.had_contact[ids[touching]] = True
        self.no_contact_s[ids[touching]] = 0.0
        lost = live & ~touching & self.had_contact[ids]
        self.no_contact_s[ids[lost]] += T
        gone = lost & (self.no_contact_s[ids] > self.loss_limit_s[ids])
        reason[gone] = "contact_lost"
        live &= ~gone
        reason[live & (ph.nl[ids] > 0)] = "joint_limit"
        term = reason != None  # noqa: E711  (object array)
        trunc = ~term & (k >= self.n_steps[ids])
        rf = -np.minimum(np.abs(f_d - f_true) / f_d, 2.0)
        step = (a - self.last_action[ids]).tolist()  # squared with libm's pow, as Python's ** (numpy's x*x differs)
        rs = -self.smooth_weight * np.fromiter(map(math.pow, step, [2.0] * len(step)), float, len(step))
        rt = np.where(term, self._terminal_reward(ids, k), 0.0)
        self.last_action[ids] = a
        rewards[ids] = rf + rs + rt
        terminated[ids], truncated[ids] = term, trunc
        r_force[ids], r_smooth[ids], r_term[ids] = rf, rs, rt
        clipped[ids] = a != a_raw
        reasons[ids] = reason

    def _terminal_reward(self, ids: np.ndarray, k: np.ndarray) -> np.ndarray | float:
        """reward_terminal of sub-envs ``ids`` terminating after step k (v0: the penalty)."""
        return -self.termination_penalty

    def _observations(self) -> np.ndarray:
        """What reset and step return (v0: the observation layout itself)."""
        return self._obs.copy()

    def _infos(self, ids, r_force, r_smooth, r_term, clipped, reasons) -> dict:
        """Gymnasium's vector info: one array per key over all sub-envs, ``_key`` True where set (``ids``);
        the reward terms and ``clipped`` are full-length arrays."""
        n = self.num_envs
        mask = np.zeros(n, bool)
        mask[ids] = True
        values = {
            "t_s": self.k * self.period_s, "f_true_n": self.f_true, "f_measured_n": self.f_meas, "f_d_n": self.f_d,
            "k_e_n_per_m": self.ws_ke, "x_e_m": self.ws_xe, "penetration_m": self.ws_p, "x_m": self.ws_x,
            "s_m": self.ws_s, "x_c_m": self.x_d - self.x_dc, "x_dc_m": self.x_dc,
        }
        values.update({"reward_force": r_force, "reward_smooth": r_smooth, "reward_terminal": r_term,
                       "action_clipped": clipped})
        info: dict[str, Any] = {}
        for key in _INFO_KEYS:
            v = values[key]
            info[key] = np.where(mask, v, np.zeros((), v.dtype))
            info["_" + key] = mask.copy()
        if reasons is not None:
            ended = np.array([r is not None for r in reasons])
            if ended.any():
                info["termination_reason"] = reasons
                info["_termination_reason"] = ended
        return info

    def set_inner_loop_gains(self, gains: Any) -> None:
        """Every sub-env's inner-loop gains (as the single env's ``set_inner_loop_gains``), from the next step."""
        g = InnerLoopGains.from_config(gains)
        g.check_rate(self.period_s)
        self.inner.set_gains(g)

    @property
    def np_random_seed(self) -> tuple:
        return tuple(self._seeds)

    @property
    def np_random(self) -> tuple:
        return tuple(self._rngs)

    def close_extras(self, **kwargs) -> None:
        pass


def make_vector_env(num_envs: int, **kwargs) -> ForceTrackingVectorEnv:
    """The ``vector_entry_point`` of ``FTI/ForceTracking-v0`` (``gymnasium.make_vec`` passes ``num_envs``)."""
    return ForceTrackingVectorEnv(num_envs=num_envs, **kwargs)



class ForceTrackingVectorEnvV1(ForceTrackingVectorEnv):
    """``FTI/ForceTracking-v1`` (:mod:`fti_env.force_tracking_v1`) on the batched plant: v0's sub-envs with
    v1's terminal reward (the penalty plus the worst return the rest of the episode could earn) and its
    optional normalised observation (:func:`fti_env.observation.normalize`)."""

    def __init__(self, num_envs: int, scenario: Any = "paper/fig6", x_dc_scale_m: float = 0.2,
                 de_f_cutoff_hz: float = 50.0, smooth_weight: float = 1.0, termination_penalty: float = 1.0,
                 normalize_obs: bool = False, nthread: int = 1, render_mode: str | None = None,
                 inner_loop: Any = None):
        if not isinstance(normalize_obs, bool):
            raise ConfigError(f"normalize_obs: expected true or false, got {normalize_obs!r}")
        super().__init__(num_envs, scenario=scenario, x_dc_scale_m=x_dc_scale_m, de_f_cutoff_hz=de_f_cutoff_hz,
                         smooth_weight=smooth_weight, termination_penalty=termination_penalty, nthread=nthread,
                         render_mode=render_mode, inner_loop=inner_loop)
        self.normalize_obs = normalize_obs

    def _terminal_reward(self, ids: np.ndarray, k: np.ndarray) -> np.ndarray:
        per_step = v1.WORST_FORCE_REWARD + self.smooth_weight * v1.MAX_ACTION_JUMP**2
        return -self.termination_penalty + -(self.n_steps[ids] - k) * per_step

    def _observations(self) -> np.ndarray:
        return obs_layout.normalize(self._obs, self.x_dc_scale_m) if self.normalize_obs else self._obs.copy()
