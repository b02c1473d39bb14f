"""``FTI/SurfaceTracking-v0``: a 7-DoF arm keeps a force along the normal of a part whose true shape and pose
it does not know, while sliding a stroke over it against friction.

## Description

The scenario (:mod:`fti_env.surface_scenario`) gives a *nominal* surface (plane, cylinder, sphere or
freeform, with burr / indent / step / texture features) and a stroke on it; the *true* surface is offset,
tilted and bent from it. The tool sphere (radius 0.01 m) starts on the true surface or at a standoff from it
along the nominal normal, so approach and impact are part of the task, then follows the stroke while a
force-tracking law, acting through the action, must hold the normal contact force at f_d(t). The inner
motion loop (:mod:`fti_env.arm`) makes the tool tip track ``x_c = x_d - x_dc`` with the tool axis along the
nominal normal at the current path point; ``x_d`` lies ``x_d_depth_m`` below the nominal path along its
normal (the paper's position-based impedance structure, Lee & Buss 2008, Fig. 3, in three dimensions). The
contact (:mod:`fti_env.surface_contact`): a spring ``f_n = k_e(t) p`` (+ optional damping) along the true
normal, Coulomb friction mu with a regularisation of stick and slip. A row's true surface is queried once per
control step at the tool sphere's centre, inside the contact kernel, by the compiled query
(:mod:`fti_env.surfaces.compiled`, within 1e-12 of the numpy reference; a plain plane row uses its plane
directly).

Everything is written once on arrays of N rows (:class:`SurfaceTask`): ``gym.make_vec(...,
vectorization_mode="vector_entry_point")`` steps N rows (:class:`SurfaceTrackingVectorEnv`) on MuJoCo's batch
engine (:class:`fti_env.batched_plant.CpuPhysics`), and ``gym.make("FTI/SurfaceTracking-v0")`` is the
N = 1 view (:class:`SurfaceTrackingEnv`). A row's trace never depends on N or on its neighbours.

## Action Space

``Box(-1, 1, (3,), float32)``, applied once per control period (500 Hz by default).

| idx | action | scaling | unit |
|-----|--------|---------|------|
| 0-2 | compliant offset x_dc in the world frame (x, y, z) | ``x_dc = a * x_dc_scale_m`` (default 0.2 m) | m |

``x_c = x_d - x_dc``: a positive component moves the command back along that world axis. A law acting
along its normal estimate n_hat sends ``a = (x_dc_n / x_dc_scale_m) * (-n_hat)`` (pushing into the part is
``x_dc`` along the outward normal negative). Out-of-range actions are clipped to [-1, 1]
(``info["action_clipped"]``); non-finite or non-real actions, or another shape, raise ``ValueError``.

## Observation Space

``Box(OBS_LOW, OBS_HIGH, (26,), float32)`` (bounds: :data:`OBS_LOW`, :data:`OBS_HIGH`; the wrench is clipped
to them), never NaN (a diverged step ends the episode with the last finite one):

| idx | observation | unit |
|-----|-------------|------|
| 0-2 | wrist force, world frame: the force the tool exerts on the arm (contact + weight - inertia), sensor model and delay applied; gravity-compensated if ``gravity_compensation`` | N |
| 3-5 | wrist torque about the wrist site, world frame, likewise | N m |
| 6-8 | tool tip position (world) | m |
| 9-11 | tool tip velocity (world) | m/s |
| 12-14 | nominal path point at t (on the nominal surface) | m |
| 15-17 | nominal path unit tangent at t | - |
| 18-20 | nominal outward unit normal at the path point | - |
| 21 | f_d(t) | N |
| 22-24 | the last action (clipped) | - |
| 25 | phase t / duration_s | - |

In contact the contact force points along the outward normal: its normal component ``f . n`` is the
normal force (plus the weight's and the friction's parts along n). Never observed: the true surface,
k_e, mu (they are in ``info``). ``x_d = path point - x_d_depth_m * normal``, with ``x_d_depth_m`` in ``info``.

The wrist reading: MuJoCo ``force`` and ``torque`` sensors at the site ``wrist`` (the tool flange), read at the
last physics substep of the period (0.5 ms before the control instant at the defaults), in the sensor frame;
negated (MuJoCo reports what the arm applies to the tool), passed through the sensor model per axis
(:mod:`fti_env.force_sensor`; the torque axes take the force axes' numbers times :data:`TORQUE_ARM_M`), then
rotated to the world frame by the wrist's orientation, gravity-compensated (the tool's static weight wrench,
0.8 kg, subtracted) if asked, and delayed by ``sensor_delay_steps`` control periods.

## Rewards

Per control step, ``reward = reward_force + reward_smooth + reward_terminal``:

- ``reward_force = -min(|f_d - f_n| / f_d, 2)``, f_n the true normal force;
- ``reward_smooth = -smooth_weight * |a_t - a_{t-1}|^2``;
- ``reward_terminal = -termination_penalty`` on the step that terminates, else 0.

Each term is in ``info``.

## Starting State

The tool sphere on the line along the nominal normal through the stroke's first point, touching the true
surface (``just_contact``) or ``standoff_m`` further out; the tool axis along -nominal normal, at rest, joint
angles from IK. Randomness comes only from families and the sensor noise, both from ``np_random``.

## Episode End

Truncation when t reaches the scenario's ``duration_s`` (episode length is scenario data, 5 s in
``surface/train``, 6 s in ``surface/test``, 10 s in ``surface/plane_fig6``, so the env truncates itself, as
``FTI/ForceTracking-v0`` does, rather than through a registration ``TimeLimit`` of one fixed length); termination with ``info["termination_reason"]``:
``diverged`` (non-finite state, or a joint speed above 50 rad/s), ``safety_limit`` (f_n above
``safety_force_n``), ``contact_lost`` (no contact for longer than ``contact_loss_limit_s`` after first contact),
``joint_limit``.

## Arguments

``gymnasium.make("FTI/SurfaceTracking-v0", scenario="surface/train", x_dc_scale_m=0.2, smooth_weight=1.0,
termination_penalty=100.0, gravity_compensation=False, friction_update="period", inner_loop=None,
render_mode=None, width=640, height=480)``; the vector env takes ``num_envs`` and ``nthread`` instead of
the render arguments. ``reset(options={"scenario": ...})`` swaps the scenario (the vector env also takes
``reset_mask``). Pickling and ``copy.deepcopy`` give a fresh env rebuilt from the constructor's arguments
(``EzPickle``; MuJoCo's batch cannot be pickled): it needs ``reset``, and a seeded reset replays the original.
All rows of a vector env share ``control_hz`` and ``physics_hz``. The tables of the path, f_d and k_e on the
control grid take 144 bytes per row and control step (92 MB for 256 rows of 5 s).

## Version History

- v0: first release.
"""

