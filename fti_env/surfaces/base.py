"""What every surface answers for N query points at once, and the base class of the kinds.

A kind implements :meth:`Surface.local_geometry` in its own local frame (the frame of its
:class:`~fti_env.surfaces.pose.Pose`); :meth:`Surface.query` maps the world points in and the
answers out. Every operation is elementwise over the rows, so a row's result never depends on N
or on its neighbours.
"""

from __future__ import annotations

from typing import Any, ClassVar, NamedTuple

import numpy as np

from fti_env.surfaces.pose import Pose

#: the arm's tool tip is a sphere of this radius (fti_env/assets/arm7.xml, geom "tool_tip")
TOOL_RADIUS_M = 0.01


class SurfaceQuery(NamedTuple):
    """The answers for N world points (world frame, SI).

    - ``closest_m`` (N, 3): the closest point on the surface;
    - ``normal`` (N, 3): the outward unit normal there (pointing into free space, the tool's side);
    - ``signed_distance_m`` (N,): positive outside (free space), negative inside the part; the query is
      ``closest_m + signed_distance_m * normal``;
    - ``curvature_1_per_m`` (N, 2): the principal curvatures k1 >= k2 at the closest point, positive
      where the surface bends away from the tool (the outside of a dome), negative where it bends
      toward it (the inside of a bowl);
    - ``direction_1`` (N, 3): a unit tangent along which the curvature is k1.
    """

    closest_m: np.ndarray
    normal: np.ndarray
    signed_distance_m: np.ndarray
    curvature_1_per_m: np.ndarray
    direction_1: np.ndarray

    @property
    def mean_curvature_1_per_m(self) -> np.ndarray:
        """(k1 + k2) / 2, (N,)."""
        return 0.5 * (self.curvature_1_per_m[:, 0] + self.curvature_1_per_m[:, 1])


class LocalGeometry(NamedTuple):
    """The answers in the surface's local frame, plus what features need: the surface coordinates
    (u, v) of the closest point (m, arc-length-like) and their surface gradients (unit-free, (N, 3))."""

    closest: np.ndarray
    normal: np.ndarray
    sd: np.ndarray
    k1: np.ndarray
    k2: np.ndarray
    d1: np.ndarray
    u: np.ndarray
    v: np.ndarray
    grad_u: np.ndarray
    grad_v: np.ndarray


def as_points(points_m: Any) -> np.ndarray:
    """Query points as a float (N, 3) array; one point (3,) is a batch of one."""
    p = np.asarray(points_m, dtype=float)
    if p.ndim == 1:
        p = p.reshape(1, -1)
    if p.ndim != 2 or p.shape[1] != 3:
        raise ValueError(f"points_m: expected an array of shape (N, 3), got {np.shape(points_m)}")
    return p


def vec(x: np.ndarray, y: np.ndarray, z: np.ndarray) -> np.ndarray:
    """Stack three (N,) components into (N, 3) vectors."""
    out = np.empty((len(x), 3))
    out[:, 0], out[:, 1], out[:, 2] = x, y, z
    return out


def const_vec(n: int, x: float, y: float, z: float) -> np.ndarray:
    """The same vector in n rows."""
    out = np.empty((n, 3))
    out[:] = (x, y, z)
    return out


def dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise dot product of (N, 3) arrays, summed in a fixed order."""
    return a[:, 0] * b[:, 0] + a[:, 1] * b[:, 1] + a[:, 2] * b[:, 2]


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise cross product of (N, 3) arrays."""
    return vec(a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1],
               a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2],
               a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0])


class Surface:
    """A surface kind: subclasses are frozen dataclasses with a ``pose`` and their parameters (SI)."""

    kind: ClassVar[str] = ""
    pose: Pose

    def local_geometry(self, q: np.ndarray) -> LocalGeometry:
        """The answers for local points q (N, 3)."""
        raise NotImplementedError

    def query(self, points_m: Any) -> SurfaceQuery:
        """Closest point, outward normal, signed distance and principal curvatures for world points (N, 3)."""
        g = self.local_geometry(self.pose.to_local(as_points(points_m)))
        return SurfaceQuery(self.pose.to_world(g.closest), self.pose.rotate(g.normal), g.sd,
                            np.stack([g.k1, g.k2], axis=1), self.pose.rotate(g.d1))

    def signed_distance_m(self, points_m: Any) -> np.ndarray:
        """The signed distance alone, (N,)."""
        return self.query(points_m).signed_distance_m

    def local_height_m(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """The surface's local z above the local point (x, y) (the sheet through the local origin);
        NaN where that vertical line misses it. Used to draw the surface as a height field."""
        raise NotImplementedError

    def scaled(self, curvature_scale: float) -> "Surface":
        """The same surface with its curvature error applied (see :mod:`fti_env.surfaces.uncertainty`)."""
        raise NotImplementedError

    def with_pose(self, pose: Pose) -> "Surface":
        raise NotImplementedError

    def max_abs_curvature_1_per_m(self) -> float:
        """An upper bound of |k1|, |k2| over the whole surface."""
        raise NotImplementedError

    def to_config(self) -> dict:
        raise NotImplementedError
