"""The analytic kinds: plane, cylinder (convex or concave), sphere (dome or bowl); exact answers.

Every kind's local frame has the surface through its origin with the outward normal +z there, so a
pose places the part by one point of its surface (see the table in :mod:`fti_env.surfaces`). The
cylinder's axis is parallel to local y; the sphere's and the cylinder's centre lie on the local z axis,
at z = -radius_m (convex, dome) or z = +radius_m (concave, bowl).

On the medial axis (the cylinder's axis, the sphere's centre) every direction is closest; within
1e-12 radius of it the normal is taken as the local +z of the pose (deterministic, never NaN).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from fti_env.surfaces.base import LocalGeometry, Surface, const_vec, vec
from fti_env.surfaces.pose import Pose
from fti_env.validation import ConfigError, as_float, choice

MIN_RADIUS_M = 0.005
MAX_RADIUS_M = 100.0
#: how near the medial axis (relative to the radius) a point counts as on it
AXIS_TOLERANCE = 1e-12


def _radius(field_name: str, value: Any, concave: bool, tool_radius_m: float) -> float:
    """A radius in [MIN_RADIUS_M, MAX_RADIUS_M]; a concave one must exceed the tool's radius (the tool
    sphere could not touch the inside of a tighter tube or bowl at one point)."""
    r = as_float(field_name, value, low=MIN_RADIUS_M, high=MAX_RADIUS_M)
    if concave and r <= tool_radius_m:
        raise ConfigError(f"{field_name}: a concave surface's radius must exceed the tool radius "
                          f"{tool_radius_m:g} m, got {r:g}")
    return r


def _radial(dx: np.ndarray, dy: np.ndarray, dz: np.ndarray, sigma: float,
            radius_m: float) -> tuple[np.ndarray, np.ndarray]:
    """The length of (dx, dy, dz) per row and its unit vector; within AXIS_TOLERANCE * radius of 0 (the
    medial axis, where rounding alone sets the direction) the unit vector is (0, 0, sigma), so that the
    outward normal sigma * e_r is local +z."""
    rho = np.sqrt(dx * dx + dy * dy + dz * dz)
    on_axis = rho <= AXIS_TOLERANCE * radius_m
    safe = np.where(on_axis, 1.0, rho)
    e = vec(np.where(on_axis, 0.0, dx / safe), np.where(on_axis, 0.0, dy / safe), np.where(on_axis, sigma, dz / safe))
    return rho, e


@dataclass(frozen=True, eq=False)
class Plane(Surface):
    """The local plane z = 0, free space on +z. Surface coordinates u = x, v = y."""

    kind: ClassVar[str] = "plane"
    pose: Pose = dataclasses.field(default_factory=Pose.make)

    def local_geometry(self, q: np.ndarray) -> LocalGeometry:
        n = len(q)
        zero = np.zeros(n)
        ex, ey = const_vec(n, 1.0, 0.0, 0.0), const_vec(n, 0.0, 1.0, 0.0)
        return LocalGeometry(vec(q[:, 0], q[:, 1], zero), const_vec(n, 0.0, 0.0, 1.0), q[:, 2].copy(),
                             zero, zero.copy(), ex, q[:, 0].copy(), q[:, 1].copy(), ex.copy(), ey)

    def local_height_m(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        return np.zeros(np.broadcast(x, y).shape)

    def scaled(self, curvature_scale: float) -> "Plane":
        return self

    def with_pose(self, pose: Pose) -> "Plane":
        return dataclasses.replace(self, pose=pose)

    def max_abs_curvature_1_per_m(self) -> float:
        return 0.0

    @classmethod
    def from_params(cls, raw: dict, pose: Pose, field_name: str, tool_radius_m: float) -> "Plane":
        return cls(pose=pose)

    PARAMS: ClassVar[tuple[str, ...]] = ()

    def to_config(self) -> dict:
        return {"kind": self.kind, "pose": self.pose.to_config()}


class _Round(Surface):
    """What the cylinder and the sphere share: a radius and a side (sigma = +1 convex, -1 concave)."""

    radius_m: float
    side: str
    SIDES: ClassVar[tuple[str, str]] = ("convex", "concave")
    PARAMS: ClassVar[tuple[str, ...]] = ("radius_m", "side")

    @property
    def sigma(self) -> float:
        return 1.0 if self.side == self.SIDES[0] else -1.0

    @classmethod
    def from_params(cls, raw: dict, pose: Pose, field_name: str, tool_radius_m: float):
        side = choice(f"{field_name}.side", raw.get("side", cls.SIDES[0]), list(cls.SIDES))
        if "radius_m" not in raw:
            raise ConfigError(f"{field_name}: missing required key(s) ['radius_m']")
        radius = _radius(f"{field_name}.radius_m", raw["radius_m"], side == cls.SIDES[1], tool_radius_m)
        return cls(pose=pose, radius_m=radius, side=side)

    def scaled(self, curvature_scale: float):
        return dataclasses.replace(self, radius_m=self.radius_m * curvature_scale)

    def with_pose(self, pose: Pose):
        return dataclasses.replace(self, pose=pose)

    def max_abs_curvature_1_per_m(self) -> float:
        return 1.0 / self.radius_m

    def to_config(self) -> dict:
        return {"kind": self.kind, "radius_m": self.radius_m, "side": self.side, "pose": self.pose.to_config()}


@dataclass(frozen=True, eq=False)
class Cylinder(_Round):
    """A circular cylinder of ``radius_m`` with its axis parallel to local y through (0, 0, -sigma R);
    ``side`` convex (free space outside) or concave (free space inside a tube).

    Surface coordinates: u = R theta, the arc length around the axis from the local origin (toward +x
    at the origin), and v = y along the axis. Curvatures: convex (1/R, 0), k1 around the axis;
    concave (0, -1/R), k1 along the axis.
    """

    kind: ClassVar[str] = "cylinder"
    pose: Pose = dataclasses.field(default_factory=Pose.make)
    radius_m: float = 0.2
    side: str = "convex"

    def local_geometry(self, q: np.ndarray) -> LocalGeometry:
        s, r = self.sigma, self.radius_m
        n = len(q)
        dx, dz = q[:, 0], q[:, 2] + s * r  # from the axis, in the xz plane
        rho, e = _radial(dx, np.zeros(n), dz, s, r)
        closest = vec(r * e[:, 0], q[:, 1], r * e[:, 2] - s * r)
        t_theta = vec(s * e[:, 2], np.zeros(n), -s * e[:, 0])  # unit tangent around the axis, +x at the origin
        axis = const_vec(n, 0.0, 1.0, 0.0)
        kappa = np.full(n, s / r)
        zero = np.zeros(n)
        if s > 0:
            k1, k2, d1 = kappa, zero, t_theta
        else:
            k1, k2, d1 = zero, kappa, axis.copy()
        u = r * np.arctan2(e[:, 0], s * e[:, 2])
        return LocalGeometry(closest, s * e, s * (rho - r), k1, k2, d1, u, q[:, 1].copy(), t_theta, axis)

    def local_height_m(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        r, s = self.radius_m, self.sigma
        x, _ = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
        with np.errstate(invalid="ignore"):
            return s * (np.sqrt(r * r - x * x) - r)


@dataclass(frozen=True, eq=False)
class Sphere(_Round):
    """A sphere of ``radius_m`` centred at (0, 0, -sigma R); ``side`` dome (free space outside) or bowl
    (free space inside).

    Surface coordinates: u = R theta, the angle about the local y axis from the origin (arc length
    along the great circle through the origin in the local xz plane), and v = R lambda, the latitude
    from that circle toward +y. They are singular at the poles on the local y axis through the
    centre, a quarter circle from the origin. Curvatures: dome (1/R, 1/R), bowl (-1/R, -1/R).
    """

    kind: ClassVar[str] = "sphere"
    SIDES: ClassVar[tuple[str, str]] = ("dome", "bowl")
    pose: Pose = dataclasses.field(default_factory=Pose.make)
    radius_m: float = 0.2
    side: str = "dome"

    def local_geometry(self, q: np.ndarray) -> LocalGeometry:
        s, r = self.sigma, self.radius_m
        n = len(q)
        rho, e = _radial(q[:, 0], q[:, 1], q[:, 2] + s * r, s, r)
        closest = vec(r * e[:, 0], r * e[:, 1], r * e[:, 2] - s * r)
        kappa = np.full(n, s / r)
        cos_lat = np.sqrt(e[:, 0] * e[:, 0] + e[:, 2] * e[:, 2])
        pole = cos_lat < 1e-12
        c = np.where(pole, 1.0, cos_lat)
        # unit tangents along u (around local y) and v (toward the pole +y); at a pole, local x and z
        t_u = np.where(pole[:, None], const_vec(n, 1.0, 0.0, 0.0), vec(s * e[:, 2] / c, np.zeros(n), -s * e[:, 0] / c))
        t_v = np.where(pole[:, None], const_vec(n, 0.0, 0.0, 1.0),
                       vec(-e[:, 1] * e[:, 0] / c, cos_lat, -e[:, 1] * e[:, 2] / c))
        u = r * np.arctan2(e[:, 0], s * e[:, 2])
        v = r * np.arcsin(np.clip(e[:, 1], -1.0, 1.0))
        return LocalGeometry(closest, s * e, s * (rho - r), kappa, kappa.copy(), t_u.copy(), u, v,
                             t_u / c[:, None], t_v)

    def local_height_m(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        r, s = self.radius_m, self.sigma
        x, y = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
        with np.errstate(invalid="ignore"):
            return s * (np.sqrt(r * r - x * x - y * y) - r)