from __future__ import annotations

import math
from typing import Any

import gymnasium as gym
import mujoco
import numpy as np
from gymnasium import spaces
from gymnasium.utils import EzPickle, seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space
from numba import njit

from fti_env import inner_loop_kernel as kernel
from fti_env.arm import N_JOINTS, InnerLoop, InnerLoopGains
from fti_env.batched_plant import CpuPhysics
from fti_env.force_sensor import lowpass_alpha
from fti_env.surface_contact import FRICTION_UPDATES, contact_row
from fti_env.surface_model import load_surface_model, orientation_quat, tool_mass_kg
from fti_env.surface_scenario import (
    SurfaceFamily,
    SurfaceScenario,
    load_surface_scenario,
)
from fti_env.surface_stroke import tabulate
from fti_env.surfaces import TOOL_RADIUS_M, Plane, render_geoms
from fti_env.surfaces.compiled import SurfaceTable, query_point
from fti_env.validation import ConfigError, as_int, choice, non_negative, positive
from fti_env.vector_env import check_action_array, sub_env_seeds

MAX_JOINT_SPEED_RAD_S = 50.0
OBS_SIZE = 26
#: observation bounds (the Box; every observation is clipped to it after rounding to float32): the wrench at
#: 1e4 N and 1e3 N m (clipped: impacts and noise are unbounded; far beyond the 300 N safety limit), positions
#: within the arm's reach of 0.86 m from the shoulder at (-0.15, 0, 0.5) m (the tool tip and, through the
#: reach rule, the path), speeds at 80 m/s (a joint speed of 50 rad/s ends the episode; 50 x 1.584 m of levers),
#: unit vectors, f_d at most 1e4 N, the action in [-1, 1], the phase in [0, 1]
_SHOULDER_M, _REACH_M = np.array([-0.15, 0.0, 0.5]), 0.86
OBS_LOW = np.concatenate([[-1e4] * 3, [-1e3] * 3, _SHOULDER_M - _REACH_M, [-80.0] * 3, _SHOULDER_M - _REACH_M,
                          [-1.0] * 6, [0.0], [-1.0] * 3, [0.0]]).astype(np.float32)
OBS_HIGH = np.concatenate([[1e4] * 3, [1e3] * 3, _SHOULDER_M + _REACH_M, [80.0] * 3, _SHOULDER_M + _REACH_M,
                           [1.0] * 6, [1e4], [1.0] * 3, [1.0]]).astype(np.float32)
#: the sensor model's numbers (N) act on the torque axes times this lever (m)
TORQUE_ARM_M = 0.1
GRAVITY_M_S2 = 9.81

_arm = kernel._arm
_N_WORK = kernel.N_WORK


@njit(nogil=True, cache=True, error_model="numpy")
def _point_velocity(cvel_body, com, x, out):
    """``mj_objectVelocity``'s linear part (world frame) of the point x on a body: cvel_lin - (x - com) x w."""
    d0, d1, d2 = x[0] - com[0], x[1] - com[1], x[2] - com[2]
    w0, w1, w2 = cvel_body[0], cvel_body[1], cvel_body[2]
    out[0] = cvel_body[3] - (d1 * w2 - d2 * w1)
    out[1] = cvel_body[4] - (d2 * w0 - d0 * w2)
    out[2] = cvel_body[5] - (d0 * w1 - d1 * w0)


@njit(nogil=True, cache=True, error_model="numpy")
def command_rows(rows, k, a, x_dc_scale_m, depth, tables, par0, site, root, cdof, subtree_com, site_xpos, site_xmat,
                 qpos, qvel, mass, qfrc_bias, q_posture, idx, ctrl, x_dc, hold):
    """Before the physics, rows ``rows`` at step k: ``x_dc = a scale``, ``x_c = x_d - x_dc`` with
    ``x_d = path point - depth normal``, the tool along -normal, v_ff along the tangent; the inner loop's
    torques (:func:`fti_env.inner_loop_kernel._arm`, one parameter row per arm) into ``ctrl``. ``hold``: the
    command is the tool where it is, at rest (the arm held still, for the reading at a reset)."""
    work = np.empty(_N_WORK)
    par = np.empty(par0.shape[0])
    p_c, v_ff, out = np.empty(3), np.empty(3), np.empty(7)
    for j in range(rows.shape[0]):
        i = rows[j]
        t = tables[i, k[j]]
        for c in range(3):
            xdc = a[j, c] * x_dc_scale_m
            x_dc[i, c] = xdc
            p_c[c] = site_xpos[i, site, c] if hold else (t[c] - depth[i] * t[6 + c]) - xdc
            v_ff[c] = 0.0 if hold else t[9 + c]
        par[:] = par0
        par[4:8] = t[12:16]
        _arm(cdof[i], subtree_com[i, root], site_xpos[i, site], site_xmat[i, site], qpos[i], qvel[i], mass[i],
             qfrc_bias[i], p_c, v_ff, q_posture[i], par, idx, work, out)
        ctrl[i, :7] = out


