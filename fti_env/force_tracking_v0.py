"""``FTI/ForceTracking-v0``: a 7-DoF arm presses on a wall while moving along it.

## Description

The arm's tool tip starts on (or just in front of) a wall whose location x_e(s),
shape and stiffness k_e(t) the controller does not know, and moves 0.4 m up
along it while a force-tracking law, acting through the action, must hold the
contact force at f_d(t). The inner motion loop (:mod:`fti_env.arm`) makes the
tool track the compliant trajectory X_c; the action chooses X_c along the
normal: ``x_c = x_d - x_dc``, the paper's position-based impedance structure
(Lee & Buss 2008, Fig. 3). All of the scenario (wall, f_d, motion, rates,
sensor) is data, see :mod:`fti_env.scenario`.

## Action Space

``Box(-1, 1, (1,), float32)``, applied once per control period (500 Hz by default).

| idx | action | scaling | unit |
|-----|--------|---------|------|
| 0 | compliant offset x_dc along the wall normal | ``x_dc = a * x_dc_scale_m`` (default 0.2 m) | m |

Out-of-range actions are clipped to [-1, 1] (``info["action_clipped"]``); an
action that is not real finite numbers of shape (1,) (NaN, inf, bool, complex,
strings) raises ``ValueError``; ``step`` before ``reset`` or after the episode
ended (terminated or truncated) raises ``RuntimeError``.

## Observation Space

``Box(low, high, (11,), float32)``; the table, each field's bounds and what
bounds it are in :mod:`fti_env.observation` (f, f_d, e_f, de_f/dt, tool
position and velocity along the normal and along the wall, x_d, x_dc, phase).
The bounds are the same for every scenario: the tool tip within the arm's
reach, its speed under the joint speed limit, x_d, x_dc and the phase by
validation and clipping; f and e_f at 1e4 N and de_f/dt at 3e9 N/s are
clipped (the episode ends at the first force above ``safety_force_n``).
Never NaN: a step whose state is not finite ends
the episode with ``termination_reason = "diverged"`` and the last finite
observation.

## Rewards

Per control step, ``reward = reward_force + reward_smooth + reward_terminal``:

- ``reward_force = -min(|f_d - f_true| / f_d, 2)``: relative force error, true force;
- ``reward_smooth = -smooth_weight * (a_t - a_{t-1})^2``;
- ``reward_terminal = -termination_penalty`` on the step that terminates, else 0.

Each term is in ``info``.

## Starting State

Tool tip at ``(x_e(0) - gap, 0, z_start)`` (gap 0 for ``just_contact``), the tool
axis along +x, at rest; joint angles from IK. No random noise: randomness comes
only from scenario families and the sensor model, both drawn from ``np_random``.

## Episode End

- truncation when t reaches the scenario's ``duration_s`` (episode length is
  scenario data, so the env truncates itself rather than relying on a
  registration ``TimeLimit``);
- termination, with ``info["termination_reason"]``: ``diverged`` (a non-finite
  state, which MuJoCo answers by resetting the data, time included, or a joint speed above 50 rad/s),
  ``safety_limit`` (true force above the
  scenario's ``safety_force_n``), ``contact_lost`` (no contact for longer than
  ``contact_loss_limit_s`` after first contact), ``joint_limit`` (a joint within
  1e-3 rad of its range).

## Rendering

``render_mode``: ``"rgb_array"`` (an RGB frame from the ``side`` camera,
``width`` x ``height``), ``"depth_array"`` (the depth from that camera in
metres, float32, through ``mujoco.Renderer``), or ``"human"`` (MuJoCo's
viewer, ``mujoco.viewer.launch_passive``, synced at every ``reset`` and
``step`` and paced to real time; ``render()`` then returns None). ``human``
needs a display: without one (neither ``DISPLAY`` nor ``WAYLAND_DISPLAY``
set, on Linux) the constructor raises ``RuntimeError`` saying so.
``metadata["render_fps"]`` is the scenario's control rate (one frame per
``step``), so ``gymnasium.wrappers.RecordVideo`` plays in real time.

## Arguments

``gymnasium.make("FTI/ForceTracking-v0", scenario="paper/fig6", x_dc_scale_m=0.2,
de_f_cutoff_hz=50.0, smooth_weight=1.0, termination_penalty=100.0,
render_mode=None, width=640, height=480, inner_loop=None)``;
``reset(options={"scenario": ...})`` swaps the scenario for one episode.
``inner_loop`` sets the arm's inner-loop gains (a mapping of
:class:`fti_env.arm.InnerLoopGains` fields; the defaults when ``None``), also
``env.set_inner_loop_gains(...)`` between episodes. ``copy.deepcopy`` of a
running env continues identically.

## Version History

- v0, declarations only, not a new version: the observation Box's bounds are finite (they were +-inf),
  ``render_fps`` is the control rate (it was 50 at 500 Hz), and ``human`` and ``depth_array`` rendering.
  No number the env produces changed: every observation it returned on the shipped suites already lay
  inside the new bounds, the clip of f, e_f and de_f/dt changes no value there, and reward, dynamics and
  termination are untouched, so results and trained policies stay valid. A new version is for a change
  of what the env computes (Gymnasium's rule); v0 is the benchmark's scored env, and a new id for a
  change of what it declares would split its results for nothing.
- v0, benchmark v2 revision (the suites' version bumped with it): the wall is refreshed before every
  physics substep, so the applied and the reported force agree at stiffness switches and profile
  kinks; the step profile is a ramp; stricter action checks; ``inner_loop`` gains argument.
- v0: first release.
"""

