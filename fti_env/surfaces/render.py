"""How a surface is drawn in MuJoCo: a list of geom descriptions, and their MJCF text.

plane -> box (its top face the surface); convex cylinder -> cylinder; dome -> sphere; a concave kind,
a freeform or any surface with features -> a height field sampled from the surface's local height
over a square of the local plane (clipped to where the height exists for the round kinds). The
geoms are visual only (contype = conaffinity = 0): contact is the env's business.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.spatial.transform import Rotation

from fti_env.surfaces.analytic import Cylinder, Plane, Sphere, _Round
from fti_env.surfaces.base import Surface
from fti_env.surfaces.features import Featured


def _quat_wxyz(matrix: np.ndarray) -> list[float]:
    x, y, z, w = Rotation.from_matrix(matrix).as_quat()
    return [float(w), float(x), float(y), float(z)]


def _world(surface: Surface, local: list[float]) -> list[float]:
    return surface.pose.to_world(np.array([local], dtype=float))[0].tolist()


def render_geoms(surface: Surface, half_extent_m: float = 0.2, thickness_m: float = 0.01,
                 resolution: int = 65) -> list[dict]:
    """Geom descriptions (world frame): ``type``, ``size``, ``pos``, ``quat`` (w, x, y, z); a height field
    also has ``hfield``: ``nrow``, ``ncol``, ``size`` (MuJoCo's radius_x, radius_y, elevation_z, base_z)
    and ``data`` (nrow, ncol) in [0, 1], row r at local y = -radius_y + 2 radius_y r / (nrow - 1),
    column c at local x = -radius_x + 2 radius_x c / (ncol - 1): the layout of MuJoCo's compiled
    ``model.hfield_data``, so a model built once can take a new surface by writing into it."""
    e = half_extent_m
    m = surface.pose.matrix
    if isinstance(surface, Plane):
        return [{"type": "box", "size": [e, e, 0.5 * thickness_m],
                 "pos": _world(surface, [0.0, 0.0, -0.5 * thickness_m]), "quat": _quat_wxyz(m)}]
    if isinstance(surface, _Round) and surface.sigma > 0:
        r = surface.radius_m
        if isinstance(surface, Cylinder):  # MuJoCo's cylinder runs along its z; ours along local y
            turn = m @ Rotation.from_rotvec([-0.5 * math.pi, 0.0, 0.0]).as_matrix()
            return [{"type": "cylinder", "size": [r, e], "pos": _world(surface, [0.0, 0.0, -r]),
                     "quat": _quat_wxyz(turn)}]
        return [{"type": "sphere", "size": [r], "pos": _world(surface, [0.0, 0.0, -r]), "quat": _quat_wxyz(m)}]
    base = surface.base if isinstance(surface, Featured) else surface
    rx = ry = e
    if isinstance(base, Cylinder):
        rx = min(e, 0.98 * base.radius_m)
    elif isinstance(base, Sphere):
        rx = ry = min(e, 0.69 * base.radius_m)
    xs, ys = np.linspace(-rx, rx, resolution), np.linspace(-ry, ry, resolution)
    x, y = np.meshgrid(xs, ys)  # rows along y, columns along x
    z = surface.local_height_m(x, y)
    z_min, z_max = float(np.min(z)), float(np.max(z))
    elevation = max(z_max - z_min, 1e-6)
    data = (z - z_min) / elevation
    return [{"type": "hfield", "size": [], "pos": _world(surface, [0.0, 0.0, z_min]), "quat": _quat_wxyz(m),
             "hfield": {"nrow": resolution, "ncol": resolution, "size": [rx, ry, elevation, thickness_m],
                        "data": data}}]


def mjcf(geoms: list[dict], name: str = "surface", rgba: str = "0.7 0.7 0.75 1") -> tuple[str, str]:
    """The MJCF text of ``geoms``: (what goes in <asset>, what goes in <worldbody>)."""
    assets, bodies = [], []
    for i, g in enumerate(geoms):
        pos = " ".join(f"{v:.17g}" for v in g["pos"])
        quat = " ".join(f"{v:.17g}" for v in g["quat"])
        common = f'name="{name}_{i}" pos="{pos}" quat="{quat}" rgba="{rgba}" contype="0" conaffinity="0"'
        if g["type"] == "hfield":
            h = g["hfield"]
            size = " ".join(f"{v:.17g}" for v in h["size"])
            # MJCF's elevation text lists the +y row first (the compiled hfield_data starts at -y, as ``data``)
            elevation = " ".join(f"{v:.9g}" for v in np.asarray(h["data"])[::-1].ravel())
            assets.append(f'<hfield name="{name}_{i}" nrow="{h["nrow"]}" ncol="{h["ncol"]}" size="{size}" '
                          f'elevation="{elevation}"/>')
            bodies.append(f'<geom type="hfield" hfield="{name}_{i}" {common}/>')
        else:
            size = " ".join(f"{v:.17g}" for v in g["size"])
            bodies.append(f'<geom type="{g["type"]}" size="{size}" {common}/>')
    return "\n".join(assets), "\n".join(bodies)