@njit(nogil=True, cache=True, error_model="numpy")
def contact_rows(rows, k_e, surf_kind, surf_pose, surf_shape, surf_bumps, surf_n_bumps, surf_features,
                 surf_n_features, is_plane, plane_n, plane_c, b_c, mu, v_eps, radius_m,
                 center, tool_body, root, site_xpos, cvel, subtree_com, xipos, gear, bias, act, xfrc,
                 f_n, f_t, pen, k_e_now, n_true, c0):
    """The contact of rows ``rows`` at the current state (:func:`fti_env.surface_contact.contact_row`): a plane
    row's geometry here, another row's from its true surface's compiled query at the sphere's centre
    (:func:`fti_env.surfaces.compiled.query_point`, the ``surf_*`` arrays of a
    :class:`~fti_env.surfaces.compiled.SurfaceTable`)."""
    v = np.empty(3)
    closest, normal = np.empty(3), np.empty(3)
    work = np.empty(32)
    for j in range(rows.shape[0]):
        i = rows[j]
        c = site_xpos[i, center]
        _point_velocity(cvel[i, tool_body], subtree_com[i, root], c, v)
        if is_plane[i]:
            n = plane_n[i]
            sd = (c[0] - plane_c[i, 0]) * n[0] + (c[1] - plane_c[i, 1]) * n[1] + (c[2] - plane_c[i, 2]) * n[2]
            for a in range(3):
                normal[a] = n[a]
                closest[a] = c[a] - sd * n[a]
        else:
            sd = query_point(c, surf_kind[i], surf_pose[i], surf_shape[i], surf_bumps[i], surf_n_bumps[i],
                             surf_features[i], surf_n_features[i], closest, normal, work)
        fn, p = contact_row(k_e[j], b_c[i], mu[i], v_eps[i], radius_m, closest, normal, sd, c, v,
                            xipos[i, tool_body], gear[i, act], bias[i, act], xfrc[i, tool_body], f_t[i])
        f_n[i], pen[i], k_e_now[i] = fn, p, k_e[j]
        n_true[i] = normal
        c0[i] = closest


@njit(nogil=True, cache=True, error_model="numpy")
def sensor_obs_rows(rows, k, sensordata, force_adr, torque_adr, ideal, s_bias, noise, s_alpha, s_res, s_state,
                    s_started, torque_arm_m, site_xmat, site_xpos, wrist, tip, xipos, tool_body, root, cvel,
                    subtree_com, compensate, weight_n, ring, delay, tables, last_action, period_s, duration,
                    wrench_true, wrench_obs, obs, obs_low, obs_high, f_n, n_true, center):
    """The wrist reading and the observation of rows ``rows`` at step k (see the module docstring): MuJoCo's
    force and torque (what the arm applies to the tool) negated, the sensor model per axis in the sensor
    frame (``noise`` (n, 6) standard normal draws), rotated to the world, the weight's wrench subtracted if
    ``compensate``, delayed by ``delay`` steps through ``ring``; then the observation row, clipped to
    [obs_low, obs_high] after its rounding to float32 (a NaN stays NaN, as with np.clip).

    The spring is an actuator on the tool's centre site: MuJoCo applies it as a joint-space force, which its
    force and torque sensors (body interaction forces from the recursive Newton-Euler pass) do not see. Its
    wrench on the tool, ``f_n`` along the true normal ``n_true`` at the site ``center`` (the row's values at
    this control instant), is added to the reading here, in the sensor frame, before the sensor model. The
    friction is applied as ``xfrc_applied``, which the sensors do see."""
    raw, meas, v = np.empty(6), np.empty(6), np.empty(3)
    slots = ring.shape[1]
    for j in range(rows.shape[0]):
        i = rows[j]
        R = site_xmat[i, wrist]
        fs0, fs1, fs2 = f_n[i] * n_true[i, 0], f_n[i] * n_true[i, 1], f_n[i] * n_true[i, 2]
        r0 = site_xpos[i, center, 0] - site_xpos[i, wrist, 0]
        r1 = site_xpos[i, center, 1] - site_xpos[i, wrist, 1]
        r2 = site_xpos[i, center, 2] - site_xpos[i, wrist, 2]
        ts0, ts1, ts2 = r1 * fs2 - r2 * fs1, r2 * fs0 - r0 * fs2, r0 * fs1 - r1 * fs0
        for a in range(3):  # the spring's world wrench in the sensor frame: R^T (R maps sensor to world)
            raw[a] = -sensordata[i, force_adr + a] + R[a] * fs0 + R[3 + a] * fs1 + R[6 + a] * fs2
            raw[3 + a] = -sensordata[i, torque_adr + a] + R[a] * ts0 + R[3 + a] * ts1 + R[6 + a] * ts2
        meas[:] = raw
        if not ideal[i]:
            for a in range(6):
                scale = 1.0 if a < 3 else torque_arm_m
                u = raw[a] + s_bias[i] * scale + noise[j, a] * scale
                y = u if not s_started[i] else s_state[i, a] + s_alpha[i] * (u - s_state[i, a])
                s_state[i, a] = y
                res = s_res[i] * scale
                meas[a] = res * np.round(y / res) if res > 0.0 else y
            s_started[i] = True
        # the weight's wrench at the wrist: force (0, 0, -m g), torque (com - wrist) x force
        ax, ay = xipos[i, tool_body, 0] - site_xpos[i, wrist, 0], xipos[i, tool_body, 1] - site_xpos[i, wrist, 1]
        gw = -weight_n if compensate else 0.0
        g_tau0, g_tau1 = ay * gw, -ax * gw
        slot = k[j] % slots
        for w in range(2):
            src = raw if w == 0 else meas
            for b in range(0, 6, 3):
                for r in range(3):
                    val = R[3 * r] * src[b] + R[3 * r + 1] * src[b + 1] + R[3 * r + 2] * src[b + 2]
                    if b == 0 and r == 2:
                        val -= gw
                    elif b == 3 and r == 0:
                        val -= g_tau0
                    elif b == 3 and r == 1:
                        val -= g_tau1
                    if w == 0:
                        wrench_true[i, b + r] = val
                    else:
                        ring[i, slot, b + r] = val
        old = k[j] - delay[i]
        old = max(old, 0)
        wrench_obs[i] = ring[i, old % slots]
        x = site_xpos[i, tip]
        _point_velocity(cvel[i, tool_body], subtree_com[i, root], x, v)
        t = tables[i, k[j]]
        o = obs[i]
        for a in range(6):
            o[a] = wrench_obs[i, a]
        for a in range(3):
            o[6 + a] = x[a]
            o[9 + a] = v[a]
            o[22 + a] = last_action[i, a]
        for a in range(9):
            o[12 + a] = t[a]
        o[21] = t[16]
        o[25] = min(1.0, k[j] * period_s / duration[i])
        for m in range(o.shape[0]):
            if o[m] < obs_low[m]:
                o[m] = obs_low[m]
            elif o[m] > obs_high[m]:
                o[m] = obs_high[m]


