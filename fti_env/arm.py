"""The 7-DoF arm: MJCF model, inverse kinematics for the start pose, and the
inner motion loop that makes the tool track the compliant trajectory X_c.

Inner loop (once per control step, torques held over the physics substeps):

1. task error ``e = [p_c - p; orientation error]`` (6-D, world frame), the
   desired orientation keeps the tool axis along the wall normal (+x);
2. differential IK with a null-space posture term, one 6x6 Cholesky solve:
   ``qd_cmd = qd_p + J^T (J J^T + lambda^2 I)^-1 (v_ff + K_x e - J qd_p)`` with
   ``qd_p = k_null (q_posture - q)``; as lambda -> 0 this is
   ``J^+ (v_ff + K_x e) + (I - J^+ J) qd_p``;
3. computed torque (inverse dynamics with MuJoCo's mass matrix and bias):
   ``tau = M(q) K_v (qd_cmd - qd) + c(q, qd)``, clamped by MuJoCo to the motor limits.

The loop knows nothing of the wall: contact forces act on it as a disturbance,
which is why ``x`` differs from ``x_c`` in contact by about f / (Lambda K_v K_x).

The gains are plant parameters (:class:`InnerLoopGains`, the env's ``inner_loop`` argument), so a
user can study a stiffer or softer robot:

| name | meaning | default | allowed |
|------|---------|---------|---------|
| ``k_x_per_s`` | task-space position gain K_x | 60 1/s | (0, 1000] |
| ``k_v_per_s`` | joint velocity gain K_v of the computed torque | 240 1/s | (0, 1000], and a stable sampled loop (below) |
| ``k_null_per_s`` | null-space posture gain | 5 1/s | [0, 100] |
| ``damping`` | lambda of the damped least squares (m, rad) | 1e-3 | (0, 0.1] |

Static stiffness. At rest in contact (qd = 0, gravity cancelled by ``c(q, 0)``), the joint torques
balance the wall's wrench W: ``M K_v qd_cmd = J^T W``; and ``J qd_cmd = K_x e`` (as lambda -> 0). Hence
``e = (J M^-1 J^T) W / (K_x K_v)``, and along the wall normal the loop yields like a spring of stiffness
``f / (x_c - x) = K_x K_v / (J M^-1 J^T)_xx = K_x K_v m_x``, m_x the arm's effective mass along x
(about 4.8 kg at the start pose: 6.9e4 N/m with the defaults).

Sampled stability. The torques are held over a control period T, so along one task axis the tool
moves with the constant acceleration ``a_k = K_v (K_x e_k - v_k)`` over each period:
``v_{k+1} = v_k + T a_k`` and ``e_{k+1} = e_k - T v_k - T^2 a_k / 2`` (a fixed x_c). The gains must make
this 2x2 map's spectral radius below 1 (:meth:`InnerLoopGains.check_rate`, at every reset); the
defaults give 0.83 at 500 Hz. (For K_x -> 0 it reduces to ``|1 - K_v T| < 1``.)
"""

from __future__ import annotations

from dataclasses import dataclass
from importlib import resources
from typing import Any

import mujoco
import numpy as np

from fti_env import inner_loop_kernel as kernel
from fti_env.validation import ConfigError, as_float, check_keys, exact

ASSET = "arm7.xml"
N_JOINTS = 7

# Desired tool orientation: tool axis (site z) along world +x, tool x along world -z.
R_TOOL = np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])
Q_TOOL = np.zeros(4)
mujoco.mju_mat2Quat(Q_TOOL, R_TOOL.ravel())

_arm_table = kernel.arm_table  # looked up once: torques runs every control step

# Seed for the start-pose IK (elbow up, wrist bent down toward the wall).
Q_SEED = np.array([0.0, 0.5, 0.0, 1.6, 0.0, -0.5, 0.0])


def load_model() -> mujoco.MjModel:
    """The arm's MjModel from the package data."""
    path = resources.files("fti_env") / "assets" / ASSET
    with resources.as_file(path) as p:
        return mujoco.MjModel.from_xml_path(str(p))


