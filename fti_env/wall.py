"""The wall at run time: one object binding a scenario's wall (:class:`fti_env.scenario.Wall`:
location, profile, stiffness schedule, contact model name) to the MuJoCo model.

Only the scenario's contact model (:data:`fti_env.contact.CONTACT_MODELS`) is built; when
a reset brings a scenario with another contact model, the old one is disabled first.
The env calls, in this order: :meth:`PhysicalWall.enable` on reset, :meth:`update` before
physics runs (k_e(t) and the surface under the tool), :meth:`state` and :meth:`force_n` at
each sample.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco

from fti_env.contact import CONTACT_MODELS, ContactModel
from fti_env.scenario import Wall


@dataclass(slots=True)
class WallState:
    """The tool against the wall at one instant (SI)."""

    x_m: float  # tool-tip position along the wall normal
    s_m: float  # distance along the wall from the motion's start
    x_e_m: float  # the surface x_e(s) under the tool
    k_e_n_per_m: float  # k_e(t)
    penetration_m: float  # x - x_e(s); positive in contact


class PhysicalWall:
    """A scenario's wall in the MjModel: the profile, the stiffness schedule and one contact model."""

    def __init__(self, model: mujoco.MjModel):
        self.model = model
        self.site = model.site("tool_tip").id
        self.contact: ContactModel | None = None
        self.spec: Wall | None = None
        self.z_start_m = 0.0

    def enable(self, wall: Wall, z_start_m: float) -> None:
        """Set the model up for ``wall``; s = 0 is at height ``z_start_m`` (the motion's start)."""
        if self.contact is not None and self.contact.name != wall.contact:
            self.contact.disable()
            self.contact = None
        if self.contact is None:
            self.contact = CONTACT_MODELS[wall.contact](self.model)
        self.spec = wall
        self.z_start_m = z_start_m
        self.contact.enable(wall.x_e_m)

    def update(self, d: mujoco.MjData, t_s: float, s_m: float) -> None:
        """Refresh k_e(t) and the surface at distance s along the wall for the physics that follows."""
        w = self.spec
        self.contact.update(d, w.stiffness(t_s), w.surface_m(s_m), w.profile.slope(s_m), self.z_start_m + s_m)

    def s_m(self, z_m: float) -> float:
        """The distance along the wall of the tool tip at height ``z_m`` (world z)."""
        return z_m - self.z_start_m

    def state(self, d: mujoco.MjData, t_s: float) -> WallState:
        """x, s, x_e(s), k_e(t) and the penetration at the current positions of ``d``."""
        x, _, z = d.site_xpos[self.site].tolist()
        return self.state_at(WallState(0.0, 0.0, 0.0, 0.0, 0.0), x, z, t_s)

    def state_at(self, ws: WallState, x_m: float, z_m: float, t_s: float) -> WallState:
        """:meth:`state` written into ``ws`` for the tool tip at ``x_m`` along the normal and height ``z_m``
        (Python floats); the env's per-step form, which allocates nothing."""
        x, s = x_m, self.s_m(z_m)
        x_e = self.spec.surface_m(s)
        ws.x_m, ws.s_m, ws.x_e_m, ws.k_e_n_per_m, ws.penetration_m = x, s, x_e, self.spec.stiffness(t_s), x - x_e
        return ws

    def force_n(self, d: mujoco.MjData, st: WallState) -> float:
        """The true normal contact force on the tool (N) at the current state."""
        return self.contact.force_n(d, st.k_e_n_per_m, st.penetration_m)