REASONS = (None, "diverged", "safety_limit", "contact_lost", "joint_limit")


@njit(nogil=True, cache=True, error_model="numpy")
def speed_time_check(rows, k, qvel, time, period_s, time_tol_s, speed2_limit, diverged):
    """A row diverged: a joint speed^2 sum not below the limit (or not finite), or MuJoCo reset its time."""
    for j in range(rows.shape[0]):
        i = rows[j]
        s2 = 0.0
        for a in range(qvel.shape[1]):
            s2 += qvel[i, a] * qvel[i, a]
        diverged[j] = not (s2 < speed2_limit) or time[i] < k[j] * period_s - time_tol_s


@njit(nogil=True, cache=True, error_model="numpy")
def end_rows(rows, k, a, a_raw, diverged, tables, f_n, obs, safety, had_contact, no_contact_s, loss_limit, nl,
             n_steps, last_action, smooth_weight, penalty, period_s, out, code, clipped):
    """After the sample: the episode end (``code``: index in :data:`REASONS`, checked in its order), truncation,
    the reward terms; the last action recorded (and observed)."""
    for j in range(rows.shape[0]):
        i = rows[j]
        f = 0.0 if diverged[j] else f_n[i]
        c = 0
        if diverged[j]:
            c = 1
            f_n[i] = 0.0
        else:
            for m in range(obs.shape[1]):
                if not np.isfinite(obs[i, m]):
                    c = 1
        if c == 0 and f > safety[i]:
            c = 2
        if c == 0:
            if f > 0.0:
                had_contact[i] = True
                no_contact_s[i] = 0.0
            elif had_contact[i]:
                no_contact_s[i] += period_s
                if no_contact_s[i] > loss_limit[i]:
                    c = 3
        if c == 0 and nl[i] > 0:
            c = 4
        code[j] = c
        f_d = tables[i, k[j], 16]
        rf = -min(abs(f_d - f) / f_d, 2.0)
        d0, d1, d2 = a[j, 0] - last_action[i, 0], a[j, 1] - last_action[i, 1], a[j, 2] - last_action[i, 2]
        rs = -smooth_weight * (d0 * d0 + d1 * d1 + d2 * d2)
        rt = -penalty if c > 0 else 0.0
        out[0, j], out[1, j], out[2, j], out[3, j] = rf + rs + rt, rf, rs, rt
        out[5, j] = 1.0 if (c == 0 and k[j] >= n_steps[i]) else 0.0
        clipped[j] = a[j, 0] != a_raw[j, 0] or a[j, 1] != a_raw[j, 1] or a[j, 2] != a_raw[j, 2]
        for m in range(3):
            last_action[i, m] = a[j, m]
            obs[i, 22 + m] = a[j, m]


@njit(nogil=True, cache=True, error_model="numpy")
def clip_unit(a_raw):
    """The actions clipped to [-1, 1] (a new array of a_raw's dtype; a_raw is checked finite)."""
    a = np.empty_like(a_raw)
    for j in range(a_raw.shape[0]):
        for c in range(a_raw.shape[1]):
            a[j, c] = min(max(a_raw[j, c], -1.0), 1.0)
    return a


@njit(nogil=True, cache=True, error_model="numpy")
def info_rows(rows, k, tables, depth, x_dc, f_t, period_s, t_s, f_d, f_mag, x_d, x_c):
    """The info values read off the tables at each row's step: t, f_d, |friction|, x_d and x_c = x_d - x_dc."""
    for j in range(rows.shape[0]):
        i = rows[j]
        t = tables[i, k[i]]
        t_s[j] = k[i] * period_s
        f_d[j] = t[16]
        f_mag[j] = math.sqrt(f_t[i, 0] * f_t[i, 0] + f_t[i, 1] * f_t[i, 1] + f_t[i, 2] * f_t[i, 2])
        for c in range(3):
            x_d[j, c] = t[c] - depth[i] * t[6 + c]
            x_c[j, c] = x_d[j, c] - x_dc[i, c]


def _check_options(options, allowed: list[str]) -> dict:
    if options is None:
        return {}
    if not isinstance(options, dict) or set(options) - set(allowed):
        raise ConfigError(f"options: allowed keys are {sorted(allowed)}, got {options!r}")
    return options


