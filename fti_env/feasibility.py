"""Physical feasibility of a scenario: reject, before any run, what no controller could survive
or what the simulator cannot integrate faithfully.

:func:`check_feasible` is the one validator; :meth:`fti_env.scenario.Scenario.from_config`
calls it, so every preset, suite entry and family draw passes through it. Each
error names the field, its value and the bound. The rules:

1. **Wall stiffness against the physics rate.** Between control steps the tool
   presses on the spring wall with joint torques held constant, so the contact is
   a spring on the arm. Linearised, ``M q'' = -k_e j^T j q`` with ``j`` the tool
   Jacobian's row along the spring's direction ``g = (1, 0, -x_e'(s))``. The
   stiffness has rank one, so its only non-zero mode has
   ``omega^2 = k_e j M^-1 j^T = k_e / m_eff``, where ``m_eff = 1 / (j M^-1 j^T)`` is
   the arm's effective mass at the tool along ``g`` (all joints free, armature
   included). MuJoCo's Euler and implicitfast integrators take that spring
   explicitly, semi-implicit in time: ``v+ = v - h omega^2 x``, ``x+ = x + h v+``
   (the joints' damping is implicit and only widens the bound, by ``2 h c / m``).
   The step matrix ``[[1 - h^2 omega^2, h], [-h omega^2, 1]]`` has determinant 1
   and trace ``2 - h^2 omega^2``, so its eigenvalues stay on the unit circle iff
   ``|2 - h^2 omega^2| < 2``, i.e. ``omega h < 2``: the stability limit
   ``k_e < 4 m_eff / h^2`` (:func:`stability_limit_n_per_m`). Inside it the discrete
   oscillation has frequency ``(2 / h) asin(omega h / 2)`` and its invariant
   ``x^2 (1 - (omega h / 2)^2) + v^2 / omega^2`` magnifies the force swing by
   ``1 / sqrt(1 - (omega h / 2)^2)``, without bound at the limit.
   ``tests/test_scenario_validation.py`` checks the limit on the arm itself: at
   0.99 of it a press stays bounded, at 1.01 it diverges. A stable but distorted
   contact is still not the paper's wall, so the rule keeps ``omega h <= 1/2``
   (:data:`OMEGA_H_MAX`): the force swing within 3.3 % and the frequency within
   1.1 % of the continuous wall's, at least 4 pi = 12.6 physics steps per period
   of the contact mode; that is ``k_e <= m_eff / (16 h^2)`` less a factor
   ``1 + x_e'^2`` for a sloped surface. ``m_eff`` is the smallest over the
   workspace (:data:`WORKSPACE_X_M` x :data:`WORKSPACE_Z_M`, start poses from the
   arm's IK) and over the surface directions the profile allows: 4.4 kg on a flat
   wall (4.8 kg at the paper's start pose), so the bound is 4.4e6 N/m at 2 kHz and
   4.4e8 N/m at 20 kHz.

   **And against the control rate.** The inner loop recomputes its torques once per
   control period ``T`` and holds them, so its velocity feedback reaches the contact
   mode through a zero-order hold: lagging it by ``omega T / 2``, it damps the mode in
   proportion to ``cos(omega T / 2)`` and stops damping at ``omega T = pi``. On the
   arm (``tests/test_scenario_validation.py``, fig6 at 20 kHz physics, where the
   integrator is exact enough) a 50 N press holds to 1e-6 N at ``omega T = 2``, to
   5e-3 N at 2.5, and swings by 0.5 N at 2.8 and by 3 N at 3 (std over 0.1 s); the rule keeps
   ``omega T <= 2`` (:data:`OMEGA_T_MAX`, ``cos(1) = 0.54`` of the damping left):
   ``k_e <= m_eff (2 control_hz)^2``, 4.4e6 N/m at the default 500 Hz whatever the
   physics rate. At the defaults (2 kHz, 500 Hz, T = 4 h) both halves give the same
   bound. Both are derived for the spring wall and applied to the ``mujoco`` wall too,
   where they are conservative: its contact is solved implicitly and critically damped
   (a 50 N press on fig6 at the 2 kHz bound holds to 1e-13 N). Issue 11 measured k_e = 1e7 N/m at 2 kHz with a force swing ten times that
   at 20 kHz (both rejected here); its 1e8 N/m at 20 kHz did not trip the safety limit
   but a plain press there swings by about 10 N.
2. **f_d below the safety limit and within the arm's strength**: ``max_t f_d(t) <
   safety_force_n`` (a controller that tracks f_d exactly would otherwise end the
   episode) and ``max_t f_d(t) <=`` the force the motors can press along the normal
   at rest at every pose of the workspace (:func:`max_press_force_n`: the torque
   limits less gravity, through ``J_x^T``; about 277 N, the wrist's 40 N m binding).
3. **A stiffness switch at fixed penetration scales the force by the ratio at
   once**: ``k_e[i+1] / k_e[i] * f_d(t_switch-) < safety_force_n``.
4. **f_d bandwidth against the control rate**: a sine f_d needs
   ``frequency_hz <= control_hz / 10`` (at least 10 control samples per period, the
   usual rule for sampled control; the Nyquist rate ``control_hz / 2`` is where the
   sampled f_d stops being a sine at all).
5. **Times inside the episode**: switch times of k_e and f_d strictly inside
   ``(0, duration_s)`` and at least one control period apart (the controller sees
   f_d once per period: closer switches are never seen apart, and thousands of them
   only cost time), a ramp's ``start_s`` and ``end_s`` within ``[0, duration_s]``.
6. **Episode size**: ``duration_s <= MAX_DURATION_S`` (60 s: six times the
   paper's 10 s runs; an episode's trace grows with its length, and a run of 1e9 s
   never ends) and ``physics_hz <= MAX_PHYSICS_HZ`` (100 kHz: 6e6 MuJoCo steps
   per 60 s episode, about 20 s of compute; 50 times the default).
7. **The wall inside the workspace**: over the motion (``s`` in
   ``[0, motion.length_m]``) the surface ``x_e -+ max |delta(s)|``
   (``profile.max_abs_offset_m``), the start ``x_e(0) - gap_m`` and the pressed
   position ``x_e + max |delta| + max f_d / min k_e`` stay inside
   :data:`WORKSPACE_X_M`, where the arm reaches with the tool along the normal (the
   profile's own size bounds are in :mod:`fti_env.wall_profile`).
8. **A wall the arm can follow.** The surface moves along the normal at
   ``v_n = |x_e'(s)| ds/dt``; the arm's inner loop is a first-order position loop
   of gain ``K_x`` (:class:`fti_env.arm.InnerLoop`), so a command that follows the
   surface as the tool reaches it lags by ``v_n / K_x`` and presses
   ``k_e v_n / K_x`` harder: ``max k_e * max |x_e'| * max ds/dt / K_x + max f_d <
   safety_force_n``, ``max |x_e'|`` from ``profile.max_abs_slope()`` (a step is a ramp
   of finite slope, :mod:`fti_env.wall_profile`). The motion itself stays within
   :data:`MAX_TOOL_SPEED_M_S` (1 m/s, five times the shipped families' 0.21 m/s) and
   :data:`MAX_TOOL_ACCELERATION_M_S2` (10 m/s^2: the tool's 3-12 kg effective mass
   then costs at most about 120 N of inertia, under half the arm's press budget);
   a teleport (``end_s - start_s`` near 0) never passes.
9. **A sensor error below the safety limit**: ``|bias_n|``, ``noise_std_n`` and
   ``resolution_n`` each below ``safety_force_n``; a ``resolution_n`` of 0 (none) or
   at least :data:`MIN_RESOLUTION_N` (1e-6 N: a finer quantum is no quantisation, and
   f / 5e-324 overflows).
"""