@dataclass(frozen=True)
class InnerLoopGains:
    """The inner loop's gains, a plant parameter; the table and bounds are in the module docstring."""

    k_x_per_s: float = 60.0
    k_v_per_s: float = 240.0
    k_null_per_s: float = 5.0
    damping: float = 1e-3

    @classmethod
    def from_config(cls, cfg: Any, field_name: str = "inner_loop") -> "InnerLoopGains":
        """From ``None`` (the defaults), an InnerLoopGains, or a mapping of some of its fields."""
        if cfg is None:
            return cls()
        if isinstance(cfg, InnerLoopGains):
            cfg = cfg.to_config()
        cfg = check_keys(field_name, cfg, ["k_x_per_s", "k_v_per_s", "k_null_per_s", "damping"])
        d = cls()
        return cls(
            k_x_per_s=as_float(f"{field_name}.k_x_per_s", cfg.get("k_x_per_s", d.k_x_per_s), low=0.0,
                               low_inclusive=False, high=1000.0),
            k_v_per_s=as_float(f"{field_name}.k_v_per_s", cfg.get("k_v_per_s", d.k_v_per_s), low=0.0,
                               low_inclusive=False, high=1000.0),
            k_null_per_s=as_float(f"{field_name}.k_null_per_s", cfg.get("k_null_per_s", d.k_null_per_s),
                                  low=0.0, high=100.0),
            damping=as_float(f"{field_name}.damping", cfg.get("damping", d.damping), low=0.0,
                             low_inclusive=False, high=0.1),
        )

    def sampled_spectral_radius(self, control_period_s: float) -> float:
        """Spectral radius of the sampled 1-DoF inner loop (module docstring); < 1 is stable."""
        t, kx, kv = control_period_s, self.k_x_per_s, self.k_v_per_s
        a = np.array([[1.0 - 0.5 * t * t * kv * kx, -t + 0.5 * t * t * kv], [t * kv * kx, 1.0 - t * kv]])
        return float(np.max(np.abs(np.linalg.eigvals(a))))

    def check_rate(self, control_period_s: float, field_name: str = "inner_loop") -> None:
        """The sampled inner loop must be stable at the control period (see the module docstring)."""
        rho = self.sampled_spectral_radius(control_period_s)
        if not rho < 1.0:
            raise ConfigError(f"{field_name}: k_x_per_s = {exact(self.k_x_per_s)} and k_v_per_s = "
                              f"{exact(self.k_v_per_s)} 1/s at the control period {exact(control_period_s)} s give a "
                              f"sampled inner loop with spectral radius {exact(rho)}, not below the bound 1 (unstable)")

    def to_config(self) -> dict:
        return {"k_x_per_s": self.k_x_per_s, "k_v_per_s": self.k_v_per_s, "k_null_per_s": self.k_null_per_s,
                "damping": self.damping}


class InnerLoop:
    """Differential IK + computed torque; see the module docstring. Gains in 1/s. The arithmetic is
    :mod:`fti_env.inner_loop_kernel`, one compiled call per control step, which finds its arrays
    through a table of their addresses (``_table``): this object keeps every one of them alive
    (the MjData it is bound to, the last command and output arrays) and rebuilds the table when
    they change."""

    def __init__(self, model: mujoco.MjModel, gains: InnerLoopGains | None = None):
        self.m = model
        self.site = model.site("tool_tip").id
        self._idx, self._root, _ = kernel.model_constants(model, self.site)
        self._par = np.zeros(kernel.N_PAR)
        self.set_gains(InnerLoopGains() if gains is None else gains)
        self._q_posture = Q_SEED.copy()
        self._work = np.zeros(kernel.N_WORK)
        self._tau = np.zeros(model.nv)
        self._new_table()

    def _new_table(self) -> None:
        """The kernel's table with this object's own arrays and the model constants; no data bound yet."""
        t = self._table = np.zeros(kernel.T_IDX + len(self._idx), np.int64)
        t[kernel.T_IDX:] = self._idx
        t[kernel.T_NM] = self.m.nM
        t[kernel.T_POSTURE], t[kernel.T_PAR], t[kernel.T_WORK] = (
            self._q_posture.ctypes.data, self._par.ctypes.data, self._work.ctypes.data)
        self._d = self._p_in = self._v_in = self._out_in = self._keep = None

    @property
    def q_posture(self) -> np.ndarray:
        """The null-space posture (rad, nv joints); assigning copies the values in."""
        return self._q_posture

    @q_posture.setter
    def q_posture(self, q) -> None:
        self._q_posture[:] = q

    def _bind(self, d: mujoco.MjData) -> None:
        """Point the table at d's arrays (their memory is fixed for the data's life; self._d keeps it)."""
        m = self.m
        if d.qvel.shape != (m.nv,) or d.M.shape != (m.nM,) or d.subtree_com.shape != (m.nbody, 3) \
                or d.site_xpos.shape != (m.nsite, 3):
            raise ValueError("d: an MjData of another model than the inner loop's (the kernel reads its arrays "
                             "without bounds checks)")
        t, k = self._table, kernel
        for slot, arr in ((k.T_CDOF, d.cdof), (k.T_COM, d.subtree_com[self._root]), (k.T_XPOS, d.site_xpos[self.site]),
                          (k.T_XMAT, d.site_xmat[self.site]), (k.T_QPOS, d.qpos), (k.T_QVEL, d.qvel), (k.T_M, d.M),
                          (k.T_BIAS, d.qfrc_bias)):
            t[slot] = arr.ctypes.data
        self._d = d

    def _point(self, d: mujoco.MjData, p_c, v_ff, out) -> None:
        """Point the table at d and at the command and output arrays (float64, contiguous, their sizes)."""
        if d is not self._d:
            self._bind(d)
        nv = self.m.nv
        p, v = (np.ascontiguousarray(x, dtype=np.float64) for x in (p_c, v_ff))
        if p.shape != (3,) or v.shape != (3,):
            raise ValueError(f"p_c, v_ff: expected 3 entries each, got shapes {p.shape} and {v.shape}")
        if not (isinstance(out, np.ndarray) and out.dtype == np.float64 and out.shape == (nv,)
                and out.flags.c_contiguous and out.flags.writeable):
            raise ValueError(f"out: expected a writeable contiguous float64 array of {nv}, got {out!r}")
        t = self._table
        t[kernel.T_PC], t[kernel.T_VFF], t[kernel.T_OUT] = p.ctypes.data, v.ctypes.data, out.ctypes.data
        self._keep = (p, v, out)  # alive while pointed at
        # the same arrays next call need no new pointing, unless they were converted (copies: re-read)
        converted = p is not p_c or v is not v_ff
        self._p_in, self._v_in, self._out_in = (None, None, None) if converted else (p_c, v_ff, out)

    def __getstate__(self):
        """Pickle and copy.deepcopy without the bound data and the addresses: re-pointed after."""
        return {k: v for k, v in self.__dict__.items()
                if k not in ("_d", "_p_in", "_v_in", "_out_in", "_keep", "_table")}

    def __setstate__(self, state):
        self.__dict__.update(state)
        self._new_table()

    def set_gains(self, gains: InnerLoopGains) -> None:
        self.gains = gains
        self.k_x = gains.k_x_per_s
        self.k_v = gains.k_v_per_s
        self.k_null = gains.k_null_per_s
        self.lam2 = gains.damping**2
        self._par[:] = kernel.make_par(self.k_x, self.k_v, self.k_null, self.lam2, Q_TOOL)

    def torques(self, d: mujoco.MjData, p_c: np.ndarray, v_ff: np.ndarray, out: np.ndarray | None = None
                ) -> np.ndarray:
        """Joint torques (N m) that drive the tool to position p_c (m) with feed-forward velocity v_ff (m/s);
        written into ``out`` (a contiguous float64 array of nv, e.g. a view of ``d.ctrl``) when given.

        Needs the position- and velocity-dependent quantities of ``d`` up to date
        (after ``mj_step1`` or ``mj_forward``). MuJoCo clamps the torques to the motors' ctrlrange.
        """
        if out is None:
            out = self._tau
        if d is not self._d or p_c is not self._p_in or v_ff is not self._v_in or out is not self._out_in:
            self._point(d, p_c, v_ff, out)
        _arm_table(self._table)
        return out