class SurfaceTask:
    """The plant and the task on N rows: every array has the row axis first. ``ids`` are sorted int arrays."""

    def __init__(self, num_envs: int, scenario: Any = "surface/train", x_dc_scale_m: float = 0.2,
                 smooth_weight: float = 1.0, termination_penalty: float = 100.0, gravity_compensation: bool = False,
                 friction_update: str = "period", inner_loop: Any = None, nthread: int = 1):
        n = self.num_envs = as_int("num_envs", num_envs, low=1)
        self.x_dc_scale_m = positive("x_dc_scale_m", x_dc_scale_m)
        self.smooth_weight = non_negative("smooth_weight", smooth_weight)
        self.termination_penalty = non_negative("termination_penalty", termination_penalty)
        if not isinstance(gravity_compensation, bool):
            raise ConfigError(f"gravity_compensation: expected true or false, got {gravity_compensation!r}")
        self.gravity_compensation = gravity_compensation
        self.friction_update = choice("friction_update", friction_update, FRICTION_UPDATES)
        self.gains = InnerLoopGains.from_config(inner_loop)
        specs = scenario if isinstance(scenario, (list, tuple)) else [scenario] * n
        if len(specs) != n:
            raise ConfigError(f"scenario: expected one spec or a list of {n}, got {len(specs)}")
        self.sources = [load_surface_scenario(s) for s in specs]
        first = [self._first(s) for s in self.sources]
        self.control_hz, self.physics_hz = first[0].control_hz, first[0].physics_hz
        for i, sc in enumerate(first):
            self._check_rates(sc, f"scenario[{i}]")
        self.period_s = 1.0 / self.control_hz
        self.substeps = self.physics_hz // self.control_hz
        self.gains.check_rate(self.period_s)

        self.model = load_surface_model()
        ph = self.physics = CpuPhysics(n, self.physics_hz, nthread=nthread, model=self.model)
        m = self.model
        b = ph.batch
        self.xfrc = b.bind("xfrc_applied")
        self.sensordata = b.bind("sensordata")
        self.xipos = b.bind("xipos")
        self.tip = m.site("tool_tip").id
        self.center = m.site("tool_center").id
        self.wrist = m.site("wrist").id
        self.tool_body = m.body("tool").id
        self.root = int(m.body_rootid[self.tool_body])
        self.act = m.actuator("wall_spring").id
        self.force_adr = int(m.sensor_adr[m.sensor("wrist_force").id])
        self.torque_adr = int(m.sensor_adr[m.sensor("wrist_torque").id])
        self.tool_mass_kg = tool_mass_kg(m)
        self._idx, _, _ = kernel.model_constants(m, self.tip)
        self._par0 = InnerLoop(m, self.gains)._par.copy()
        self._all = np.arange(n, dtype=np.int64)

        self.rngs: list = [None] * n
        self.seeds: list = [None] * n
        self.scenarios: list[SurfaceScenario | None] = [None] * n
        self.true: list = [None] * n
        z = np.zeros
        self.k = z(n, np.int64)
        self.n_steps = z(n, np.int64)
        self.is_plane = z(n, bool)
        self.plane_n, self.plane_c = z((n, 3)), z((n, 3))
        self.b_c, self.mu, self.v_eps, self.depth = z(n), z(n), z(n), z(n)
        self.safety, self.loss_limit, self.duration = z(n), z(n), z(n)
        self.delay = z(n, np.int64)
        self.sens_ideal = np.ones(n, bool)
        self.sens_bias, self.sens_noise, self.sens_alpha, self.sens_res = z(n), z(n), np.ones(n), z(n)
        self.sens_state, self.sens_started = z((n, 6)), z(n, bool)
        self.q_posture = z((n, N_JOINTS))
        self.last_action, self.x_dc = z((n, 3)), z((n, 3))
        self.had_contact, self.no_contact_s = z(n, bool), z(n)
        # the last sample's values
        self.f_n, self.f_t, self.p, self.k_e_now = z(n), z((n, 3)), z(n), z(n)
        self.n_true, self.c0 = z((n, 3)), z((n, 3))
        self.wrench_true, self.wrench_obs = z((n, 6)), z((n, 6))
        self.obs = z((n, OBS_SIZE), np.float32)
        self._tables_len = 0
        self._alloc_tables(2)
        self._ring = z((n, 1, 6))
        self.surface_table = SurfaceTable(n)  # each row's true surface as parameters, for the compiled query
        self._noise = z((n, 6))

    # ------------------------------------------------------------------ scenarios
    @staticmethod
    def _first(src):
        return src.sample(np.random.default_rng(0)) if isinstance(src, SurfaceFamily) else src

    def _check_rates(self, sc: SurfaceScenario, field: str) -> None:
        if (sc.control_hz, sc.physics_hz) != (self.control_hz, self.physics_hz):
            raise ConfigError(f"{field}: control_hz {sc.control_hz} and physics_hz {sc.physics_hz} differ from the "
                              f"other rows' {self.control_hz} and {self.physics_hz} (the batch steps together)")

    def _alloc_tables(self, length: int) -> None:
        """The per-row tables on the control grid: path point, tangent, normal (3 each), v_ff (3), quaternion
        (4), f_d, k_e: 18 columns, 144 bytes per row and control step."""
        if length <= self._tables_len:
            return
        old, n = getattr(self, "tables", None), self.num_envs
        self.tables = np.zeros((n, length, 18))
        if old is not None:
            self.tables[:, :old.shape[1]] = old
        self._tables_len = length

    def set_sources(self, specs) -> None:
        specs = specs if isinstance(specs, (list, tuple)) else [specs] * self.num_envs
        if len(specs) != self.num_envs:
            raise ConfigError(f"options.scenario: expected one spec or a list of {self.num_envs}, got {len(specs)}")
        sources = [load_surface_scenario(s) for s in specs]
        for i, s in enumerate(sources):
            self._check_rates(self._first(s), f"options.scenario[{i}]")
        self.sources = sources

    # ------------------------------------------------------------------ reset
    def reset_rows(self, ids: np.ndarray, rngs: list) -> None:
        """Start new episodes on rows ``ids`` with the generators ``rngs`` (one per id)."""
        q0 = np.zeros((len(ids), N_JOINTS))
        for j, i in enumerate(ids):
            self.rngs[i] = rngs[j]
            src = self.sources[i]
            sc = src.sample(rngs[j]) if isinstance(src, SurfaceFamily) else src
            self._check_rates(sc, f"scenario[{i}]")
            q0[j] = self._begin(i, sc)
        ph = self.physics
        ph.reset(ids, q0)
        self.xfrc[ids] = 0.0
        self.q_posture[ids] = q0
        ph.forward(ids)
        # hold the arm where it is for the first reading (the reset's forward ran with zero torques)
        self._command(ids, self.k[ids], np.zeros((len(ids), 3)), hold=True)  # the arm held still for the reading
        self.x_dc[ids] = 0.0
        ph.batch.forward(ids, stage=int(mujoco.mjtStage.mjSTAGE_ACC))
        self._sample(ids)

    def _begin(self, i: int, sc: SurfaceScenario) -> np.ndarray:
        """Row i's episode data from scenario ``sc``; returns its start pose."""
        self.scenarios[i] = sc
        self.true[i] = sc.true
        K = sc.n_control_steps
        self._alloc_tables(K + 2)
        T = sc.control_period_s
        path = tabulate(sc.nominal, sc.stroke, T, K)
        tab = self.tables[i]
        tab[:] = 0.0
        tab[:K + 1, 0:3], tab[:K + 1, 3:6], tab[:K + 1, 6:9] = path.point_m, path.tangent, path.normal
        tab[:K + 1, 9:12] = path.tangent * path.speed_m_s[:, None]
        tab[:K + 1, 12:16] = orientation_quat(path.normal)
        t = (np.arange(K + 1) * T).tolist()  # Python floats: the schedules are scalar functions
        tab[:K + 1, 16] = [sc.force(x) for x in t]
        tab[:K + 1, 17] = [sc.stiffness(x) for x in t]
        tab[K + 1:] = tab[K]  # the row's last values hold past its end (rows of other lengths step on)
        self.k[i], self.n_steps[i] = 0, K
        self.is_plane[i] = isinstance(sc.true, Plane)
        self.surface_table.set_row(i, sc.true)
        if self.is_plane[i]:
            self.plane_n[i] = sc.true.pose.normal
            self.plane_c[i] = sc.true.pose.position_m
        self.b_c[i], self.mu[i], self.v_eps[i] = sc.damping_n_s_per_m, sc.mu, sc.friction_v_eps_m_s
        self.depth[i] = sc.x_d_depth_m
        self.safety[i], self.loss_limit[i], self.duration[i] = sc.safety_force_n, sc.contact_loss_limit_s, sc.duration_s
        d = self.delay[i] = sc.sensor_delay_steps
        if self._ring.shape[1] < d + 1:
            ring = np.zeros((self.num_envs, d + 1, 6))
            ring[:, :self._ring.shape[1]] = self._ring
            self._ring = ring
        self._ring[i] = 0.0
        sm = sc.sensor
        self.sens_ideal[i] = sm.is_ideal
        self.sens_bias[i], self.sens_noise[i], self.sens_res[i] = sm.bias_n, sm.noise_std_n, sm.resolution_n
        self.sens_alpha[i] = 1.0 if sm.lowpass_hz is None else lowpass_alpha(sm.lowpass_hz, T)
        self.sens_started[i] = False
        self.sens_state[i] = 0.0
        self._noise[:] = 0.0  # unused draws stay zero (a noiseless batch skips refilling it)
        self.last_action[i] = 0.0
        self.x_dc[i] = 0.0
        self.had_contact[i] = False
        self.no_contact_s[i] = 0.0
        return sc.start_pose()

    # ------------------------------------------------------------------ pieces of a step
    def _command(self, ids, k, a, hold: bool = False) -> None:
        ph = self.physics
        command_rows(ids, k, a, self.x_dc_scale_m, self.depth, self.tables, self._par0, self.tip, self.root, ph.cdof,
                     ph.subtree_com, ph.site_xpos, ph.site_xmat, ph.qpos, ph.qvel, ph.M, ph.qfrc_bias,
                     self.q_posture, self._idx, ph.ctrl, self.x_dc, hold)

    def _contact(self, ids, k_e) -> None:
        """Refresh the spring's tangent plane and the friction at the current state of rows ``ids``; a row
        whose true surface is not a plane queries it (its own surface, one point) inside the kernel."""
        ph = self.physics
        st = self.surface_table
        contact_rows(ids, k_e, st.kind, st.pose, st.shape, st.bumps, st.n_bumps, st.features, st.n_features,
                     self.is_plane, self.plane_n, self.plane_c, self.b_c, self.mu,
                     self.v_eps, TOOL_RADIUS_M, self.center, self.tool_body, self.root, ph.site_xpos, ph.cvel,
                     ph.subtree_com, self.xipos, ph._gear, ph._bias, self.act, self.xfrc, self.f_n, self.f_t, self.p,
                     self.k_e_now, self.n_true, self.c0)

    def _sample(self, ids) -> None:
        """The control instant of rows ``ids``: contact refreshed for the next period, wrench, observation."""
        k = self.k[ids]
        self._contact(ids, self.tables[ids, k, 17])
        ph = self.physics
        noise = self._noise
        if noise.shape[0] < len(ids):
            noise = self._noise = np.zeros((len(ids), 6))
        if np.count_nonzero(self.sens_noise):  # (count_nonzero: less call overhead than any() on small arrays)
            noise[:len(ids)] = 0.0
            for j in np.flatnonzero(self.sens_noise[ids] > 0.0):  # one draw of 6 per noisy row, from its generator
                i = ids[j]
                noise[j] = self.sens_noise[i] * self.rngs[i].standard_normal(6)
        sensor_obs_rows(ids, k, self.sensordata, self.force_adr, self.torque_adr, self.sens_ideal, self.sens_bias,
                        noise, self.sens_alpha, self.sens_res, self.sens_state, self.sens_started, TORQUE_ARM_M,
                        ph.site_xmat, ph.site_xpos, self.wrist, self.tip, self.xipos, self.tool_body, self.root,
                        ph.cvel, ph.subtree_com, self.gravity_compensation, self.tool_mass_kg * GRAVITY_M_S2,
                        self._ring, self.delay, self.tables, self.last_action, self.period_s, self.duration,
                        self.wrench_true, self.wrench_obs, self.obs, OBS_LOW, OBS_HIGH, self.f_n, self.n_true,
                        self.center)

    # ------------------------------------------------------------------ the step
    def step_rows(self, ids: np.ndarray, a_raw: np.ndarray) -> dict:
        """One control step of rows ``ids`` (sorted) with actions a_raw (n, 3) (checked, unclipped). Returns the
        step's per-row outputs as arrays."""
        ph = self.physics
        a = clip_unit(a_raw)
        k = self.k[ids].copy()
        self._command(ids, k, a)
        S = self.substeps
        batch_ids = None if len(ids) == self.num_envs else ids  # all rows: MuJoCo's batch skips reading the ids
        if self.friction_update == "period":
            ph.step(batch_ids, S)
        else:
            k_e = self.tables[ids, k, 17]
            for j in range(S):
                if j:
                    self._contact(ids, k_e)
                ph.step(batch_ids, 1)
        k += 1
        self.k[ids] = k
        n = len(ids)
        diverged = np.empty(n, bool)
        speed_time_check(ids, k, ph.qvel, ph.time, self.period_s, 0.25 / self.physics_hz, MAX_JOINT_SPEED_RAD_S**2,
                         diverged)
        ok = ids[~diverged] if np.count_nonzero(diverged) else ids
        if len(ok):
            self._sample(ok)
        out = np.zeros((6, n))  # reward, reward_force, reward_smooth, reward_terminal, terminated, truncated
        code = np.zeros(n, np.int64)
        clipped = np.zeros(n, bool)
        end_rows(ids, k, a, a_raw, diverged, self.tables, self.f_n, self.obs, self.safety, self.had_contact,
                 self.no_contact_s, self.loss_limit, ph.nl, self.n_steps, self.last_action, self.smooth_weight,
                 self.termination_penalty, self.period_s, out, code, clipped)
        term = code > 0
        reason = np.full(n, None, dtype=object)
        if np.count_nonzero(term):
            reason[term] = np.asarray(REASONS, dtype=object)[code[term]]
        return {"reward": out[0], "terminated": term, "truncated": out[5] > 0, "reward_force": out[1],
                "reward_smooth": out[2], "reward_terminal": out[3], "action_clipped": clipped,
                "termination_reason": reason}

    def info_arrays(self, ids) -> dict:
        """The rows' info values (new arrays over ``ids``, an index array or a slice)."""
        rows = self._all[ids]
        n = len(rows)
        t_s, f_d, f_mag = np.empty(n), np.empty(n), np.empty(n)
        x_d, x_c = np.empty((n, 3)), np.empty((n, 3))
        info_rows(rows, self.k, self.tables, self.depth, self.x_dc, self.f_t, self.period_s, t_s, f_d, f_mag, x_d, x_c)
        return {"t_s": t_s, "f_n_true_n": self.f_n[ids].copy(), "f_d_n": f_d, "friction_n": self.f_t[ids].copy(),
                "friction_magnitude_n": f_mag, "penetration_m": self.p[ids].copy(),
                "k_e_n_per_m": self.k_e_now[ids].copy(), "mu": self.mu[ids].copy(),
                "normal_true": self.n_true[ids].copy(), "closest_true_m": self.c0[ids].copy(),
                "wrench_true": self.wrench_true[ids].copy(), "x_d_m": x_d, "x_dc_m": self.x_dc[ids].copy(),
                "x_c_m": x_c, "x_d_depth_m": self.depth[ids].copy()}


