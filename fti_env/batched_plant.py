"""N arms in one process: the single env's plant (arm, inner loop, spring wall,
force sensor) with its state in arrays over a leading batch axis, stepped by
MuJoCo's batch engine (``mujoco.batch.Batch``, a C++ thread pool over state rows).

Each sub-env computes exactly what :class:`fti_env.force_tracking_v0.ForceTrackingEnv`
computes for one arm, bit for bit: the inner loop is
:class:`fti_env.arm.InnerLoop`'s compiled kernel (:mod:`fti_env.inner_loop_kernel`, same gains,
run over the rows of the batch); the physics is
MuJoCo's own; the wall, stiffness and desired-force functions are the scenario's
own objects, evaluated once per episode on the control grid (``t_k = k T``) or per
step where they depend on the state. ``tests/test_vector_env.py`` checks the
equality against the single env.

## State layout (the seam for a GPU backend)

Everything a step reads or writes is an array with the batch axis first, so a
MuJoCo MJX or MuJoCo Warp backend can replace :class:`CpuPhysics` (the only class
that talks to MuJoCo) without touching the rest:

| array | shape | meaning |
|---|---|---|
| ``physics.state`` | (N, nstate) | ``mjSTATE_INTEGRATION`` rows: time, qpos, qvel, act, warmstart, ctrl, ... |
| ``physics.wall_gear_z`` | (N,) | the spring actuator's gear z, ``-x_e'(s)`` (a per-sim model field) |
| ``physics.wall_bias`` | (N, 2) | its affine bias ``(k_e c, -k_e)`` (a per-sim model field) |
| ``q_posture`` | (N, 7) | the inner loop's null-space posture (the episode's start pose) |
| ``sensor_state``, ``sensor_started`` | (N,) | the force sensor's low-pass state |

``CpuPhysics`` reads back, after each step, the position- and velocity-stage
fields the inner loop needs: ``site_xpos``, ``site_xmat``, ``M`` (CSR inertia),
``qfrc_bias``, ``cvel``, ``subtree_com``, ``cdof`` (for the site Jacobian), ``nl``. A GPU
backend provides the same names with the same shapes; its numbers would differ
from MuJoCo C's in the last bits, so the bit-for-bit test would become a tolerance.
"""

from __future__ import annotations

import mujoco
import mujoco.batch
import numpy as np

from fti_env import inner_loop_kernel as kernel
from fti_env.arm import N_JOINTS, InnerLoop, InnerLoopGains, load_model
from fti_env.force_sensor import ForceSensor

VEL = int(mujoco.mjtStage.mjSTAGE_VEL)
ACC = int(mujoco.mjtStage.mjSTAGE_ACC)
NONE = int(mujoco.mjtStage.mjSTAGE_NONE)


class CpuPhysics:
    PERSISTENT = True
    """N simulations of the arm on MuJoCo's CPU batch engine, one persistent MjData each.

    ``ids`` arguments are sorted int arrays of sub-envs, or None for all.
    """

    def __init__(self, num_envs: int, physics_hz: int, nthread: int = 1, model: mujoco.MjModel | None = None):
        model = load_model() if model is None else model  # another model of the same arm (e.g. with sensors)
        model.opt.timestep = 1.0 / physics_hz
        self.model = model
        self.num_envs = num_envs
        self.site = model.site("tool_tip").id
        self.body = int(model.site_bodyid[self.site])
        self.root = int(model.body_rootid[self.body])
        self.act = model.actuator("wall_spring").id
        b = self.batch = mujoco.batch.Batch(model, num_envs, nthread=nthread, persistent=self.PERSISTENT)
        self.state = b.state
        self.qpos, self.qvel, self.ctrl, self.time = b.bind("qpos"), b.bind("qvel"), b.bind("ctrl"), b.bind("time")
        self.site_xpos = b.bind("site_xpos")
        self.site_xmat = b.bind("site_xmat")
        self.M = b.bind("M")
        self.qfrc_bias = b.bind("qfrc_bias")
        self.cvel = b.bind("cvel")
        self.subtree_com = b.bind("subtree_com")
        self.cdof = b.bind("cdof")
        self.nl = b.bind("nl")
        self._gear = b.expand("actuator_gear")
        self._bias = b.expand("actuator_biasprm")
        self._gear[:] = model.actuator_gear
        self._bias[:] = model.actuator_biasprm

    def reset(self, ids: np.ndarray, qpos: np.ndarray) -> None:
        """``mj_resetData`` then the joint angles ``qpos`` (n, 7); the spring wall off until :meth:`set_wall`."""
        self.batch.reset(ids, stage=NONE)
        self.qpos[ids, :N_JOINTS] = qpos
        self._bias[ids, self.act, :3] = 0.0
        self.batch.forward(ids, stage=ACC)  # the single env's mj_forward after placing the arm

    def set_wall(self, ids, gear_z: np.ndarray, bias0: np.ndarray, bias1: np.ndarray) -> None:
        """The spring wall's tangent for the next physics: gear z and the affine bias (per sim)."""
        self._gear[ids, self.act, 2] = gear_z
        self._bias[ids, self.act, 0] = bias0
        self._bias[ids, self.act, 1] = bias1

    def forward(self, ids) -> None:
        """Position and velocity stages at the current state (``mj_step1``)."""
        self.batch.forward(ids, stage=VEL)

    def step(self, ids, nstep: int) -> None:
        """``nstep`` substeps with the controls held, then the position and velocity stages."""
        self.batch.step(ids, nstep=nstep, stage=VEL)