from __future__ import annotations

import functools
import math

import mujoco
import numpy as np

from fti_env.arm import InnerLoop, load_model, solve_start_pose
from fti_env.validation import ConfigError, exact

OMEGA_H_MAX = 0.5
#: stiffness switches closer together than this compound (the tuned laws take about 0.5 s to bring the
#: force back to f_d after a switch, docs/inner_loop.md): their ratios multiply in the switch rule
SWITCH_REACTION_S = 1.0
OMEGA_T_MAX = 2.0
MAX_DURATION_S = 60.0
MAX_PHYSICS_HZ = 100_000
SINE_SAMPLES_PER_PERIOD = 10
MAX_TOOL_SPEED_M_S = 1.0
MAX_TOOL_ACCELERATION_M_S2 = 10.0
MIN_RESOLUTION_N = 1e-6
WORKSPACE_X_M = (0.25, 0.6)
WORKSPACE_Z_M = (0.25, 0.75)
_GRID_X = np.linspace(*WORKSPACE_X_M, 8)
_GRID_Z = np.linspace(*WORKSPACE_Z_M, 6)


# ---------------------------------------------------------------------- physics of rule 1
def tool_inverse_mass(model: mujoco.MjModel, qpos: np.ndarray) -> np.ndarray:
    """``J_p M^-1 J_p^T`` (1/kg, 3x3, world frame) of the tool tip at joint angles ``qpos``:
    ``g^T A g`` is the inverse effective mass along a unit direction ``g``."""
    d = mujoco.MjData(model)
    d.qpos[: len(qpos)] = qpos
    mujoco.mj_forward(model, d)
    jac = np.zeros((3, model.nv))
    mujoco.mj_jacSite(model, d, jac, None, model.site("tool_tip").id)
    m_inv_jt = np.zeros((3, model.nv))
    mujoco.mj_solveM(model, d, m_inv_jt, jac)
    return jac @ m_inv_jt.T