_ENV_ARGS = ("scenario", "x_dc_scale_m", "smooth_weight", "termination_penalty", "gravity_compensation",
             "friction_update", "inner_loop")


class SurfaceTrackingEnv(gym.Env, EzPickle):
    """The N = 1 view of :class:`SurfaceTask`; see the module docstring."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 50}

    def __init__(self, scenario: Any = "surface/train", x_dc_scale_m: float = 0.2, smooth_weight: float = 1.0,
                 termination_penalty: float = 100.0, gravity_compensation: bool = False,
                 friction_update: str = "period", inner_loop: Any = None, render_mode: str | None = None,
                 width: int = 640, height: int = 480):
        EzPickle.__init__(self, scenario, x_dc_scale_m, smooth_weight, termination_penalty, gravity_compensation,
                          friction_update, inner_loop, render_mode, width, height)
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ConfigError(f"render_mode: {render_mode!r} is not one of {[None, *self.metadata['render_modes']]}")
        self.render_mode = render_mode
        self._width, self._height = as_int("width", width, low=16), as_int("height", height, low=16)
        self.task = SurfaceTask(1, scenario, x_dc_scale_m, smooth_weight, termination_penalty, gravity_compensation,
                                friction_update, inner_loop)
        self.action_space = spaces.Box(-1.0, 1.0, shape=(3,), dtype=np.float32)
        self.observation_space = spaces.Box(OBS_LOW, OBS_HIGH, dtype=np.float32)
        self.metadata = {**self.metadata, "render_fps": self.task.control_hz}  # one frame per control step
        self._row = np.zeros(1, np.int64)
        self._episode_end: str | None = "not started"
        self._render = None  # (scenario, model, data, renderer) of the last render

    @property
    def dt(self) -> float:
        return self.task.period_s

    @property
    def scenario(self) -> SurfaceScenario | None:
        return self.task.scenarios[0]

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        options = _check_options(options, ["scenario"])
        if "scenario" in options:
            self.task.set_sources(options["scenario"])
        self.task.reset_rows(self._row, [self.np_random])
        self._episode_end = None
        return self.task.obs[0].copy(), self._info(None)

    def step(self, action):
        if self._episode_end is not None:
            if self._episode_end == "not started":
                raise RuntimeError("step() called before reset(); call reset() first")
            raise RuntimeError(f"step() called after the episode ended ({self._episode_end}); call reset() first")
        a = check_action_array("action", action, (3,))
        out = self.task.step_rows(self._row, a[None, :])
        terminated, truncated = bool(out["terminated"][0]), bool(out["truncated"][0])
        if terminated:
            self._episode_end = f"terminated ({out['termination_reason'][0]})"
        elif truncated:
            self._episode_end = "truncated at the scenario's duration_s"
        info = self._info(out)
        return self.task.obs[0].copy(), float(out["reward"][0]), terminated, truncated, info

    def _info(self, out: dict | None) -> dict:
        info = {k: (v[0] if v.ndim > 1 else v.item()) for k, v in self.task.info_arrays(slice(0, 1)).items()}
        for key in ("reward_force", "reward_smooth", "reward_terminal"):
            info[key] = 0.0 if out is None else float(out[key][0])
        info["action_clipped"] = False if out is None else bool(out["action_clipped"][0])
        if out is not None and out["terminated"][0]:
            info["termination_reason"] = out["termination_reason"][0]
        return info

    def render(self):
        if self.render_mode is None:
            gym.logger.warn("render() called without render_mode; make the env with render_mode='rgb_array'")
            return None
        sc = self.scenario
        if sc is None:
            raise RuntimeError("render() called before reset(); call reset() first")
        if self._render is None or self._render[0] is not sc:
            self.close()
            model = _render_model(sc, self._width, self._height)
            data = mujoco.MjData(model)
            self._render = (sc, model, data, mujoco.Renderer(model, self._height, self._width))
        _, model, data, renderer = self._render
        data.qpos[:] = self.task.physics.qpos[0]
        mujoco.mj_forward(model, data)
        renderer.update_scene(data, camera="side")
        return renderer.render()

    def close(self):
        if self._render is not None:
            self._render[3].close()
            self._render = None


def _render_model(sc: SurfaceScenario, width: int, height: int) -> mujoco.MjModel:
    """The surface task's arm with the true surface drawn (visual geoms; :func:`fti_env.surfaces.render_geoms`)
    and today's wall box hidden."""
    from fti_env.surface_model import surface_spec

    spec = surface_spec()
    spec.visual.global_.offwidth = max(width, 640)
    spec.visual.global_.offheight = max(height, 480)
    spec.geom("wall").rgba = [0.0, 0.0, 0.0, 0.0]
    for i, g in enumerate(render_geoms(sc.true, half_extent_m=0.25)):
        kw = dict(pos=g["pos"], quat=g["quat"], contype=0, conaffinity=0, rgba=[0.85, 0.55, 0.3, 0.8])
        if g["type"] == "hfield":
            h = g["hfield"]
            spec.add_hfield(name=f"surface_{i}", nrow=h["nrow"], ncol=h["ncol"], size=h["size"],
                            userdata=np.asarray(h["data"], dtype=np.float32).ravel().tolist())
            spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_HFIELD, hfieldname=f"surface_{i}", **kw)
        else:
            kind = {"box": mujoco.mjtGeom.mjGEOM_BOX, "cylinder": mujoco.mjtGeom.mjGEOM_CYLINDER,
                    "sphere": mujoco.mjtGeom.mjGEOM_SPHERE}[g["type"]]
            size = list(g["size"]) + [0.0] * (3 - len(g["size"]))
            spec.worldbody.add_geom(type=kind, size=size, **kw)
    return spec.compile()