from __future__ import annotations

import copy
import math
import os
import sys
import time
from dataclasses import dataclass
from typing import Any

import gymnasium as gym
import mujoco
import numpy as np
from gymnasium import spaces
from gymnasium.utils import EzPickle

from fti_env import observation as obs_layout
from fti_env import sample_kernel
from fti_env.arm import N_JOINTS, InnerLoop, InnerLoopGains, load_model, solve_start_pose
from fti_env.force_sensor import ForceSensor, lowpass_alpha
from fti_env.motion import on_grid as motion_on_grid
from fti_env.scenario import Scenario
from fti_env.scenario_catalog import load_scenario
from fti_env.scenario_family import ScenarioFamily
from fti_env.validation import ConfigError, as_int, non_negative, positive
from fti_env.wall import PhysicalWall, WallState

MAX_JOINT_SPEED_RAD_S = 50.0

# the observation's fields in the order _observation writes them, as one tuple (the layout's one
# home is fti_env.observation: a change of its order must show here)
_OBS_WRITE_ORDER = ("f_n", "f_d_n", "e_f_n", "de_f_dt_n_per_s", "x_m", "xdot_m_per_s", "s_m", "sdot_m_per_s",
                    "x_d_m", "x_dc_m", "phase")
if _OBS_WRITE_ORDER != obs_layout.FIELDS:
    raise ImportError(f"fti_env.observation.FIELDS is {obs_layout.FIELDS}; ForceTrackingEnv._observation writes "
                      f"{_OBS_WRITE_ORDER}: update it")
_sample_kernel = sample_kernel.sample


def display_available() -> bool:
    """Whether a window can be opened for ``render_mode="human"``: on Linux and the BSDs, an X11 or
    Wayland display named in the environment; elsewhere (macOS, Windows) the desktop is assumed."""
    if sys.platform.startswith(("linux", "freebsd", "openbsd", "netbsd")):
        return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))
    return True