def stability_limit_n_per_m(inverse_mass_per_kg: float, physics_hz: float) -> float:
    """The spring stiffness at which the semi-implicit step diverges: ``4 m_eff / h^2``."""
    return 4.0 * physics_hz**2 / inverse_mass_per_kg


def max_press_force_n(model: mujoco.MjModel, qpos: np.ndarray) -> float:
    """The largest force (N) the motors can press along +x at the tool, at rest at ``qpos``: the
    largest f with ``|tau_gravity + J_x^T f| <= tau_max`` joint by joint."""
    d = mujoco.MjData(model)
    d.qpos[: len(qpos)] = qpos
    mujoco.mj_forward(model, d)
    jac = np.zeros((3, model.nv))
    mujoco.mj_jacSite(model, d, jac, None, model.site("tool_tip").id)
    f_max = math.inf
    for act in range(model.nu):
        if model.actuator_trntype[act] != mujoco.mjtTrn.mjTRN_JOINT:
            continue
        dof = model.jnt_dofadr[model.actuator_trnid[act, 0]]
        lo, hi = model.actuator_ctrlrange[act]
        j, g = jac[0, dof], d.qfrc_bias[dof]
        if abs(j) > 1e-9:
            f_max = min(f_max, ((hi if j > 0 else lo) - g) / j)
    return f_max


@functools.lru_cache(maxsize=1)
def _workspace() -> tuple[np.ndarray, float]:
    """Over the IK start poses of the workspace grid: the (x, z) blocks of ``J_p M^-1 J_p^T``
    (n, 2, 2) and the smallest :func:`max_press_force_n`."""
    model = load_model()
    blocks, press = [], []
    for x in _GRID_X:
        for z in _GRID_Z:
            q = solve_start_pose(model, np.array([x, 0.0, z]))
            blocks.append(tool_inverse_mass(model, q)[np.ix_([0, 2], [0, 2])])
            press.append(max_press_force_n(model, q))
    return np.array(blocks), float(min(press))


def arm_press_limit_n() -> float:
    """The force the arm's motors can press along the normal at every pose of the workspace (N)."""
    return _workspace()[1]


def worst_inverse_mass_per_kg(max_abs_slope: float) -> float:
    """max over the workspace grid and over surface slopes in [-sigma, sigma] of ``g^T A g``,
    ``g = (1, -slope)`` unnormalised (the spring's gear, so its stiffness is ``k_e |g|^2``
    along the unit direction). ``g^T A g`` is convex in the slope: the ends are the worst."""
    a = _workspace()[0]
    s = max_abs_slope
    worst = [a[:, 0, 0] + s * s * a[:, 1, 1] + sign * 2.0 * s * a[:, 0, 1] for sign in (-1.0, 1.0)]
    return float(np.max(worst))


def stiffness_bound_n_per_m(physics_hz: float, max_abs_slope: float = 0.0) -> float:
    """The largest k_e rule 1 accepts against the physics rate: ``omega h <= OMEGA_H_MAX`` at the
    worst pose and direction."""
    return OMEGA_H_MAX**2 * physics_hz**2 / worst_inverse_mass_per_kg(max_abs_slope)


def control_stiffness_bound_n_per_m(control_hz: float, max_abs_slope: float = 0.0) -> float:
    """The largest k_e rule 1 accepts against the control rate: ``omega T <= OMEGA_T_MAX``."""
    return OMEGA_T_MAX**2 * control_hz**2 / worst_inverse_mass_per_kg(max_abs_slope)


@functools.lru_cache(maxsize=1)
def inner_loop_gain_per_s() -> float:
    """K_x of the arm's inner position loop (1/s)."""
    return float(InnerLoop(load_model()).k_x)