class SurfaceTrackingVectorEnv(VectorEnv, EzPickle):
    """N rows of :class:`SurfaceTask` as a Gymnasium ``VectorEnv`` (``AutoresetMode.NEXT_STEP``; seeds s + i;
    info a dict of arrays with ``_key`` masks; pickled as a fresh env rebuilt from its arguments)."""

    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP, "render_modes": []}

    def __init__(self, num_envs: int = 1, scenario: Any = "surface/train", x_dc_scale_m: float = 0.2,
                 smooth_weight: float = 1.0, termination_penalty: float = 100.0, gravity_compensation: bool = False,
                 friction_update: str = "period", inner_loop: Any = None, nthread: int = 1,
                 render_mode: str | None = None):
        EzPickle.__init__(self, num_envs=num_envs, scenario=scenario, x_dc_scale_m=x_dc_scale_m,
                          smooth_weight=smooth_weight, termination_penalty=termination_penalty,
                          gravity_compensation=gravity_compensation, friction_update=friction_update,
                          inner_loop=inner_loop, nthread=nthread)
        if render_mode is not None:
            raise ConfigError(f"render_mode: the vector env does not render (got {render_mode!r}); render one row "
                              "with gymnasium.make('FTI/SurfaceTracking-v0', render_mode='rgb_array') and its seed")
        self.task = SurfaceTask(num_envs, scenario, x_dc_scale_m, smooth_weight, termination_penalty,
                                gravity_compensation, friction_update, inner_loop,
                                as_int("nthread", nthread, low=1))
        self.num_envs = self.task.num_envs
        self.single_action_space = spaces.Box(-1.0, 1.0, shape=(3,), dtype=np.float32)
        self.single_observation_space = spaces.Box(OBS_LOW, OBS_HIGH, dtype=np.float32)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.render_mode = None
        self._all = np.arange(self.num_envs, dtype=np.int64)
        self._autoreset = np.zeros(self.num_envs, bool)
        self._started = False

    def reset(self, *, seed=None, options=None):
        n = self.num_envs
        seeds = sub_env_seeds(seed, n)
        options = _check_options(options, ["scenario", "reset_mask"])
        mask = np.ones(n, bool)
        if "reset_mask" in options:
            mask = np.asarray(options["reset_mask"])
            if mask.shape != (n,) or mask.dtype != np.bool_ or not mask.any():
                raise ConfigError(f"options.reset_mask: expected a bool array of shape ({n},) with a True, "
                                  f"got {options['reset_mask']!r}")
        if "scenario" in options:
            self.task.set_sources(options["scenario"])
        ids = np.flatnonzero(mask)
        self._reset_ids(ids, [seeds[i] for i in ids])
        self._autoreset[ids] = False
        self._started = True
        return self.task.obs.copy(), self._infos(ids, None)

    def _reset_ids(self, ids, seeds) -> None:
        task = self.task
        rngs = []
        for i, s in zip(ids, seeds):
            if s is not None or task.rngs[i] is None:
                task.rngs[i], task.seeds[i] = seeding.np_random(None if s is None else int(s))
            rngs.append(task.rngs[i])
        task.reset_rows(np.asarray(ids, dtype=np.int64), rngs)

    def step(self, actions):
        if not self._started:
            raise RuntimeError("step() called before reset(); call reset() first")
        a = check_action_array("actions", actions, (self.num_envs, 3))
        n = self.num_envs
        resetting = np.flatnonzero(self._autoreset)
        ids = np.flatnonzero(~self._autoreset)
        if len(resetting):
            self._reset_ids(resetting, [None] * len(resetting))
        rewards = np.zeros(n)
        terminated, truncated = np.zeros(n, bool), np.zeros(n, bool)
        out = None
        if len(ids):
            out = self.task.step_rows(ids, a[ids])
            rewards[ids], terminated[ids], truncated[ids] = out["reward"], out["terminated"], out["truncated"]
        self._autoreset = terminated | truncated
        return self.task.obs.copy(), rewards, terminated, truncated, self._infos(ids, out)

    def _infos(self, ids, out) -> dict:
        n = self.num_envs
        vals = self.task.info_arrays(slice(None))
        mask = np.zeros(n, bool)
        mask[ids] = True
        info: dict[str, Any] = {}
        for key, v in vals.items():
            info[key], info["_" + key] = v, mask.copy()
        for key in ("reward_force", "reward_smooth", "reward_terminal", "action_clipped"):
            arr = np.zeros(n, bool if key == "action_clipped" else float)
            if out is not None:
                arr[ids] = out[key]
            info[key], info["_" + key] = arr, mask.copy()
        if out is not None and out["terminated"].any():
            reasons = np.full(n, None, dtype=object)
            reasons[ids] = out["termination_reason"]
            term = np.zeros(n, bool)
            term[ids] = out["terminated"]
            info["termination_reason"], info["_termination_reason"] = reasons, term
        return info

    @property
    def np_random(self) -> tuple:
        return tuple(self.task.rngs)

    @property
    def np_random_seed(self) -> tuple:
        return tuple(self.task.seeds)

    def close_extras(self, **kwargs) -> None:
        pass