class BatchedInnerLoop:
    """:class:`fti_env.arm.InnerLoop` on N arms: the same compiled kernel
    (:func:`fti_env.inner_loop_kernel.rows_torques`, one call for all the arms asked), so every
    arm computes the bits the single env computes (``tests/test_inner_loop_kernel.py``)."""

    def __init__(self, model: mujoco.MjModel, gains: InnerLoopGains | None = None):
        self._model = model
        site = model.site("tool_tip").id
        self._idx, self._root, self._site = kernel.model_constants(model, site)
        self._all = np.zeros(0, np.int64)
        self.set_gains(InnerLoopGains() if gains is None else gains)

    def set_gains(self, gains: InnerLoopGains) -> None:
        ref = InnerLoop(self._model, gains)  # the gains and what follows from them have one home
        self.gains = gains
        self.k_x, self.k_v, self.k_null, self.lam2 = ref.k_x, ref.k_v, ref.k_null, ref.lam2
        self._par = ref._par

    def torques(self, phys: CpuPhysics, ids, p_c: np.ndarray, v_ff: np.ndarray, q_posture: np.ndarray) -> np.ndarray:
        """Joint torques (n, 7) driving each tool to p_c (n, 3) with feed-forward v_ff (n, 3); ``ids`` the
        sub-envs (a sorted int array) or None for all."""
        if ids is None:
            if len(self._all) != phys.num_envs:
                self._all = np.arange(phys.num_envs, dtype=np.int64)
            ids = self._all
        ids = np.asarray(ids, dtype=np.int64)
        n, nv = len(ids), phys.model.nv
        p_c, v_ff, q_posture = (np.ascontiguousarray(x, dtype=float) for x in (p_c, v_ff, q_posture))
        # the kernel indexes without bounds checks: the shapes and rows are checked here
        if p_c.shape != (n, 3) or v_ff.shape != (n, 3) or q_posture.shape != (n, N_JOINTS):
            raise ValueError(f"p_c, v_ff, q_posture: expected shapes ({n}, 3), ({n}, 3), ({n}, {N_JOINTS}) for "
                             f"{n} sub-envs, got {p_c.shape}, {v_ff.shape}, {q_posture.shape}")
        if n and (ids.min() < 0 or ids.max() >= phys.num_envs):
            raise ValueError(f"ids: expected sub-envs in [0, {phys.num_envs}), got {ids.tolist()}")
        out = np.empty((n, nv))
        kernel.rows_torques(ids, self._site, self._root, phys.cdof, phys.subtree_com, phys.site_xpos,
                            phys.site_xmat, phys.qpos, phys.qvel, phys.M, phys.qfrc_bias, p_c, v_ff, q_posture,
                            self._par, self._idx, out)
        return out


class SensorBank:
    """N :class:`fti_env.force_sensor.ForceSensor` s, their model parameters and filter state in arrays."""

    def __init__(self, num_envs: int):
        n = num_envs
        self.ideal = np.ones(n, bool)
        self.bias_n = np.zeros(n)
        self.noise_std_n = np.zeros(n)
        self.alpha = np.ones(n)
        self.resolution_n = np.zeros(n)
        self.state = np.zeros(n)
        self.started = np.zeros(n, bool)

    def configure(self, i: int, sensor: ForceSensor) -> None:
        """Sub-env i gets a fresh ``sensor`` (its model and its filter gain at the control period)."""
        m = sensor.model
        self.ideal[i] = m.is_ideal
        self.bias_n[i] = m.bias_n
        self.noise_std_n[i] = m.noise_std_n
        self.alpha[i] = sensor._alpha
        self.resolution_n[i] = m.resolution_n
        self.started[i] = False
        self.state[i] = 0.0

    def measure(self, ids: np.ndarray, f_true_n: np.ndarray, rngs: list) -> np.ndarray:
        """:meth:`ForceSensor.measure` for the sub-envs ``ids`` (int array); noise from each one's own RNG."""
        out = f_true_n.copy()
        live = ~self.ideal[ids]
        if not live.any():
            return out
        j = ids[live]
        u = f_true_n[live] + self.bias_n[j]
        noisy = self.noise_std_n[j] > 0
        for k in np.flatnonzero(noisy):  # one draw per noisy sensor, from that sub-env's generator
            u[k] += self.noise_std_n[j[k]] * rngs[j[k]].standard_normal()
        st = self.started[j]
        y = np.where(st, self.state[j] + self.alpha[j] * (u - self.state[j]), u)
        self.state[j] = y
        self.started[j] = True
        res = self.resolution_n[j]
        q = res > 0
        if q.any():
            y[q] = res[q] * np.round(y[q] / res[q])
        out[live] = y
        return out
