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
- **Actions** follow the single env's rules: an array of shape (N, 1) of real numbers
  (float or int), finite; out-of-range values are clipped to [-1, 1]
  (``info["action_clipped"]``). Bool, complex, string or ``None`` entries, another
  shape, NaN or inf raise ``ValueError``; ``step`` before ``reset`` raises
  ``RuntimeError``, and so does ``step_some`` on a sub-env whose episode ended.
- **Pickling** (and ``copy.deepcopy``) as the single env's ``EzPickle``: the copy is a
  fresh vector env rebuilt from the constructor's arguments (MuJoCo's batch cannot be
  pickled); it needs ``reset``, and stepping it before is the ``RuntimeError`` above.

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
from gymnasium.utils import EzPickle, seeding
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
from fti_env.motion import on_grid as motion_on_grid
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


def _shown(value: Any, limit: int = 300) -> str:
    """``value`` for an error message on one line: its repr, an array's as the list of its values (numpy's
    repr rounds to 8 digits), cut after ``limit`` characters."""
    text = repr(value.tolist() if isinstance(value, np.ndarray) else value)
    text = " ".join(text.split())
    return text if len(text) <= limit else text[:limit] + " ..."


def check_action_array(field: str, value: Any, shape: tuple[int, ...]) -> np.ndarray:
    """``value`` as a float64 array after the single env's action rules: real numbers (float or int; no bool,
    complex, string or None) of exactly ``shape``, all finite. Out-of-range values pass (the envs clip them).
    Each error is a ``ValueError`` naming ``field`` and the allowed values, with the value given."""
    shape = tuple(shape)
    try:
        given = np.asarray(value)
    except (ValueError, TypeError):  # e.g. ragged nested lists
        raise ValueError(f"{field}: expected real numbers (float or int) of shape {shape}, "
                         f"got {_shown(value)}") from None
    if given.dtype.kind not in "fiu":
        raise ValueError(f"{field}: expected real numbers (float or int), got {_shown(value)} of dtype {given.dtype}")
    if given.shape != shape:
        raise ValueError(f"{field}: expected shape {shape}, got shape {given.shape}: {_shown(value)}")
    a = given.astype(np.float64)
    bad = ~np.isfinite(a)
    if bad.any():  # the values given and where they are
        where = np.flatnonzero(bad).tolist() if a.ndim == 1 else [tuple(map(int, i)) for i in np.argwhere(bad)]
        raise ValueError(f"{field}: must be finite, got {_shown(given[bad])} at {_shown(where)}")
    return a


