"""The arm's MjModel for the surface task: today's arm (:mod:`fti_env.arm`) plus what a 3-D contact and
a wrist force/torque sensor need, added with ``mujoco.MjSpec`` (the shipped MJCF stays as it is):

- site ``tool_center`` at the centre of the tool-tip sphere (radius :data:`TOOL_RADIUS_M`): the spring's
  force acts there, along the true normal, so a tilted tool presses with the sphere, not its tip;
- the ``wall_spring`` actuator retargeted to ``tool_center`` (still measured in ``wall_frame``, the
  world origin): its gear is the tangent plane's inward normal, refreshed once per control step
  (:mod:`fti_env.surface_contact`);
- site ``wrist`` at the tool body's origin (the flange between ``link7`` and ``tool``), with a MuJoCo
  ``force`` and ``torque`` sensor on it. They read the wrench between the tool and the arm in the
  site's frame: the contact, the tool's weight (0.8 kg) and its inertia, as a real wrist sensor does.
"""

from __future__ import annotations

from importlib import resources

import mujoco
import numpy as np

from fti_env.arm import ASSET
from fti_env.surfaces import TOOL_RADIUS_M

#: the tool-tip sphere's centre in the tool body (arm7.xml: geom tool_tip at z = 0.025, site tip at 0.035)
TOOL_CENTER_IN_TOOL_M = (0.0, 0.0, 0.025)


def surface_spec() -> mujoco.MjSpec:
    """The arm's MjSpec with the sites, the retargeted spring and the wrist sensors added."""
    path = resources.files("fti_env") / "assets" / ASSET
    with resources.as_file(path) as p:
        spec = mujoco.MjSpec.from_file(str(p))
    tool = spec.body("tool")
    tool.add_site(name="tool_center", pos=list(TOOL_CENTER_IN_TOOL_M), size=[0.002])
    tool.add_site(name="wrist", pos=[0.0, 0.0, 0.0], size=[0.003])
    spec.actuator("wall_spring").target = "tool_center"
    spec.add_sensor(name="wrist_force", type=mujoco.mjtSensor.mjSENS_FORCE,
                    objtype=mujoco.mjtObj.mjOBJ_SITE, objname="wrist")
    spec.add_sensor(name="wrist_torque", type=mujoco.mjtSensor.mjSENS_TORQUE,
                    objtype=mujoco.mjtObj.mjOBJ_SITE, objname="wrist")
    return spec


def load_surface_model() -> mujoco.MjModel:
    model = surface_spec().compile()
    r = float(model.geom_size[model.geom("tool_tip").id, 0])
    if r != TOOL_RADIUS_M:
        raise RuntimeError(f"the arm's tool-tip sphere has radius {r} m; fti_env.surfaces assumes {TOOL_RADIUS_M} m")
    return model


def tool_mass_kg(model: mujoco.MjModel) -> float:
    """The mass the wrist sensor carries: the tool body and everything below it."""
    return float(model.body_subtreemass[model.body("tool").id])


def orientation_quat(normal: np.ndarray) -> np.ndarray:
    """Desired tool orientations (N, 4) (w, x, y, z) for outward normals (N, 3): the tool axis (site z)
    along -normal (pressing into the surface), the tool's y as near world +y as the axis allows, x = y x z.
    For normal -x this is exactly :data:`fti_env.arm.R_TOOL` (today's wall)."""
    n = np.asarray(normal, dtype=float)
    z = -n
    ey = np.zeros_like(z)
    ey[:, 1] = 1.0
    y = ey - (z[:, 1:2] * z)
    y /= np.sqrt(y[:, 0] * y[:, 0] + y[:, 1] * y[:, 1] + y[:, 2] * y[:, 2])[:, None]
    x = np.stack([y[:, 1] * z[:, 2] - y[:, 2] * z[:, 1], y[:, 2] * z[:, 0] - y[:, 0] * z[:, 2],
                  y[:, 0] * z[:, 1] - y[:, 1] * z[:, 0]], axis=1)
    out = np.empty((len(n), 4))
    mats = np.stack([x, y, z], axis=2).reshape(len(n), 9)  # row i: the matrix with columns x, y, z, row by row
    for i in range(len(n)):
        mujoco.mju_mat2Quat(out[i], mats[i])
    return out
