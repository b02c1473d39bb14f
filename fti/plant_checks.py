"""``fti plant``: the measured figures of the plant, the same runs the tests assert on.

- free-space tracking: the paper's 0.4 m upward move with the wall out of reach;
  the largest distance between the tool tip and X_c (normal and along the motion);
- static press: the arm holds x_c 6 mm into a flat wall at 0.4 m; the force
  reported against k_e x penetration, and against the force that the arm's
  joint torques balance (static equilibrium: J_x^T F = qfrc_bias - motor torques
  - passive forces), independent of the wall model;
- the inner loop's static stiffness f / (x_c - x) in that press, against its
  analytic value Lambda K_x K_v (:func:`inner_loop_static_stiffness_n_per_m`).

Static stiffness of the inner loop (derivation). At rest (qd = qdd = 0) the
computed torque tau = M K_v qd_cmd + c balances the wall: M K_v qd_cmd = J^T F
with F the wall's wrench on the tool. The differential IK makes J qd_cmd = K_x e
(damping lambda^2 = 1e-6 against J J^T ~ 0.1 .. 1 neglected; the null-space
posture term drops out of J qd_cmd), so K_x K_v e = J M^-1 J^T F: along the wall
normal, for F = -f e_x, x_c - x = f (J_x M^-1 J_x^T)/(K_x K_v) and

    f / (x_c - x) = Lambda K_x K_v,   Lambda = 1 / (J_x M^-1 J_x^T)

(J_x the tool tip's x row of the position Jacobian, Lambda its effective mass
along the normal: 4.76 kg at the paper's start pose, 6.9e4 N/m with K_x = 60,
K_v = 240 1/s). It changes with the pose through Lambda only.
"""

from __future__ import annotations

import math

import gymnasium as gym
import mujoco
import numpy as np

from fti.rollout import run_episode


class HoldXdc:
    """An open-loop controller (the :mod:`fti.rollout` interface) that commands the same x_dc (m) every step."""

    def __init__(self, x_dc_m: float):
        self.x_dc_m = float(x_dc_m)

    def reset(self, dt_s: float, x_dc_scale_m: float) -> None:
        self._action = np.array([self.x_dc_m / x_dc_scale_m], np.float32)

    def act(self, obs) -> np.ndarray:
        return self._action


class SineXc:
    """An open-loop controller that moves x_c = x_d + A sin(omega t) along the wall normal: the command of
    step k (taking the plant from t_k to t_k+1) is x_c(t_k+1), i.e. x_dc = x_d - x_c(t_k+1)."""

    def __init__(self, x_d_m: float, amplitude_m: float, omega_rad_s: float):
        self.x_d_m, self.amplitude_m, self.omega_rad_s = float(x_d_m), float(amplitude_m), float(omega_rad_s)

    def reset(self, dt_s: float, x_dc_scale_m: float) -> None:
        self.dt_s, self.x_dc_scale_m, self.k = dt_s, x_dc_scale_m, 0

    def act(self, obs) -> np.ndarray:
        x_c = self.x_d_m + self.amplitude_m * math.sin(self.omega_rad_s * (self.k + 1) * self.dt_s)
        self.k += 1
        return np.array([(self.x_d_m - x_c) / self.x_dc_scale_m], np.float32)


def free_space_tracking() -> dict:
    cfg = {"name": "free-space", "wall": {"x_e_m": 0.45, "stiffness": {"kind": "constant", "k_e_n_per_m": 1e4}},
           "force": {"kind": "constant", "f_d_n": 50}, "x_d_m": 0.40, "initial": {"kind": "approach", "gap_m": 0.05}}
    env = gym.make("FTI/ForceTracking-v0", scenario=cfg)
    tr = run_episode(env, HoldXdc(0.0), seed=0)
    sc = env.unwrapped.scenario
    steps = slice(1, None)  # the rows after each step (row 0 is the reset)
    e_x = np.abs(tr["x_m"][steps] - tr["x_c_m"][steps])
    e_s = np.abs(tr["s_m"][steps] - np.array([sc.motion(t)[0] for t in tr["t_s"][steps]]))
    return {"max_normal_error_m": float(e_x.max()), "max_motion_error_m": float(e_s.max()),
            "max_error_m": float(np.hypot(e_x, e_s).max()), "max_force_n": max(0.0, float(tr["f_true_n"][steps].max())),
            "duration_s": sc.duration_s}


def arm_normal_mass_kg(env) -> float:
    """Lambda = 1/(J_x M^-1 J_x^T): the arm's effective mass along the wall normal at its current pose (kg)."""
    m, d = env.unwrapped.model, env.unwrapped.data
    mujoco.mj_forward(m, d)
    jac = np.zeros((3, m.nv))
    mujoco.mj_jacSite(m, d, jac, None, m.site("tool_tip").id)
    jx = jac[0].copy().reshape(1, -1)
    minv_jx = np.zeros_like(jx)
    mujoco.mj_solveM(m, d, minv_jx, jx)
    return float(1.0 / (jx @ minv_jx.T).item())