def _speed2_below_limit(s: float, qvel: np.ndarray) -> bool:
    """``np.dot(qvel, qvel) < MAX_JOINT_SPEED_RAD_S**2``, the same decision, mostly without the BLAS call.
    ``s`` is the plain left-to-right sum of the 7 squares (the sample kernel's): any rounded sum of them
    (this one, BLAS's) is within 8 u s of the exact one (u = 2^-53; 2.2e-12 at the limit 2500), so where
    the plain sum is more than 1e-9 from the limit both decide alike; nearer, or not finite, np.dot decides."""
    if abs(s - _SPEED2_LIMIT) > 1e-9:
        return s < _SPEED2_LIMIT
    return bool(np.dot(qvel, qvel) < _SPEED2_LIMIT)


_SPEED2_LIMIT = MAX_JOINT_SPEED_RAD_S**2


@dataclass(slots=True)
class Sample:
    """What one control instant measured (after the physics of a step, or at reset)."""

    f_true_n: float = 0.0
    f_measured_n: float = 0.0
    f_d_n: float = 0.0
    diverged: bool = False


class ForceTrackingEnv(gym.Env, EzPickle):
    """See the module docstring. ``step`` runs the stages of dm_control's ``Task``:
    :meth:`_before_step` (action to the inner loop's command), :meth:`_physics` (the substeps),
    :meth:`_after_step` (time, wall state, force, sensor, force error), :meth:`_observation`,
    :meth:`_reward` and :meth:`_termination`."""

    metadata = {"render_modes": ["human", "rgb_array", "depth_array"], "render_fps": 500}

    def __init__(self, scenario: Any = "paper/fig6", x_dc_scale_m: float = 0.2, de_f_cutoff_hz: float = 50.0,
                 smooth_weight: float = 1.0, termination_penalty: float = 100.0,
                 render_mode: str | None = None, width: int = 640, height: int = 480, inner_loop: Any = None):
        EzPickle.__init__(self, scenario, x_dc_scale_m, de_f_cutoff_hz, smooth_weight, termination_penalty,
                          render_mode, width, height, inner_loop)
        self.source = load_scenario(scenario)
        gains = InnerLoopGains.from_config(inner_loop)
        self.x_dc_scale_m = positive("x_dc_scale_m", x_dc_scale_m)
        self.de_f_cutoff_hz = positive("de_f_cutoff_hz", de_f_cutoff_hz)
        self.smooth_weight = non_negative("smooth_weight", smooth_weight)
        self.termination_penalty = non_negative("termination_penalty", termination_penalty)
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ConfigError(f"render_mode: {render_mode!r} is not one of {[None, *self.metadata['render_modes']]}")
        if render_mode == "human" and not display_available():
            raise RuntimeError("render_mode='human' needs a display for MuJoCo's viewer, and no display was found "
                               "(neither DISPLAY nor WAYLAND_DISPLAY is set); use render_mode='rgb_array' or "
                               "'depth_array' for off-screen frames")
        self.render_mode = render_mode
        width, height = as_int("width", width, low=16), as_int("height", height, low=16)

        self.model = load_model()
        self.data = mujoco.MjData(self.model)
        self.model.vis.global_.offwidth = max(self.model.vis.global_.offwidth, int(width))
        self.model.vis.global_.offheight = max(self.model.vis.global_.offheight, int(height))
        self.inner = InnerLoop(self.model, gains)
        self._site = self.model.site("tool_tip").id
        self.wall = PhysicalWall(self.model)
        self._start_pose_cache: dict[tuple[float, float], np.ndarray] = {}
        self._kout = np.zeros(sample_kernel.N_OUT)  # the sample kernel's output: speed^2, x, z, xdot, zdot
        self._xdot = self._zdot = 0.0  # the tool's velocity along x and z at the last sample (used if finite)
        self._p_c = np.zeros(3)
        self._v_ff = np.zeros(3)
        self._obs_values = (0.0,) * obs_layout.SIZE  # the last finite observation's fields
        self._sample = Sample()  # the last sample, refilled in place each step
        self._ws = WallState(0.0, 0.0, 0.0, 0.0, 0.0)  # the wall state at the last sample, refilled in place
        self._bind_views()

        self.action_space = spaces.Box(-1.0, 1.0, shape=(1,), dtype=np.float32)
        self._obs_low, self._obs_high = obs_layout.bounds(self.x_dc_scale_m)
        self.observation_space = spaces.Box(self._obs_low, self._obs_high, dtype=np.float32)
        # the bounds of the fields the physics does not bound (f, e_f, de_f/dt), clipped in _observation
        self._clip_bounds = obs_layout.clipped_bounds()
        self.scenario: Scenario = self.source if isinstance(self.source, Scenario) else self.source.sample(
            np.random.default_rng(0))
        self._set_render_fps()
        self._renderer = None
        self._viewer = None  # render_mode "human": MuJoCo's passive viewer, opened at the first frame
        self._next_frame_s = 0.0  # the wall-clock time the next human frame is due (real-time pacing)
        self._width, self._height = int(width), int(height)
        self._episode_end: str | None = "not started"  # why step() must wait for reset(), or None

    def __deepcopy__(self, memo):
        """A faithful copy of a running env (MuJoCo state, wall, sensor, filters, RNG); the renderer
        is not copied (the copy makes its own on the first render)."""
        new = type(self).__new__(type(self))
        memo[id(self)] = new
        for key, value in self.__dict__.items():
            if key not in self._VIEWS:
                setattr(new, key, None if key in ("_renderer", "_viewer") else copy.deepcopy(value, memo))
        new._bind_views()
        return new

    # views of self.data's arrays and the addresses of arrays (a copy would point at the original's)
    _VIEWS = ("_xpos", "_qvel", "_ctrl", "_ktable")

    def _bind_views(self) -> None:
        self._xpos = self.data.site_xpos[self._site]
        self._qvel = self.data.qvel
        self._ctrl = self.data.ctrl[:N_JOINTS]
        self._ktable = sample_kernel.make_table(self.model, self.data, self._site, self._kout)
    # ------------------------------------------------------------------ helpers
    @property
    def dt(self) -> float:
        """Control period (s)."""
        return self.scenario.control_period_s

    def _set_render_fps(self) -> None:
        """``metadata["render_fps"]``: the scenario's control rate, one frame per step."""
        self.metadata = {**type(self).metadata, "render_fps": int(round(self.scenario.control_hz))}

    def set_inner_loop_gains(self, gains: Any) -> None:
        """Change the inner loop's gains (:class:`fti_env.arm.InnerLoopGains` or a mapping of its
        fields); they hold until changed again (e.g. a domain-randomisation draw before each reset)."""
        self.inner.set_gains(InnerLoopGains.from_config(gains))

    def _start_pose(self, x: float, z: float) -> np.ndarray:
        key = (round(x, 9), round(z, 9))
        if key not in self._start_pose_cache:
            self._start_pose_cache[key] = solve_start_pose(self.model, np.array([x, 0.0, z]))
        return self._start_pose_cache[key]

    def _read_sample(self) -> tuple[float, float, float, float, float]:
        """(joint speed^2, tool x, tool z, xdot, zdot) at the current state (:mod:`fti_env.sample_kernel`)."""
        _sample_kernel(self._ktable)
        return self._kout.tolist()

    def _measure(self, f_d: float, x_m: float, z_m: float) -> Sample:
        """The wall state, the true and the measured force at the current state and time, the tool at
        (x_m, z_m). The wall is first refreshed there, so the force reported is the one the physics
        applies from this sample on."""
        ws = self.wall.state_at(self._ws, x_m, z_m, self._t)
        if not (self._wall_static and self._k):  # a static wall keeps what reset set
            self.wall.update(self.data, self._t, ws.s_m)
        f_true = self.wall.force_n(self.data, ws)
        smp = self._sample
        smp.f_true_n, smp.f_d_n, smp.diverged = f_true, f_d, False
        smp.f_measured_n = f_true if self._sensor.ideal else self._sensor.measure(f_true, self.np_random)
        return smp

    # ------------------------------------------------------------------ API
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        if options is not None:
            if not isinstance(options, dict) or set(options) - {"scenario"}:
                raise ConfigError(f"options: allowed keys are ['scenario'], got {options!r}")
        spec = (options or {}).get("scenario")
        src = self.source if spec is None else load_scenario(spec)
        self.scenario = src.sample(self.np_random) if isinstance(src, ScenarioFamily) else src
        sc = self.scenario
        self.inner.gains.check_rate(sc.control_period_s)
        m, d = self.model, self.data
        m.opt.timestep = 1.0 / sc.physics_hz
        mujoco.mj_resetData(m, d)
        z0 = sc.motion.z_start_m
        x0 = sc.wall.surface_m(0.0) - sc.gap_m
        q0 = self._start_pose(x0, z0)
        d.qpos[:N_JOINTS] = q0
        self.inner.q_posture = q0.copy()
        self.wall.enable(sc.wall, z0)
        self._sensor = ForceSensor(sc.sensor, sc.control_period_s)
        self._de_alpha = lowpass_alpha(self.de_f_cutoff_hz, sc.control_period_s)
        self._t = 0.0
        self._k = 0
        self._last_action = 0.0
        self._x_dc = 0.0
        self._had_contact = False
        self._no_contact_s = 0.0
        self._episode_end = None
        self._t_tol = 0.5 / sc.physics_hz
        self._motion_s, self._motion_v = motion_on_grid(sc.motion, sc.control_period_s, sc.n_control_steps)
        # the scenario's derived numbers, read every step
        self._period_s, self._n_steps, self._substeps = sc.control_period_s, sc.n_control_steps, sc.substeps
        self._z_start_m, self._x_d_m, self._f_d = sc.motion.z_start_m, sc.x_d_m, sc.force
        self._duration_s = sc.duration_s
        self._safety_force_n, self._contact_loss_limit_s = sc.safety_force_n, sc.contact_loss_limit_s
        # the wall's per-substep refresh (_physics) changes nothing on a flat wall of constant k_e
        self._wall_static = sc.wall.profile.kind == "flat" and not sc.wall.stiffness.switch_times_s
        mujoco.mj_forward(m, d)
        mujoco.mj_step1(m, d)
        _, x, z, self._xdot, self._zdot = self._read_sample()
        smp = self._sample = self._measure(sc.force(0.0), x, z)
        self._e_f = smp.f_d_n - smp.f_measured_n
        self._de_f = 0.0
        self._set_render_fps()
        obs = self._observation()
        if self.render_mode == "human":
            self.render()
        return obs, self._info(smp, 0.0, 0.0, 0.0, False)

    def step(self, action):
        a_raw = self._check_action(action)
        a = self._before_step(a_raw)
        self._physics()
        smp = self._sample = self._after_step()
        obs = self._observation()
        reason = self._termination(smp)
        terminated = reason is not None
        truncated = (not terminated) and self._k >= self._n_steps
        if terminated or truncated:
            self._episode_end = (f"terminated ({reason})" if terminated else
                                 f"truncated at duration_s = {self.scenario.duration_s:g} s")
        r_force, r_smooth, r_term = self._reward(smp, a, terminated)
        self._last_action = a
        info = self._info(smp, r_force, r_smooth, r_term, a != a_raw)
        if terminated:
            info["termination_reason"] = reason
        if self.render_mode == "human":
            self.render()
        return obs, r_force + r_smooth + r_term, terminated, truncated, info

    # ------------------------------------------------------------------ stages
    def _check_action(self, action) -> float:
        """The action as a float: real finite numbers (no bool, complex or string) of shape (1,);
        and only inside an episode."""
        if self._episode_end is not None:
            if self._episode_end == "not started":
                raise RuntimeError("step() called before reset(); call reset() first")
            raise RuntimeError(f"step() called after the episode ended ({self._episode_end}); call reset() first")
        a = np.asarray(action)
        if a.dtype.kind not in "fiu":
            raise ValueError(f"action: expected real numbers (float or int), got {action!r} of dtype {a.dtype}")
        if a.shape != (1,):
            raise ValueError(f"action: expected shape (1,), got {a.shape}")
        a_raw = float(a.item())
        if not math.isfinite(a_raw):
            raise ValueError(f"action: must be finite, got {a_raw}")
        return a_raw

    def _before_step(self, a_raw: float) -> float:
        """Clip the action, set x_c = x_d - x_dc and the inner loop's torques; the wall for the physics."""
        a = min(1.0, max(-1.0, a_raw))
        k = self._k
        x_dc = self._x_dc = a * self.x_dc_scale_m
        p_c = self._p_c
        p_c[0] = self._x_d_m - x_dc
        p_c[2] = self._z_start_m + self._motion_s[k]  # sc.motion(t_k), tabulated
        self._v_ff[2] = self._motion_v[k]
        self.inner.torques(self.data, p_c, self._v_ff, self._ctrl)
        return a

    def _physics(self) -> None:
        """The control period's physics substeps, torques held. Before each substep the wall is
        refreshed at the substep's time and the tool's height (k_e(t) and the surface's tangent there;
        the first substep's was set at the last sample), so the force the physics applies follows the
        true profile and stiffness schedule to the precision of one substep. Positions and
        velocities are current after."""
        m, d, n = self.model, self.data, self._substeps
        if self._wall_static:  # a flat wall of constant k_e: every refresh would write the same values
            mujoco.mj_step2(m, d)
            if n > 1:
                mujoco.mj_step(m, d, n - 1)
            mujoco.mj_step1(m, d)
            return
        t0, h = self._t, 1.0 / self.scenario.physics_hz
        wall, tip_pos = self.wall, self._xpos
        for i in range(n):
            if i:
                wall.update(d, t0 + i * h, wall.s_m(tip_pos[2]))
            mujoco.mj_step2(m, d)
            mujoco.mj_step1(m, d)

    def _after_step(self) -> Sample:
        """Advance the clock; unless the state diverged, measure the force and update e_f and de_f/dt."""
        period = self._period_s
        k = self._k = self._k + 1
        t = self._t = k * period
        f_d = self._f_d(t)
        speed2, x, z, self._xdot, self._zdot = self._read_sample()
        # MuJoCo resets the state itself (time back to 0) when it meets NaN/inf: check both
        if not _speed2_below_limit(speed2, self._qvel) or self.data.time < t - self._t_tol:
            smp = self._sample
            smp.f_true_n, smp.f_measured_n, smp.f_d_n, smp.diverged = 0.0, 0.0, f_d, True
            return smp
        smp = self._measure(f_d, x, z)
        e_f = f_d - smp.f_measured_n
        self._de_f += self._de_alpha * ((e_f - self._e_f) / period - self._de_f)
        self._e_f = e_f
        return smp

    def _observation(self) -> np.ndarray:
        """The observation (:mod:`fti_env.observation`), f, e_f and de_f/dt clipped to their bounds (the
        other fields lie inside theirs by the physics and validation); after a divergence, the last finite one."""
        smp = self._sample
        if not smp.diverged:
            ws = self._ws  # the tool's x and s at this sample; its velocity read with them (ds/dt = dz/dt)
            f_lo, f_hi, e_lo, e_hi, de_lo, de_hi = self._clip_bounds
            self._obs_values = (min(f_hi, max(f_lo, smp.f_measured_n)), smp.f_d_n,  # _OBS_WRITE_ORDER
                                min(e_hi, max(e_lo, self._e_f)), min(de_hi, max(de_lo, self._de_f)), ws.x_m,
                                self._xdot, ws.s_m, self._zdot, self._x_d_m, self._x_dc,
                                min(1.0, self._t / self._duration_s))
        return np.array(self._obs_values, np.float32)  # a new array each step, from the last finite values

    def _termination(self, smp: Sample) -> str | None:
        """The termination reason, or None; tracks contact for ``contact_lost``."""
        if smp.diverged:
            return "diverged"
        f = smp.f_true_n
        if f > self._safety_force_n:
            return "safety_limit"
        if f > 0.0:
            self._had_contact = True
            self._no_contact_s = 0.0
        elif self._had_contact:
            self._no_contact_s += self._period_s
            if self._no_contact_s > self._contact_loss_limit_s:
                return "contact_lost"
        if self.data.nl > 0:  # a joint within its margin of a limit (the MJCF's joint margin, 1e-3 rad)
            return "joint_limit"
        return None

    def _reward(self, smp: Sample, a: float, terminated: bool) -> tuple[float, float, float]:
        """(reward_force, reward_smooth, reward_terminal), see the module docstring."""
        r_force = -min(abs(smp.f_d_n - smp.f_true_n) / smp.f_d_n, 2.0)
        r_smooth = -self.smooth_weight * (a - self._last_action) ** 2
        r_term = -self.termination_penalty if terminated else 0.0
        return r_force, r_smooth, r_term

    def _info(self, smp: Sample, r_force, r_smooth, r_term, clipped) -> dict:
        ws: WallState = self._ws
        x_d = self._x_d_m
        return {
            "t_s": self._t, "f_true_n": smp.f_true_n, "f_measured_n": smp.f_measured_n, "f_d_n": smp.f_d_n,
            "k_e_n_per_m": ws.k_e_n_per_m, "x_e_m": ws.x_e_m, "penetration_m": ws.penetration_m,
            "x_m": ws.x_m, "s_m": ws.s_m, "x_c_m": x_d - self._x_dc, "x_dc_m": self._x_dc,
            "reward_force": r_force, "reward_smooth": r_smooth, "reward_terminal": r_term,
            "action_clipped": clipped,
        }

    def render(self):
        if self.render_mode is None:
            gym.logger.warn("render() called without render_mode; make the env with render_mode='rgb_array'")
            return None
        if self.render_mode == "human":
            self._render_human()
            return None
        if self.render_mode == "depth_array":
            if self._renderer is None:
                self._renderer = mujoco.Renderer(self.model, height=self._height, width=self._width)
                self._renderer.enable_depth_rendering()
            self._renderer.update_scene(self.data, camera="side")
            return self._renderer.render()  # (height, width) float32, metres from the camera
        if self._renderer is None:
            from gymnasium.envs.mujoco.mujoco_rendering import MujocoRenderer

            self._renderer = MujocoRenderer(self.model, self.data, width=self._width, height=self._height,
                                            camera_name="side")
        return self._renderer.render(self.render_mode)

    def _render_human(self) -> None:
        """Show the current state in MuJoCo's passive viewer (opened at the first call, from the ``side``
        camera), one frame per control period of wall-clock time."""
        if self._viewer is None:
            import mujoco.viewer

            self._viewer = mujoco.viewer.launch_passive(self.model, self.data)
            self._viewer.cam.type = mujoco.mjtCamera.mjCAMERA_FIXED
            self._viewer.cam.fixedcamid = self.model.camera("side").id
            self._next_frame_s = time.perf_counter()
        if not self._viewer.is_running():  # the user closed the window: stop showing, keep stepping
            return
        self._viewer.sync()
        self._next_frame_s += self.dt
        wait = self._next_frame_s - time.perf_counter()
        if wait > 0:
            time.sleep(wait)
        else:  # behind real time: do not try to catch up
            self._next_frame_s = time.perf_counter()

    def close(self):
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
        if self._viewer is not None:
            self._viewer.close()
            self._viewer = None