class ForceTrackingVectorEnv(VectorEnv, EzPickle):
    """N ``FTI/ForceTracking-v0`` sub-envs on one batched plant; see the module docstring."""

    metadata = {"render_modes": [], "autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(self, num_envs: int, scenario: Any = "paper/fig6", x_dc_scale_m: float = 0.2,
                 de_f_cutoff_hz: float = 50.0, smooth_weight: float = 1.0, termination_penalty: float = 100.0,
                 nthread: int = 1, render_mode: str | None = None, inner_loop: Any = None):
        # pickled as its constructor's arguments (MuJoCo's batch is not picklable): a fresh env that needs reset
        EzPickle.__init__(self, num_envs=num_envs, scenario=scenario, x_dc_scale_m=x_dc_scale_m,
                          de_f_cutoff_hz=de_f_cutoff_hz, smooth_weight=smooth_weight,
                          termination_penalty=termination_penalty, nthread=nthread, render_mode=render_mode,
                          inner_loop=inner_loop)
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
        self._obs_low, self._obs_high = obs_layout.bounds(self.x_dc_scale_m)  # the single env's Box
        self._clip_bounds = obs_layout.clipped_bounds()  # f, e_f and de_f/dt, clipped as the single env does
        self.single_observation_space = spaces.Box(self._obs_low, self._obs_high, dtype=np.float32)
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
        # each sub-env's wall profile: its kind's class (array form, fti_env.wall_profile) and parameter row,
        # or, for a kind without the array form, its scenario's own objects x_e(s) and x_e'(s)
        self._profile_classes: list[type] = []
        self._profile_code = np.full(n, -1, np.int64)  # index into _profile_classes, -1: flat, -2: scalar
        self._profile_params = np.zeros((n, 4))
        self._groups_cache: dict[bytes, tuple] = {}
        self._surface_fn: list = [None] * n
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
        self._all = np.arange(n)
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
            s, v = motion_on_grid(sc.motion, self.period_s, n)
            self._motion_cache[key] = (np.array(s), np.array(v))
        return self._motion_cache[key]

    def _cached(self, key: tuple, compute):
        """``compute()`` once per key (a scenario's own objects and the grid), for the episodes that share it
        (one scenario played by several controllers or seeds); computed each time if the key is unhashable."""
        try:
            hit = self._motion_cache.get(key)
        except TypeError:
            return compute()
        if hit is None:
            hit = self._motion_cache[key] = np.array(compute())
        return hit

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
        tab[0, i, : n + 1] = self._cached(("force", sc.force, T, n), lambda: [sc.force(k * T) for k in range(n + 1)])
        tab[1, i, : n + 1], tab[2, i, : n + 1] = self._motion_table(sc)
        stiffness = sc.wall.stiffness
        if len(stiffness.switch_times_s) == 0:
            self._k_e[i, : (n + 1) * S] = stiffness(0.0)
        else:  # t0 + j h as the single env's substeps form it
            self._k_e[i, : (n + 1) * S] = self._cached(("k_e", stiffness, T, h, S, n), lambda: [
                stiffness(k * T + j * h) for k in range(n + 1) for j in range(S)])
        per_period = self._k_e[i, : (n + 1) * S].reshape(n + 1, S)
        self._k_e_holds[i, : n + 1] = (per_period == per_period[:, :1]).all(axis=1)
        self.n_steps[i] = n
        self.x_d[i], self.z0[i], self.x_e0[i] = sc.x_d_m, sc.motion.z_start_m, sc.wall.x_e_m
        self.duration[i], self.safety_n[i], self.loss_limit_s[i] = sc.duration_s, sc.safety_force_n, \
            sc.contact_loss_limit_s
        profile = sc.wall.profile
        self._groups_cache.clear()
        self.flat[i] = profile.kind == "flat"
        self._surface_fn[i], self._slope_fn[i] = sc.wall.surface_m, profile.slope
        if self.flat[i]:
            self._profile_code[i] = -1
        elif type(profile).ARRAY_FORM:
            if type(profile) not in self._profile_classes:
                self._profile_classes.append(type(profile))
            self._profile_code[i] = self._profile_classes.index(type(profile))
            row = profile.array_params()
            if len(row) > self._profile_params.shape[1]:
                self._profile_params = np.pad(self._profile_params, ((0, 0), (0, len(row) - self._profile_params.shape[1])))
            self._profile_params[i, : len(row)] = row
        else:
            self._profile_code[i] = -2
        self.sensor.configure(i, ForceSensor(sc.sensor, T))
        self.k[i] = 0
        self.x_dc[i] = self.last_action[i] = self.de_f[i] = self.no_contact_s[i] = 0.0
        self.had_contact[i] = False
        return self._start_pose(sc.wall.surface_m(0.0) - sc.gap_m, sc.motion.z_start_m)

    # ------------------------------------------------------------------ the wall and the force
    def _surface(self, ids: np.ndarray, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """x_e(s) and x_e'(s) under each tool: flat walls as x_e + 0.0, shaped ones by their kind's array form
        (:meth:`fti_env.wall_profile.WallProfile.offset_array`, one call per kind present, the scalar
        methods' bits), a kind without one by its own objects, one call each."""
        x_e0, groups, scalar = self._surface_groups(ids)
        x_e = x_e0 + 0.0
        slope = np.zeros(len(ids))
        for cls, sel, p, base in groups:
            at = s[sel]
            x_e[sel] = base + cls.offset_array(p, at)
            slope[sel] = cls.slope_array(p, at)
        if scalar is not None:
            sel, envs = scalar
            at = s[sel].tolist()
            x_e[sel] = [self._surface_fn[i](x) for i, x in zip(envs, at)]
            slope[sel] = [self._slope_fn[i](x) for i, x in zip(envs, at)]
        return x_e, slope

    def _surface_groups(self, ids: np.ndarray) -> tuple:
        """For sub-envs ``ids``: their x_e, and per profile kind present (flat aside) its class, the
        positions in ``ids`` (a slice where contiguous), its parameter rows and x_e; the positions and
        sub-envs of a kind without the array form (or None). Cached per set of sub-envs until an episode
        begins (the steps of one period ask for the same few sets)."""
        key = ids.tobytes()
        hit = self._groups_cache.get(key)
        if hit is not None:
            return hit
        codes = self._profile_code[ids]
        x_e0 = self.x_e0[ids]
        groups = []
        for c, cls in enumerate(self._profile_classes):
            sel = np.flatnonzero(codes == c)
            if len(sel):
                j = ids[sel]
                at = slice(sel[0], sel[-1] + 1) if sel[-1] - sel[0] + 1 == len(sel) else sel
                groups.append((cls, at, self._profile_params[j].copy(), x_e0[sel]))
        sel = np.flatnonzero(codes == -2)
        out = (x_e0, groups, (sel, ids[sel].tolist()) if len(sel) else None)
        if len(self._groups_cache) > 64:
            self._groups_cache.clear()
        self._groups_cache[key] = out
        return out

    def _update_wall(self, ids: np.ndarray, sub: np.ndarray, s: np.ndarray | None = None,
                     surface: tuple[np.ndarray, np.ndarray] | None = None) -> None:
        """The spring wall's tangent at distance s along the wall (default: the tool's; ``surface``: x_e and
        x_e' there, if known) and k_e at substep ``sub`` (``k * substeps + j``), for the physics that follows
        (:meth:`fti_env.wall.PhysicalWall.update`, :meth:`fti_env.contact.SpringWallContact.update`)."""
        at = self._rows(ids)
        if s is None:
            s = self.physics.site_xpos[at, self.physics.site, 2] - self.z0[at]
        x_e, slope = self._surface(ids, s) if surface is None else surface
        self.physics.set_wall(at, *SpringWallContact.tangent(self._k_e[ids, sub], x_e, slope, self.z0[at] + s))

    def _rows(self, ids: np.ndarray):
        """How to index the rows of sub-envs ``ids`` (sorted) in an (N, ...) array: all of them as a slice
        (a view, no copy), else the index array."""
        return slice(None) if len(ids) == self.num_envs else ids

    def _measure(self, ids: np.ndarray, k: np.ndarray) -> None:
        """Wall state, true and measured force at the current state of sub-envs ``ids`` (sample k); the wall is
        refreshed there first, as the single env's ``_measure``."""
        at = self._rows(ids)
        pos = self.physics.site_xpos[at, self.physics.site]
        x, s = pos[:, 0], pos[:, 2] - self.z0[at]
        surface = self._surface(ids, s)
        x_e = surface[0]
        sub = k * self.substeps
        k_e = self._k_e[ids, sub]
        self._update_wall(ids, sub, s, surface)
        p = x - x_e
        f_true = np.where(p > 0.0, k_e * p, 0.0)
        self.ws_x[at], self.ws_s[at], self.ws_xe[at], self.ws_ke[at], self.ws_p[at] = x, s, x_e, k_e, p
        self.f_true[at] = f_true
        self.f_meas[at] = self.sensor.measure(ids, f_true, self._rngs)

    def _write_obs(self, ids: np.ndarray) -> None:
        ph = self.physics
        at = self._rows(ids)
        pos = ph.site_xpos[at, ph.site]
        vel = object_velocity(ph.cvel[at, ph.body], pos, ph.subtree_com[at, ph.root])
        f_lo, f_hi, e_lo, e_hi, de_lo, de_hi = self._clip_bounds
        cols = (np.clip(self.f_meas[at], f_lo, f_hi), self.f_d[at], np.clip(self.e_f[at], e_lo, e_hi),
                np.clip(self.de_f[at], de_lo, de_hi), pos[:, 0], vel[:, 3],
                pos[:, 2] - self.z0[at], vel[:, 5], self.x_d[at], self.x_dc[at],
                np.minimum(1.0, self.k[at] * self.period_s / self.duration[at]))
        self._obs[at] = np.stack(cols, axis=1)  # float64 columns rounded to the float32 layout, as one by one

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
        return self._observations(), self._infos(ids, *self._outputs()[1:])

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
        """The sub-envs' actions as float64, (N,), by the single env's rules (:func:`check_action_array`);
        only after a reset (a fresh or an unpickled vector env needs one)."""
        if not self._started:
            raise RuntimeError("step() called before reset(); call reset() first")
        return check_action_array("actions", actions, (self.num_envs, 1))[:, 0]

    def step_some(self, actions, mask: np.ndarray):
        """Step only the sub-envs where ``mask`` (bool, (N,)) is True, without autoreset: the others keep
        their state, and the caller resets ended ones with ``reset(options={"reset_mask": ...})``. For an
        env that runs several control steps per decision (:mod:`agents.decision_vector_env`) and for
        :mod:`fti.batched_rollout`. Returns step's tuple; rewards and flags are 0 / False and info unset
        for the sub-envs not stepped."""
        a_raw = self._check_actions(actions)
        mask = np.asarray(mask)
        if mask.shape != (self.num_envs,) or mask.dtype != np.bool_:
            raise ValueError(f"mask: expected a bool array of shape ({self.num_envs},), got {mask!r}")
        ended = np.flatnonzero(mask & self._autoreset)
        if len(ended):  # as the single env, an ended episode is not stepped on
            raise RuntimeError(f"step_some() called on sub-envs {ended.tolist()} whose episode ended; reset them "
                               "first (reset(options={'reset_mask': ...}))")
        out = self._outputs()
        ids = np.flatnonzero(mask)
        if len(ids):
            self._step_ids(ids, a_raw[ids], *out)
        rewards, terminated, truncated = out[:3]
        self._autoreset[ids] = (terminated | truncated)[ids]
        return self._observations(), rewards, terminated, truncated, self._infos(ids, *out[1:])

    def step(self, actions):
        a_raw = self._check_actions(actions)
        n = self.num_envs
        out = self._outputs()
        resetting = np.flatnonzero(self._autoreset)
        ids = np.flatnonzero(~self._autoreset) if len(resetting) else self._all
        if len(resetting):
            self._reset_ids(resetting, [None] * len(resetting))
        if len(ids):
            self._step_ids(ids, a_raw[ids] if len(ids) < n else a_raw, *out)
        rewards, terminated, truncated = out[:3]
        self._autoreset = terminated | truncated
        return self._observations(), rewards, terminated, truncated, self._infos(self._all, *out[1:])

    def _outputs(self) -> tuple:
        """A step's per-sub-env outputs, zero / False until set: rewards, terminated, truncated, then
        info's reward terms, action_clipped and termination_reason."""
        n = self.num_envs
        rew = np.zeros((4, n))  # rewards, reward_force, reward_smooth, reward_terminal
        flags = np.zeros((3, n), bool)  # terminated, truncated, action_clipped
        return rew[0], flags[0], flags[1], rew[1], rew[2], rew[3], flags[2], np.full(n, None, dtype=object)

    def _step_ids(self, ids, a_raw, rewards, terminated, truncated, r_force, r_smooth, r_term, clipped, reasons):
        """One control step of the sub-envs ``ids`` (sorted; all of them, ``self._all``, in the common case,
        where every gather below is a view instead of a copy)."""
        ph = self.physics
        T = self.period_s
        full = len(ids) == self.num_envs
        at = slice(None) if full else ids  # the rows of these sub-envs in every (N, ...) array
        a = np.clip(a_raw, -1.0, 1.0)
        k = self.k[at].copy()
        # before the physics: x_c = x_d - x_dc along the normal, the motion along the wall, the wall
        x_dc = a * self.x_dc_scale_m
        self.x_dc[at] = x_dc
        p_c = np.zeros((len(ids), 3))
        p_c[:, 0] = self.x_d[at] - x_dc
        p_c[:, 2] = self.z0[at] + self._tables[1, ids, k]
        v_ff = np.zeros((len(ids), 3))
        v_ff[:, 2] = self._tables[2, ids, k]
        ph.ctrl[at, :N_JOINTS] = self.inner.torques(ph, None if full else ids, p_c, v_ff, self.q_posture[at])
        # the substeps, torques held; the wall refreshed before each at its time and the tool's s
        # (the first substep's at the last sample). A flat wall whose k_e holds over the period gets the
        # same values at every refresh, so its substeps run in one call (bit for bit the same).
        S = self.substeps
        static = self.flat[at] & self._k_e_holds[ids, k]
        if static.all():
            ph.step(None if full else ids, S)
        else:
            if static.any():
                ph.step(ids[static], S)
            moving = ids[~static]
            k_moving = k[~static] * S
            for j in range(S):
                if j:
                    self._update_wall(moving, k_moving + j)
                ph.step(moving, 1)
        # after: the clock, the force, the force error
        k += 1
        self.k[at] = k
        f_d = self._tables[0, ids, k]
        self.f_d[at] = f_d
        qv = ph.qvel[at]
        speed2 = np.einsum("ij,ij->i", qv, qv)
        diverged = ~(speed2 < MAX_JOINT_SPEED_RAD_S**2) | (ph.time[at] < k * T - self._t_tol)
        if not diverged.any():
            self._measure(ids, k)
            e_f = f_d - self.f_meas[at]
            self.de_f[at] += self._de_alpha * ((e_f - self.e_f[at]) / T - self.de_f[at])
            self.e_f[at] = e_f
            self._write_obs(ids)
            f_true = self.f_true[at].copy()
        else:
            ok = ids[~diverged]
            f_true = np.zeros(len(ids))
            if len(ok):
                self._measure(ok, self.k[ok])
                e_f = self.f_d[ok] - self.f_meas[ok]
                self.de_f[ok] += self._de_alpha * ((e_f - self.e_f[ok]) / T - self.de_f[ok])
                self.e_f[ok] = e_f
                self._write_obs(ok)
                f_true[~diverged] = self.f_true[ok]
            bad = ids[diverged]
            self.f_true[bad] = self.f_meas[bad] = 0.0
        # the episode end, in the single env's order
        live = ~diverged
        safety = live & (f_true > self.safety_n[at])
        live &= ~safety
        touching = live & (f_true > 0.0)
        had = self.had_contact[at] | touching
        self.had_contact[at] = had
        no_contact = np.where(touching, 0.0, self.no_contact_s[at])
        lost = live & ~touching & had
        no_contact[lost] += T
        self.no_contact_s[at] = no_contact
        gone = lost & (no_contact > self.loss_limit_s[at])
        live &= ~gone
        limit = live & (ph.nl[at] > 0)
        term = diverged | safety | gone | limit
        if term.any():
            reason = np.full(len(ids), None, dtype=object)
            reason[diverged] = "diverged"
            reason[safety] = "safety_limit"
            reason[gone] = "contact_lost"
            reason[limit] = "joint_limit"
            reasons[ids] = reason
        trunc = ~term & (k >= self.n_steps[at])
        rf = -np.minimum(np.abs(f_d - f_true) / f_d, 2.0)
        step = (a - self.last_action[at]).tolist()  # squared with libm's pow, as Python's ** (numpy's x*x differs)
        rs = -self.smooth_weight * np.fromiter(map(math.pow, step, [2.0] * len(step)), float, len(step))
        rt = np.where(term, self._terminal_reward(ids, k), 0.0) if term.any() else np.zeros(len(ids))
        self.last_action[at] = a
        rewards[ids] = rf + rs + rt
        terminated[ids], truncated[ids] = term, trunc
        r_force[ids], r_smooth[ids], r_term[ids] = rf, rs, rt
        clipped[ids] = a != a_raw

    def _terminal_reward(self, ids: np.ndarray, k: np.ndarray) -> np.ndarray | float:
        """reward_terminal of sub-envs ``ids`` terminating after step k (v0: the penalty)."""
        return -self.termination_penalty

    def _observations(self) -> np.ndarray:
        """What reset and step return (v0: the observation layout itself)."""
        return self._obs.copy()

    def _infos(self, ids, terminated, truncated, r_force, r_smooth, r_term, clipped, reasons) -> dict:
        """Gymnasium's vector info: one array per key over all sub-envs, ``_key`` True where set (``ids``,
        zero elsewhere); ``termination_reason`` where a sub-env terminated. Each key its own array."""
        n = self.num_envs
        full = len(ids) == n
        rows = np.empty((len(_INFO_KEYS) - 1, n))  # the float keys, in _INFO_KEYS' order
        np.multiply(self.k, self.period_s, out=rows[0])
        rows[1:9] = (self.f_true, self.f_meas, self.f_d, self.ws_ke, self.ws_xe, self.ws_p, self.ws_x, self.ws_s)
        np.subtract(self.x_d, self.x_dc, out=rows[9])
        rows[10:] = (self.x_dc, r_force, r_smooth, r_term)
        masks = np.zeros((len(_INFO_KEYS), n), bool)
        masks[:, ids] = True
        if not full:
            rows = np.where(masks[0], rows, 0.0)
            clipped = np.where(masks[0], clipped, False)
        info: dict[str, Any] = {}
        for j, key in enumerate(_INFO_KEYS[:-1]):
            info[key] = rows[j]
            info["_" + key] = masks[j]
        info["action_clipped"] = clipped
        info["_action_clipped"] = masks[-1]
        if terminated.any():
            info["termination_reason"] = reasons
            info["_termination_reason"] = terminated.copy()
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
        EzPickle.__init__(self, num_envs=num_envs, scenario=scenario, x_dc_scale_m=x_dc_scale_m,
                          de_f_cutoff_hz=de_f_cutoff_hz, smooth_weight=smooth_weight,
                          termination_penalty=termination_penalty, normalize_obs=normalize_obs, nthread=nthread,
                          render_mode=render_mode, inner_loop=inner_loop)
        self.normalize_obs = normalize_obs
        if normalize_obs:  # the single v1 env's normalised Box
            self.single_observation_space = spaces.Box(obs_layout.normalize(self._obs_low, self.x_dc_scale_m),
                                                       obs_layout.normalize(self._obs_high, self.x_dc_scale_m),
                                                       dtype=np.float32)
            self.observation_space = batch_space(self.single_observation_space, num_envs)

    def _terminal_reward(self, ids: np.ndarray, k: np.ndarray) -> np.ndarray:
        per_step = v1.WORST_FORCE_REWARD + self.smooth_weight * v1.MAX_ACTION_JUMP**2
        return -self.termination_penalty + -(self.n_steps[ids] - k) * per_step

    def _observations(self) -> np.ndarray:
        return obs_layout.normalize(self._obs, self.x_dc_scale_m) if self.normalize_obs else self._obs.copy()