def inner_loop_static_stiffness_n_per_m(env) -> float:
    """Lambda K_x K_v at the env's current pose (module docstring): f / (x_c - x) at rest in contact."""
    inner = env.unwrapped.inner
    return arm_normal_mass_kg(env) * inner.k_x * inner.k_v


def static_press(k_e_n_per_m: float, contact: str = "spring", x_c_m: float = 0.406, n_steps: int = 1500,
                 z_m: float = 0.5, stiffness: dict | None = None, inner_loop: dict | None = None) -> dict:
    """Hold x_c into a flat wall at x_e = 0.4 m, tool at height z_m (m), for n_steps control steps.

    ``stiffness``: a wall stiffness config replacing the constant ``k_e_n_per_m`` (e.g. a
    piecewise schedule); the expected force is the k_e in force at the end. ``inner_loop``:
    the env's inner-loop gains (:class:`fti_env.arm.InnerLoopGains` fields; None: the defaults).
    """
    stiff = {"kind": "constant", "k_e_n_per_m": k_e_n_per_m} if stiffness is None else stiffness
    control_hz = 500  # the press's own rate, written into its scenario
    cfg = {"name": f"press-{contact}", "x_d_m": 0.42, "duration_s": n_steps / control_hz, "control_hz": control_hz,
           "safety_force_n": 1e4,
           "wall": {"x_e_m": 0.4, "stiffness": stiff, "contact": contact},
           "force": {"kind": "constant", "f_d_n": 50}, "motion": {"length_m": 0.0, "start_s": 0.0, "end_s": 1.0,
                                                                  "z_start_m": z_m}}
    env = gym.make("FTI/ForceTracking-v0", scenario=cfg, inner_loop=inner_loop)
    tr = run_episode(env, HoldXdc(cfg["x_d_m"] - x_c_m), seed=0)
    info = {key: float(values[-1]) for key, values in tr.signals.items()}  # the last step's
    term = tr.termination_reason is not None
    u = env.unwrapped
    m, d = u.model, u.data
    mujoco.mj_forward(m, d)
    jacp = np.zeros((3, m.nv))
    mujoco.mj_jacSite(m, d, jacp, None, m.site("tool_tip").id)
    wall_generalized = d.qfrc_bias - d.actuator_force[:7] - d.qfrc_passive
    f_torques = -float(np.linalg.lstsq(jacp.T, wall_generalized, rcond=None)[0][0])
    expected = info["k_e_n_per_m"] * info["penetration_m"]
    return {"contact": contact, "k_e_n_per_m": info["k_e_n_per_m"], "penetration_m": info["penetration_m"],
            "x_m": info["x_m"], "x_c_m": info["x_c_m"],
            "f_reported_n": info["f_measured_n"], "f_from_joint_torques_n": f_torques,
            "rel_error_reported": info["f_measured_n"] / expected - 1.0,
            "rel_error_torques": f_torques / expected - 1.0, "terminated": term,
            "inner_loop_error_m": info["x_m"] - info["x_c_m"],
            "static_stiffness_n_per_m": f_torques / (info["x_c_m"] - info["x_m"]),
            "predicted_static_stiffness_n_per_m": inner_loop_static_stiffness_n_per_m(env),
            "lambda_kg": arm_normal_mass_kg(env)}


def report() -> str:
    fs = free_space_tracking()
    lines = [f"free-space tracking of the {fs['duration_s']:.0f} s, 0.4 m move: max |x - x_c| = "
             f"{fs['max_normal_error_m'] * 1e6:.2f} um, max |s - s_d| = {fs['max_motion_error_m'] * 1e6:.2f} um",
             "static press, x_c 6 mm into a flat wall at 0.4 m (ideal sensor):",
             "  contact  k_e [N/m]  penetration [mm]  f [N]     rel. err vs k_e*p   torque-balance rel. err   "
             "x - x_c [mm]"]
    for contact in ("spring", "mujoco"):
        for k_e in (1e3, 1e4, 1e5):
            r = static_press(k_e, contact)
            lines.append(f"  {contact:7s}  {k_e:9.0e}  {r['penetration_m'] * 1e3:16.4f}  {r['f_reported_n']:8.3f}  "
                         f"{r['rel_error_reported']:+17.2e}   {r['rel_error_torques']:+22.2e}   "
                         f"{r['inner_loop_error_m'] * 1e3:+.4f}")
    lines.append("inner-loop static stiffness f / (x_c - x) along the paper's path (k_e = 1e4 N/m press; "
                 "docs/inner_loop.md):")
    lines.append("  z [m]  Lambda [kg]  measured [N/m]  Lambda K_x K_v [N/m]")
    for z in (0.3, 0.5, 0.7):
        r = static_press(1e4, "spring", z_m=z)
        lines.append(f"  {z:5.2f}  {r['lambda_kg']:11.3f}  {r['static_stiffness_n_per_m']:14.5g}  "
                     f"{r['predicted_static_stiffness_n_per_m']:20.5g}")
    return "\n".join(lines)
