"""Wall contact models: how the wall pushes back on the tool tip.

``spring`` (default): the paper's eq. (4), ``f = k_e(t) * max(0, x - x_e(s))``
along the wall normal, computed by MuJoCo at every physics substep through an
affine actuator on the tool-tip site measured in the world frame
(``refsite``): ``F = min(0, k_e c - k_e L)`` with ``L = x - x_e'(s_k) z``. Once per
control step the env refreshes k_e(t) and the tangent of the profile at the
tool's current height s_k (``gear = (1, 0, -x_e'(s_k))``, ``c = x_e(s_k) - x_e'(s_k) z_k``),
so within a control period the surface is its tangent line (the tool moves
under 0.2 mm along the wall per 2 ms period: the error is nil on straight
segments, a few micrometres at a kink). The force is the gradient of the
penalty potential k_e p^2 / 2, so on a slope it also has the small tangential
component ``k_e p x_e'``; the reported force ``f`` is the normal (x) magnitude
``k_e p``. No friction.

``mujoco``: native MuJoCo contact between the tool-tip sphere and a box wall
(flat profile only). MuJoCo's soft-constraint stiffness acts on constraint-space
acceleration, so it is calibrated. With a constant impedance ``d`` (solimp dmin =
dmax = d) and ``solref = (-k_acc, -b_acc)``, a static press gives a force per unit
penetration of ``k_acc / ((1 - d) A)``, where ``A`` is MuJoCo's approximate
inverse mass of the contact (``efc_diagA``, built from the tool body's inverse
weight at qpos0, ``body_invweight0``, not from the current mass matrix). We found
this relation by static presses at d from 0.02 to 0.95 (forces 1/d higher than
the textbook ``k_acc d / ((1 - d) A)``; an earlier calibration with the true
effective mass ``1 / (J M^-1 J^T)`` was 1.89x too stiff). Hence
``k_acc = k_e (1 - d) A`` with d = 0.1, refreshed once per control step (k_e(t)
may switch), and ``b_acc = 2 (1 - d) sqrt(k_e A)``, i.e. a damping
``c = 2 sqrt(k_e / A)`` N s/m, critical for the approximate mass 1/A (the spring
wall has none). A soft constraint also cancels a fraction d of the arm's
unconstrained acceleration at once, so impacts give higher transient forces
than the spring (at d = 0.95 the first step of a paper start read 374 N against
1.6 N for the spring; at d = 0.1, 121 N): d = 0.1 keeps that reaction small.
The reported force is the normal force of MuJoCo's constraint solver; ``tests/test_contact.py`` checks the static
press against k_e (tolerance 1%).
"""

from __future__ import annotations

import math
from typing import ClassVar, Protocol

import mujoco
import numpy as np

IMPEDANCE_D = 0.1


class ContactModel(Protocol):
    """How a wall pushes back on the tool tip: the protocol every registered contact model follows.

    ``enable`` sets the MjModel up for this model when a scenario starts (a fresh model from the
    XML has no wall contact at all); ``disable`` undoes it; ``update`` refreshes the wall under the
    tool (k_e(t) and the surface x_e(s), its slope dx_e/ds, at the tool's height z);
    ``force_n`` is the normal force on the tool at the current state.
    """

    name: ClassVar[str]
    supports_profiles: ClassVar[bool]

    def __init__(self, model: mujoco.MjModel): ...

    def enable(self, x_e_m: float) -> None: ...

    def disable(self) -> None: ...

    def update(self, d: mujoco.MjData, k_e_n_per_m: float, x_e_m: float, slope: float, z_m: float) -> None: ...

    def force_n(self, d: mujoco.MjData, k_e_n_per_m: float, penetration_m: float) -> float: ...


CONTACT_MODELS: dict[str, type[ContactModel]] = {}


def register_contact(cls):
    """Class decorator: make ``cls`` the contact model named ``cls.name``."""
    if cls.name in CONTACT_MODELS:
        raise ValueError(f"contact model {cls.name!r} is registered twice")
    CONTACT_MODELS[cls.name] = cls
    return cls


def _place_wall(model: mujoco.MjModel, x_e_m: float) -> None:
    model.body_pos[model.body("wall").id, 0] = x_e_m