# ---------------------------------------------------------------------- rules shared with the surface task
def check_force_limits(f_max_n: float, safety_force_n: float) -> None:
    """Rule 2: the largest f_d below the safety limit and within what the arm can press (also the surface
    scenario's, :func:`fti_env.surface_scenario.check_surface_feasible`)."""
    if f_max_n >= safety_force_n:
        raise ConfigError(f"force: max f_d {exact(f_max_n)} N must be below safety_force_n = {exact(safety_force_n)} N")
    if f_max_n > arm_press_limit_n():
        raise ConfigError(f"force: max f_d {exact(f_max_n)} N exceeds {exact(arm_press_limit_n())} N, what the arm's "
                          f"motors can press at every pose of the workspace")


def check_sensor(sensor, safety_force_n: float) -> None:
    """Rule 9: the sensor's errors below the safety limit and its quantum at least MIN_RESOLUTION_N (or 0)."""
    for name in ("bias_n", "noise_std_n", "resolution_n"):
        value = abs(getattr(sensor, name))
        if value >= safety_force_n:
            raise ConfigError(f"sensor.{name}: |{exact(value)}| N must be below "
                              f"safety_force_n = {exact(safety_force_n)} N")
    if 0.0 < sensor.resolution_n < MIN_RESOLUTION_N:
        raise ConfigError(f"sensor.resolution_n: {exact(sensor.resolution_n)} N is below {exact(MIN_RESOLUTION_N)} N "
                          f"(use 0 for no quantisation)")