def solve_start_pose(model: mujoco.MjModel, tip_pos: np.ndarray, tol_m: float = 1e-6,
                     max_iter: int = 500, q_tool: np.ndarray = Q_TOOL) -> np.ndarray:
    """Joint angles putting the tool tip at ``tip_pos`` (m) with the tool orientation ``q_tool``
    (a unit quaternion w, x, y, z; default :data:`Q_TOOL`, the tool along +x).

    Damped least-squares IK from :data:`Q_SEED` on a scratch MjData. Raises
    ``RuntimeError`` if the pose is out of reach.
    """
    d = mujoco.MjData(model)
    site = model.site("tool_tip").id
    d.qpos[:] = Q_SEED
    jac = np.zeros((6, model.nv))
    quat = np.zeros(4)
    rot = np.zeros(3)
    err = np.zeros(6)
    for _ in range(max_iter):
        mujoco.mj_kinematics(model, d)
        err[:3] = tip_pos - d.site_xpos[site]
        mujoco.mju_mat2Quat(quat, d.site_xmat[site])
        mujoco.mju_subQuat(rot, q_tool, quat)
        err[3:] = d.site_xmat[site].reshape(3, 3) @ rot
        if np.linalg.norm(err) < tol_m:
            break
        mujoco.mj_comPos(model, d)
        mujoco.mj_jacSite(model, d, jac[:3], jac[3:], site)
        # posture-regularised step toward the seed in the null space
        dq = jac.T @ np.linalg.solve(jac @ jac.T + 1e-6 * np.eye(6), err - jac @ (0.1 * (Q_SEED - d.qpos)))
        d.qpos[:] += 0.1 * (Q_SEED - d.qpos) + dq
    else:
        raise RuntimeError(f"start pose {tip_pos.tolist()} is out of the arm's reach (IK residual {np.linalg.norm(err):.2e})")
    lo, hi = model.jnt_range[:, 0], model.jnt_range[:, 1]
    if np.any(d.qpos < lo) or np.any(d.qpos > hi):
        raise RuntimeError(f"start pose {tip_pos.tolist()} needs joints outside their limits: {d.qpos.tolist()}")
    return d.qpos.copy()