@register_contact
class SpringWallContact:
    """The paper's spring wall (eq. 4) as a one-sided affine actuator; any profile."""

    name: ClassVar[str] = "spring"
    supports_profiles: ClassVar[bool] = True

    def __init__(self, model: mujoco.MjModel):
        self.m = model
        self.act = model.actuator("wall_spring").id
        self._make_views()

    def _make_views(self) -> None:
        """Views of the actuator's gear and bias in the MjModel (fixed memory), written every substep."""
        self._gear = self.m.actuator_gear[self.act]
        self._bias = self.m.actuator_biasprm[self.act]

    def __getstate__(self):
        """Pickle and copy.deepcopy without the views (a copied view is no longer one): rebuilt after."""
        return {k: v for k, v in self.__dict__.items() if k not in ("_gear", "_bias")}

    def __setstate__(self, state):
        self.__dict__.update(state)
        self._make_views()

    def enable(self, x_e_m: float) -> None:
        """Zero force until the first ``update``; the wall body is placed for the picture only."""
        self.m.actuator_biasprm[self.act, :3] = 0.0
        _place_wall(self.m, x_e_m)

    def disable(self) -> None:
        self.m.actuator_biasprm[self.act, :3] = 0.0

    def update(self, d: mujoco.MjData, k_e_n_per_m: float, x_e_m: float, slope: float, z_m: float) -> None:
        """The surface's tangent line at height z: ``x = x_e + slope (z' - z)``, stiffness k_e.

        A new direction (gear) also needs the actuator's length and moment arm that ``mj_step1``
        computed with the old one: ``mj_transmission`` redoes them, else the first substep after a
        change of slope would press with the old line's length (hundreds of N at an indent's kink)."""
        gear_z, bias0, bias1 = self.tangent(k_e_n_per_m, x_e_m, slope, z_m)
        gear = self._gear
        if gear[2] != gear_z:
            gear[2] = gear_z
            mujoco.mj_transmission(self.m, d)
        bias = self._bias
        bias[0] = bias0
        bias[1] = bias1

    @staticmethod
    def tangent(k_e_n_per_m, x_e_m, slope, z_m):
        """The actuator's gear z and affine bias (b0, b1) for the tangent line at height z; floats or
        arrays (the batched plant, :mod:`fti_env.vector_env`, calls it on every sub-env at once)."""
        c = x_e_m - slope * z_m
        return -slope, k_e_n_per_m * c, -k_e_n_per_m

    def force_n(self, d: mujoco.MjData, k_e_n_per_m: float, penetration_m: float) -> float:
        """True normal force k_e(t) * max(0, x - x_e(s)) at the current state (N), eq. (4)."""
        return k_e_n_per_m * penetration_m if penetration_m > 0.0 else 0.0


@register_contact
class MujocoWallContact:
    """Native MuJoCo contact with a solref calibrated to k_e (see the module docstring); flat walls only."""

    name: ClassVar[str] = "mujoco"
    supports_profiles: ClassVar[bool] = False

    def __init__(self, model: mujoco.MjModel):
        self.m = model
        self.wall_geom = model.geom("wall").id
        self.tip_geom = model.geom("tool_tip").id
        # MuJoCo regularises a contact with R = (1 - d) / d * A_approx, where A_approx is built from
        # the bodies' inverse weights at qpos0 (efc_diagApprox), not from the current mass matrix.
        self.inv_mass_approx = float(model.body_invweight0[model.geom_bodyid[self.tip_geom], 0])
        self._res = np.zeros(6)

    def enable(self, x_e_m: float) -> None:
        m = self.m
        _place_wall(m, x_e_m)
        m.opt.disableflags &= ~int(mujoco.mjtDisableBit.mjDSBL_CONTACT)
        m.geom_solimp[self.wall_geom, :3] = (IMPEDANCE_D, IMPEDANCE_D, 0.001)
        m.geom_solimp[self.tip_geom, :3] = (IMPEDANCE_D, IMPEDANCE_D, 0.001)
        m.geom_margin[self.wall_geom] = 0.0

    def disable(self) -> None:
        self.m.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONTACT)

    def update(self, d: mujoco.MjData, k_e_n_per_m: float, x_e_m: float, slope: float, z_m: float) -> None:
        """Refresh the solref for k_e (the wall is the flat box placed by ``enable``)."""
        k_acc = k_e_n_per_m * (1.0 - IMPEDANCE_D) * self.inv_mass_approx
        # critical damping c = 2 sqrt(k_e / A) in force units, mapped like the stiffness
        b_acc = 2.0 * (1.0 - IMPEDANCE_D) * math.sqrt(k_e_n_per_m * self.inv_mass_approx)
        solref = (-k_acc, -b_acc)
        self.m.geom_solref[self.wall_geom] = solref
        self.m.geom_solref[self.tip_geom] = solref

    def force_n(self, d: mujoco.MjData, k_e_n_per_m: float, penetration_m: float) -> float:
        """Normal contact force between tool tip and wall from MuJoCo's constraint solver (N);
        the arguments are unused (the solver's force is the measurement)."""
        mujoco.mj_forwardSkip(self.m, d, int(mujoco.mjtStage.mjSTAGE_VEL), 1)
        total = 0.0
        for i in range(d.ncon):
            c = d.contact[i]
            if {c.geom1, c.geom2} == {self.wall_geom, self.tip_geom}:
                mujoco.mj_contactForce(self.m, d, i, self._res)
                total += self._res[0]
        return total