# ---------------------------------------------------------------------- the validator
def check_feasible(sc: "Scenario") -> None:
    """Raise :class:`ConfigError` for the first rule of the module docstring that ``sc`` breaks."""
    safety = sc.safety_force_n
    # 6. episode size first: the rest is cheap but meaningless for an absurd episode
    if sc.duration_s > MAX_DURATION_S:
        raise ConfigError(f"duration_s: {exact(sc.duration_s)} s exceeds the bound {exact(MAX_DURATION_S)} s")
    if sc.physics_hz > MAX_PHYSICS_HZ:
        raise ConfigError(f"physics_hz: {sc.physics_hz} exceeds the bound {MAX_PHYSICS_HZ}")

    # 5. times inside the episode; switches strictly inside it and one control period apart
    p = sc.force.params
    schedules = [("wall.stiffness.switch_times_s", sc.wall.stiffness.switch_times_s)]
    if sc.force.kind == "step":
        schedules.append(("force.switch_times_s", p["switch_times_s"]))
    for field, switches in schedules:
        for i, t in enumerate(switches):
            if not 0.0 < t < sc.duration_s:
                raise ConfigError(f"{field}[{i}]: {exact(t)} s is not strictly inside the episode "
                                  f"(0, duration_s = {exact(sc.duration_s)}) s")
            # relative tolerance: 5.002 - 5.0 is 0.0019999999999997797 in floats
            if i and (t - switches[i - 1]) * sc.control_hz < 1.0 - 1e-9:
                raise ConfigError(f"{field}[{i}]: {exact(t)} s is {exact(t - switches[i - 1])} s after "
                                  f"{field}[{i - 1}] = {exact(switches[i - 1])} s; switches must be at least one "
                                  f"control period (1 / control_hz = {exact(sc.control_period_s)} s) apart")
    if sc.force.kind == "ramp":
        for name in ("start_s", "end_s"):
            if not 0.0 <= p[name] <= sc.duration_s:
                raise ConfigError(f"force.{name}: {exact(p[name])} s is outside the episode "
                                  f"[0, duration_s = {exact(sc.duration_s)}] s")

    # 2. f_d below the safety limit and within the arm's strength
    f_max = sc.force.max_n()
    check_force_limits(f_max, safety)

    # 4. f_d bandwidth
    if sc.force.kind == "sine":
        f_hz = p["frequency_hz"]
        bound = sc.control_hz / SINE_SAMPLES_PER_PERIOD
        if f_hz > bound:
            raise ConfigError(f"force.frequency_hz: {exact(f_hz)} Hz exceeds control_hz / {SINE_SAMPLES_PER_PERIOD} = "
                              f"{exact(bound)} Hz (control Nyquist rate {exact(sc.control_hz / 2)} Hz)")

    # 3. stiffness switches
    # Switches closer together than SWITCH_REACTION_S compound: the force has no time to come back
    # to f_d between them, so the product of their ratios is what scales it.
    k = sc.wall.stiffness.values_n_per_m
    times = sc.wall.stiffness.switch_times_s
    for i, t in enumerate(times):
        f_before = max(sc.force(t - sc.control_period_s), sc.force(math.nextafter(t, -math.inf)))
        ratio = 1.0
        for j in range(i, len(times)):
            if times[j] - t >= SWITCH_REACTION_S:
                break
            ratio *= k[j + 1] / k[j]
            f_after = ratio * f_before
            if f_after >= safety:
                within = "" if j == i else f" (with the {j - i} switch(es) within {SWITCH_REACTION_S:g} s after it)"
                raise ConfigError(
                    f"wall.stiffness.k_e_n_per_m[{j + 1}]: the switch {exact(k[i])} -> {exact(k[i + 1])} N/m at "
                    f"t = {exact(t)} s{within} scales f_d = {exact(f_before)} N by {exact(ratio)} to {exact(f_after)} N, "
                    f"not below safety_force_n = {exact(safety)} N")

    # 9. sensor
    check_sensor(sc.sensor, safety)

    # 7. workspace
    prof = sc.wall.profile
    size, max_slope = prof.max_abs_offset_m(sc.motion.length_m), prof.max_abs_slope()
    lo, hi = WORKSPACE_X_M
    x_lo, x_hi = sc.wall.x_e_m - size, sc.wall.x_e_m + size
    if not (lo <= x_lo and x_hi <= hi):
        raise ConfigError(f"wall.profile: the surface spans up to x = [{exact(x_lo)}, {exact(x_hi)}] m over the motion "
                          f"(x_e_m {exact(sc.wall.x_e_m)} -+ {exact(size)}), outside the workspace "
                          f"[{exact(lo)}, {exact(hi)}] m")
    x_start = sc.wall.surface_m(0.0) - sc.gap_m
    if x_start < lo:
        raise ConfigError(f"initial.gap_m: the start x_e(0) - gap_m = {exact(x_start)} m is outside the workspace "
                          f"[{exact(lo)}, {exact(hi)}] m")
    k_min, k_max = min(k), max(k)
    x_pressed = x_hi + f_max / k_min
    if x_pressed > hi:
        raise ConfigError(f"wall.stiffness.k_e_n_per_m: pressing f_d = {exact(f_max)} N into k_e = {exact(k_min)} N/m "
                          f"puts the tool at x = {exact(x_pressed)} m, beyond the workspace bound {exact(hi)} m")

    # 8. a wall (and a motion) the arm can follow
    v_s, a_s = sc.motion.peak_speed_m_s(), sc.motion.peak_acceleration_m_s2()
    if not v_s <= MAX_TOOL_SPEED_M_S:
        raise ConfigError(f"motion: peak speed {exact(v_s)} m/s (length_m / (end_s - start_s) x 15/8) exceeds "
                          f"{exact(MAX_TOOL_SPEED_M_S)} m/s")
    if not a_s <= MAX_TOOL_ACCELERATION_M_S2:
        raise ConfigError(f"motion: peak acceleration {exact(a_s)} m/s^2 exceeds {exact(MAX_TOOL_ACCELERATION_M_S2)} m/s^2")
    v_n = max_slope * sc.motion.peak_speed_m_s()
    f_lag = k_max * v_n / inner_loop_gain_per_s()
    if f_lag + f_max >= safety:
        raise ConfigError(
            f"wall.profile: the surface moves along the normal at up to {exact(v_n)} m/s (slope {exact(max_slope)} x "
            f"speed {exact(sc.motion.peak_speed_m_s())} m/s); the arm (K_x = {exact(inner_loop_gain_per_s())} 1/s) lags "
            f"{exact(v_n / inner_loop_gain_per_s())} m into k_e = {exact(k_max)} N/m: {exact(f_lag)} N above "
            f"f_d = {exact(f_max)} N, not below safety_force_n = {exact(safety)} N")

    # 1. stiffness against the physics rate and the control rate
    bound = stiffness_bound_n_per_m(sc.physics_hz, max_slope)
    if k_max > bound:
        raise ConfigError(
            f"wall.stiffness.k_e_n_per_m: {exact(k_max)} N/m exceeds {exact(bound)} N/m, the bound at physics_hz = "
            f"{sc.physics_hz} (omega h <= {exact(OMEGA_H_MAX)} for the arm's effective mass at the tool, surface "
            f"slope {exact(max_slope)}); raise physics_hz or lower k_e")
    bound = control_stiffness_bound_n_per_m(sc.control_hz, max_slope)
    if k_max > bound:
        raise ConfigError(
            f"wall.stiffness.k_e_n_per_m: {exact(k_max)} N/m exceeds {exact(bound)} N/m, the bound at control_hz = "
            f"{sc.control_hz} (omega T <= {exact(OMEGA_T_MAX)}: the contact mode of the arm's effective mass must "
            f"stay slow enough for the inner loop, sampled once per control period, to damp it; surface slope "
            f"{exact(max_slope)}); raise control_hz or lower k_e")
